from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="GearboxConfigLubricantType0")


@_attrs_define
class GearboxConfigLubricantType0:
    """
    Attributes:
        viscosity_pa_s (float): Unit: Pa s
    """

    viscosity_pa_s: float

    def to_dict(self) -> dict[str, Any]:
        viscosity_pa_s = self.viscosity_pa_s

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "viscosity_pa_s": viscosity_pa_s,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        viscosity_pa_s = d.pop("viscosity_pa_s")

        gearbox_config_lubricant_type_0 = cls(
            viscosity_pa_s=viscosity_pa_s,
        )

        return gearbox_config_lubricant_type_0
