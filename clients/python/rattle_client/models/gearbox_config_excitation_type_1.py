from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..models.gearbox_config_excitation_type_1_kind import (
    GearboxConfigExcitationType1Kind,
)

T = TypeVar("T", bound="GearboxConfigExcitationType1")


@_attrs_define
class GearboxConfigExcitationType1:
    """
    Attributes:
        kind (GearboxConfigExcitationType1Kind):
        speed_rpm (list[float]):
        time_s (list[float]):
    """

    kind: GearboxConfigExcitationType1Kind
    speed_rpm: list[float]
    time_s: list[float]

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind.value

        speed_rpm = self.speed_rpm

        time_s = self.time_s

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
                "speed_rpm": speed_rpm,
                "time_s": time_s,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        kind = GearboxConfigExcitationType1Kind(d.pop("kind"))

        speed_rpm = cast(list[float], d.pop("speed_rpm"))

        time_s = cast(list[float], d.pop("time_s"))

        gearbox_config_excitation_type_1 = cls(
            kind=kind,
            speed_rpm=speed_rpm,
            time_s=time_s,
        )

        return gearbox_config_excitation_type_1
