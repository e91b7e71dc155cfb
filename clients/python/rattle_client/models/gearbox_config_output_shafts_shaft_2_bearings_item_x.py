from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="GearboxConfigOutputShaftsShaft2BearingsItemX")


@_attrs_define
class GearboxConfigOutputShaftsShaft2BearingsItemX:
    """
    Attributes:
        clearance_um (float):
        exponent (float):
        stiffness (float):
    """

    clearance_um: float
    exponent: float
    stiffness: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        clearance_um = self.clearance_um

        exponent = self.exponent

        stiffness = self.stiffness

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "clearance_um": clearance_um,
                "exponent": exponent,
                "stiffness": stiffness,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        clearance_um = d.pop("clearance_um")

        exponent = d.pop("exponent")

        stiffness = d.pop("stiffness")

        gearbox_config_output_shafts_shaft_2_bearings_item_x = cls(
            clearance_um=clearance_um,
            exponent=exponent,
            stiffness=stiffness,
        )

        gearbox_config_output_shafts_shaft_2_bearings_item_x.additional_properties = d
        return gearbox_config_output_shafts_shaft_2_bearings_item_x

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
