from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.gearbox_config_lubricant_type_1_viscosity_temperature import (
        GearboxConfigLubricantType1ViscosityTemperature,
    )


T = TypeVar("T", bound="GearboxConfigLubricantType1")


@_attrs_define
class GearboxConfigLubricantType1:
    """
    Attributes:
        viscosity_temperature (GearboxConfigLubricantType1ViscosityTemperature):
    """

    viscosity_temperature: GearboxConfigLubricantType1ViscosityTemperature

    def to_dict(self) -> dict[str, Any]:
        viscosity_temperature = self.viscosity_temperature.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "viscosity_temperature": viscosity_temperature,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gearbox_config_lubricant_type_1_viscosity_temperature import (
            GearboxConfigLubricantType1ViscosityTemperature,
        )

        d = dict(src_dict)
        viscosity_temperature = (
            GearboxConfigLubricantType1ViscosityTemperature.from_dict(
                d.pop("viscosity_temperature")
            )
        )

        gearbox_config_lubricant_type_1 = cls(
            viscosity_temperature=viscosity_temperature,
        )

        return gearbox_config_lubricant_type_1
