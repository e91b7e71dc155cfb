from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="StudyRequestType0ParametersItemType1")


@_attrs_define
class StudyRequestType0ParametersItemType1:
    """
    Attributes:
        count (int):
        path (str): Field path of a number of the base, e.g. `gear_pairs.3rd.backlash_um`
        start (float):
        stop (float):
    """

    count: int
    path: str
    start: float
    stop: float

    def to_dict(self) -> dict[str, Any]:
        count = self.count

        path = self.path

        start = self.start

        stop = self.stop

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "count": count,
                "path": path,
                "start": start,
                "stop": stop,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        count = d.pop("count")

        path = d.pop("path")

        start = d.pop("start")

        stop = d.pop("stop")

        study_request_type_0_parameters_item_type_1 = cls(
            count=count,
            path=path,
            start=start,
            stop=stop,
        )

        return study_request_type_0_parameters_item_type_1
