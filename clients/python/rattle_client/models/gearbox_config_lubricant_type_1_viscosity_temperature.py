from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.gearbox_config_lubricant_type_1_viscosity_temperature_points_item import (
        GearboxConfigLubricantType1ViscosityTemperaturePointsItem,
    )


T = TypeVar("T", bound="GearboxConfigLubricantType1ViscosityTemperature")


@_attrs_define
class GearboxConfigLubricantType1ViscosityTemperature:
    """
    Attributes:
        density_kg_m3 (float): Unit: kg/m^3
        oil_temperature_c (float): Unit: C
        points (list[GearboxConfigLubricantType1ViscosityTemperaturePointsItem]):
    """

    density_kg_m3: float
    oil_temperature_c: float
    points: list[GearboxConfigLubricantType1ViscosityTemperaturePointsItem]

    def to_dict(self) -> dict[str, Any]:
        density_kg_m3 = self.density_kg_m3

        oil_temperature_c = self.oil_temperature_c

        points = []
        for points_item_data in self.points:
            points_item = points_item_data.to_dict()
            points.append(points_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "density_kg_m3": density_kg_m3,
                "oil_temperature_c": oil_temperature_c,
                "points": points,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gearbox_config_lubricant_type_1_viscosity_temperature_points_item import (
            GearboxConfigLubricantType1ViscosityTemperaturePointsItem,
        )

        d = dict(src_dict)
        density_kg_m3 = d.pop("density_kg_m3")

        oil_temperature_c = d.pop("oil_temperature_c")

        points = []
        _points = d.pop("points")
        for points_item_data in _points:
            points_item = (
                GearboxConfigLubricantType1ViscosityTemperaturePointsItem.from_dict(
                    points_item_data
                )
            )

            points.append(points_item)

        gearbox_config_lubricant_type_1_viscosity_temperature = cls(
            density_kg_m3=density_kg_m3,
            oil_temperature_c=oil_temperature_c,
            points=points,
        )

        return gearbox_config_lubricant_type_1_viscosity_temperature
