from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="StudyRequestType1ParametersItemDistributionType1Normal")


@_attrs_define
class StudyRequestType1ParametersItemDistributionType1Normal:
    """
    Attributes:
        mean (float):
        sd (float):
        high (float | Unset):
        low (float | Unset):
    """

    mean: float
    sd: float
    high: float | Unset = UNSET
    low: float | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        mean = self.mean

        sd = self.sd

        high = self.high

        low = self.low

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "mean": mean,
                "sd": sd,
            }
        )
        if high is not UNSET:
            field_dict["high"] = high
        if low is not UNSET:
            field_dict["low"] = low

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        mean = d.pop("mean")

        sd = d.pop("sd")

        high = d.pop("high", UNSET)

        low = d.pop("low", UNSET)

        study_request_type_1_parameters_item_distribution_type_1_normal = cls(
            mean=mean,
            sd=sd,
            high=high,
            low=low,
        )

        return study_request_type_1_parameters_item_distribution_type_1_normal
