from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.gearbox_config_output_shafts_shaft_1_bearings_item import (
        GearboxConfigOutputShaftsShaft1BearingsItem,
    )


T = TypeVar("T", bound="GearboxConfigOutputShaftsShaft1")


@_attrs_define
class GearboxConfigOutputShaftsShaft1:
    """
    Attributes:
        bearings (list[GearboxConfigOutputShaftsShaft1BearingsItem]):
        mass_kg (float): Unit: kg
    """

    bearings: list[GearboxConfigOutputShaftsShaft1BearingsItem]
    mass_kg: float

    def to_dict(self) -> dict[str, Any]:
        bearings = []
        for bearings_item_data in self.bearings:
            bearings_item = bearings_item_data.to_dict()
            bearings.append(bearings_item)

        mass_kg = self.mass_kg

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "bearings": bearings,
                "mass_kg": mass_kg,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gearbox_config_output_shafts_shaft_1_bearings_item import (
            GearboxConfigOutputShaftsShaft1BearingsItem,
        )

        d = dict(src_dict)
        bearings = []
        _bearings = d.pop("bearings")
        for bearings_item_data in _bearings:
            bearings_item = GearboxConfigOutputShaftsShaft1BearingsItem.from_dict(
                bearings_item_data
            )

            bearings.append(bearings_item)

        mass_kg = d.pop("mass_kg")

        gearbox_config_output_shafts_shaft_1 = cls(
            bearings=bearings,
            mass_kg=mass_kg,
        )

        return gearbox_config_output_shafts_shaft_1
