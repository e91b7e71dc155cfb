from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="GearboxConfigOutputShaftsShaft2BearingsItemX")


@_attrs_define
class GearboxConfigOutputShaftsShaft2BearingsItemX:
    """
    Attributes:
        clearance_um (float): Unit: um
        stiffness (float): Unit: N/m^n
        exponent (float | Unset):  Default: 1.11.
    """

    clearance_um: float
    stiffness: float
    exponent: float | Unset = 1.11

    def to_dict(self) -> dict[str, Any]:
        clearance_um = self.clearance_um

        stiffness = self.stiffness

        exponent = self.exponent

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "clearance_um": clearance_um,
                "stiffness": stiffness,
            }
        )
        if exponent is not UNSET:
            field_dict["exponent"] = exponent

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        clearance_um = d.pop("clearance_um")

        stiffness = d.pop("stiffness")

        exponent = d.pop("exponent", UNSET)

        gearbox_config_output_shafts_shaft_2_bearings_item_x = cls(
            clearance_um=clearance_um,
            stiffness=stiffness,
            exponent=exponent,
        )

        return gearbox_config_output_shafts_shaft_2_bearings_item_x
