from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="StudyRequestType1ParametersItemDistributionType0Uniform")


@_attrs_define
class StudyRequestType1ParametersItemDistributionType0Uniform:
    """
    Attributes:
        high (float):
        low (float):
    """

    high: float
    low: float

    def to_dict(self) -> dict[str, Any]:
        high = self.high

        low = self.low

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "high": high,
                "low": low,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        high = d.pop("high")

        low = d.pop("low")

        study_request_type_1_parameters_item_distribution_type_0_uniform = cls(
            high=high,
            low=low,
        )

        return study_request_type_1_parameters_item_distribution_type_0_uniform
