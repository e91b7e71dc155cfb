from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="GearboxConfigLubricantType1ViscosityTemperaturePointsItem")


@_attrs_define
class GearboxConfigLubricantType1ViscosityTemperaturePointsItem:
    """
    Attributes:
        kinematic_viscosity_cst (float): Unit: cSt
        temperature_c (float): Unit: C
    """

    kinematic_viscosity_cst: float
    temperature_c: float

    def to_dict(self) -> dict[str, Any]:
        kinematic_viscosity_cst = self.kinematic_viscosity_cst

        temperature_c = self.temperature_c

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kinematic_viscosity_cst": kinematic_viscosity_cst,
                "temperature_c": temperature_c,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        kinematic_viscosity_cst = d.pop("kinematic_viscosity_cst")

        temperature_c = d.pop("temperature_c")

        gearbox_config_lubricant_type_1_viscosity_temperature_points_item = cls(
            kinematic_viscosity_cst=kinematic_viscosity_cst,
            temperature_c=temperature_c,
        )

        return gearbox_config_lubricant_type_1_viscosity_temperature_points_item
