from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="GearboxConfigInputShaft")


@_attrs_define
class GearboxConfigInputShaft:
    """
    Attributes:
        inertia_kg_m2 (float): Unit: kg m^2
    """

    inertia_kg_m2: float

    def to_dict(self) -> dict[str, Any]:
        inertia_kg_m2 = self.inertia_kg_m2

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "inertia_kg_m2": inertia_kg_m2,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        inertia_kg_m2 = d.pop("inertia_kg_m2")

        gearbox_config_input_shaft = cls(
            inertia_kg_m2=inertia_kg_m2,
        )

        return gearbox_config_input_shaft
