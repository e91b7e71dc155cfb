from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="StudyRequestType0ParametersItemType0")


@_attrs_define
class StudyRequestType0ParametersItemType0:
    """
    Attributes:
        path (str): Field path of a number of the base, e.g. `gear_pairs.3rd.backlash_um`
        values (list[float]):
    """

    path: str
    values: list[float]

    def to_dict(self) -> dict[str, Any]:
        path = self.path

        values = self.values

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "path": path,
                "values": values,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        path = d.pop("path")

        values = cast(list[float], d.pop("values"))

        study_request_type_0_parameters_item_type_0 = cls(
            path=path,
            values=values,
        )

        return study_request_type_0_parameters_item_type_0
