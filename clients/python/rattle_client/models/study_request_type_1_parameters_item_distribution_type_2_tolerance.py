from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="StudyRequestType1ParametersItemDistributionType2Tolerance")


@_attrs_define
class StudyRequestType1ParametersItemDistributionType2Tolerance:
    """
    Attributes:
        nominal (float):
        plus_minus (float):
    """

    nominal: float
    plus_minus: float

    def to_dict(self) -> dict[str, Any]:
        nominal = self.nominal

        plus_minus = self.plus_minus

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "nominal": nominal,
                "plus_minus": plus_minus,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        nominal = d.pop("nominal")

        plus_minus = d.pop("plus_minus")

        study_request_type_1_parameters_item_distribution_type_2_tolerance = cls(
            nominal=nominal,
            plus_minus=plus_minus,
        )

        return study_request_type_1_parameters_item_distribution_type_2_tolerance
