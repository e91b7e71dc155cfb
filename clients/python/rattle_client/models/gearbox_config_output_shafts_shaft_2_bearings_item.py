from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define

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

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        x = self.x.to_dict()

        y = self.y.to_dict()

        field_dict: dict[str, Any] = {}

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

        return gearbox_config_output_shafts_shaft_2_bearings_item
