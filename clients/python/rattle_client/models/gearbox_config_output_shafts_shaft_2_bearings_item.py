from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.gearbox_config_output_shafts_shaft_2_bearings_item_x import (
        GearboxConfigOutputShaftsShaft2BearingsItemX,
    )
    from ..models.gearbox_config_output_shafts_shaft_2_bearings_item_y import (
        GearboxConfigOutputShaftsShaft2BearingsItemY,
    )


T = TypeVar("T", bound="GearboxConfigOutputShaftsShaft2BearingsItem")


@_attrs_define
class GearboxConfigOutputShaftsShaft2BearingsItem:
    """
    Attributes:
        name (str):
        x (GearboxConfigOutputShaftsShaft2BearingsItemX):
        y (GearboxConfigOutputShaftsShaft2BearingsItemY):
    """

    name: str
    x: GearboxConfigOutputShaftsShaft2BearingsItemX
    y: GearboxConfigOutputShaftsShaft2BearingsItemY
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        x = self.x.to_dict()

        y = self.y.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "name": name,
                "x": x,
                "y": y,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gearbox_config_output_shafts_shaft_2_bearings_item_x import (
            GearboxConfigOutputShaftsShaft2BearingsItemX,
        )
        from ..models.gearbox_config_output_shafts_shaft_2_bearings_item_y import (
            GearboxConfigOutputShaftsShaft2BearingsItemY,
        )

        d = dict(src_dict)
        name = d.pop("name")

        x = GearboxConfigOutputShaftsShaft2BearingsItemX.from_dict(d.pop("x"))

        y = GearboxConfigOutputShaftsShaft2BearingsItemY.from_dict(d.pop("y"))

        gearbox_config_output_shafts_shaft_2_bearings_item = cls(
            name=name,
            x=x,
            y=y,
        )

        gearbox_config_output_shafts_shaft_2_bearings_item.additional_properties = d
        return gearbox_config_output_shafts_shaft_2_bearings_item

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
