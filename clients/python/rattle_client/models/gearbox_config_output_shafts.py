from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.gearbox_config_output_shafts_shaft_1 import (
        GearboxConfigOutputShaftsShaft1,
    )
    from ..models.gearbox_config_output_shafts_shaft_2 import (
        GearboxConfigOutputShaftsShaft2,
    )


T = TypeVar("T", bound="GearboxConfigOutputShafts")


@_attrs_define
class GearboxConfigOutputShafts:
    """
    Attributes:
        shaft_1 (GearboxConfigOutputShaftsShaft1):
        shaft_2 (GearboxConfigOutputShaftsShaft2):
    """

    shaft_1: GearboxConfigOutputShaftsShaft1
    shaft_2: GearboxConfigOutputShaftsShaft2

    def to_dict(self) -> dict[str, Any]:
        shaft_1 = self.shaft_1.to_dict()

        shaft_2 = self.shaft_2.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "shaft_1": shaft_1,
                "shaft_2": shaft_2,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gearbox_config_output_shafts_shaft_1 import (
            GearboxConfigOutputShaftsShaft1,
        )
        from ..models.gearbox_config_output_shafts_shaft_2 import (
            GearboxConfigOutputShaftsShaft2,
        )

        d = dict(src_dict)
        shaft_1 = GearboxConfigOutputShaftsShaft1.from_dict(d.pop("shaft_1"))

        shaft_2 = GearboxConfigOutputShaftsShaft2.from_dict(d.pop("shaft_2"))

        gearbox_config_output_shafts = cls(
            shaft_1=shaft_1,
            shaft_2=shaft_2,
        )

        return gearbox_config_output_shafts
