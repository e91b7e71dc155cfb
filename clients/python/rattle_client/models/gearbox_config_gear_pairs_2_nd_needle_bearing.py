from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="GearboxConfigGearPairs2NdNeedleBearing")


@_attrs_define
class GearboxConfigGearPairs2NdNeedleBearing:
    """
    Attributes:
        length_mm (float): Unit: mm
        radial_clearance_um (float): Unit: um
        shaft_radius_mm (float): Unit: mm
    """

    length_mm: float
    radial_clearance_um: float
    shaft_radius_mm: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        length_mm = self.length_mm

        radial_clearance_um = self.radial_clearance_um

        shaft_radius_mm = self.shaft_radius_mm

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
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

        gearbox_config_gear_pairs_2_nd_needle_bearing = cls(
            length_mm=length_mm,
            radial_clearance_um=radial_clearance_um,
            shaft_radius_mm=shaft_radius_mm,
        )

        gearbox_config_gear_pairs_2_nd_needle_bearing.additional_properties = d
        return gearbox_config_gear_pairs_2_nd_needle_bearing

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
