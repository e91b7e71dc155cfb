from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="GearboxConfigOutputShaftsShaft2BearingsItemX")


@_attrs_define
class GearboxConfigOutputShaftsShaft2BearingsItemX:
    """
    Attributes:
        clearance_um (float): Unit: um
        exponent (float):
        stiffness (float): Unit: N/m^n
    """

    clearance_um: float
    exponent: float
    stiffness: float

    def to_dict(self) -> dict[str, Any]:
        clearance_um = self.clearance_um

        exponent = self.exponent

        stiffness = self.stiffness

        field_dict: dict[str, Any] = {}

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

        return gearbox_config_output_shafts_shaft_2_bearings_item_x
