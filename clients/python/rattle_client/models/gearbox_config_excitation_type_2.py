from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define

from ..models.gearbox_config_excitation_type_2_kind import (
    GearboxConfigExcitationType2Kind,
)

T = TypeVar("T", bound="GearboxConfigExcitationType2")


@_attrs_define
class GearboxConfigExcitationType2:
    """
    Attributes:
        angle_rad (list[float]):
        kind (GearboxConfigExcitationType2Kind):
        time_s (list[float]):
    """

    angle_rad: list[float]
    kind: GearboxConfigExcitationType2Kind
    time_s: list[float]

    def to_dict(self) -> dict[str, Any]:
        angle_rad = self.angle_rad

        kind = self.kind.value

        time_s = self.time_s

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "angle_rad": angle_rad,
                "kind": kind,
                "time_s": time_s,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        angle_rad = cast(list[float], d.pop("angle_rad"))

        kind = GearboxConfigExcitationType2Kind(d.pop("kind"))

        time_s = cast(list[float], d.pop("time_s"))

        gearbox_config_excitation_type_2 = cls(
            angle_rad=angle_rad,
            kind=kind,
            time_s=time_s,
        )

        return gearbox_config_excitation_type_2
