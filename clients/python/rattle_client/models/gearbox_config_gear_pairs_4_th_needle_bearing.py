from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="GearboxConfigGearPairs4ThNeedleBearing")


@_attrs_define
class GearboxConfigGearPairs4ThNeedleBearing:
    """
    Attributes:
        length_mm (float): Unit: mm
        radial_clearance_um (float): Unit: um
        shaft_radius_mm (float): Unit: mm
    """

    length_mm: float
    radial_clearance_um: float
    shaft_radius_mm: float

    def to_dict(self) -> dict[str, Any]:
        length_mm = self.length_mm

        radial_clearance_um = self.radial_clearance_um

        shaft_radius_mm = self.shaft_radius_mm

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "length_mm": length_mm,
                "radial_clearance_um": radial_clearance_um,
                "shaft_radius_mm": shaft_radius_mm,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        length_mm = d.pop("length_mm")

        radial_clearance_um = d.pop("radial_clearance_um")

        shaft_radius_mm = d.pop("shaft_radius_mm")

        gearbox_config_gear_pairs_4_th_needle_bearing = cls(
            length_mm=length_mm,
            radial_clearance_um=radial_clearance_um,
            shaft_radius_mm=shaft_radius_mm,
        )

        return gearbox_config_gear_pairs_4_th_needle_bearing
