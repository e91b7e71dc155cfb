from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="GearboxConfigExcitationType0OrdersItem")


@_attrs_define
class GearboxConfigExcitationType0OrdersItem:
    """
    Attributes:
        amplitude_rpm (float): Unit: rpm
        order (float):
        phase_deg (float | Unset): Unit: deg Default: 0.0.
    """

    amplitude_rpm: float
    order: float
    phase_deg: float | Unset = 0.0

    def to_dict(self) -> dict[str, Any]:
        amplitude_rpm = self.amplitude_rpm

        order = self.order

        phase_deg = self.phase_deg

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "amplitude_rpm": amplitude_rpm,
                "order": order,
            }
        )
        if phase_deg is not UNSET:
            field_dict["phase_deg"] = phase_deg

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        amplitude_rpm = d.pop("amplitude_rpm")

        order = d.pop("order")

        phase_deg = d.pop("phase_deg", UNSET)

        gearbox_config_excitation_type_0_orders_item = cls(
            amplitude_rpm=amplitude_rpm,
            order=order,
            phase_deg=phase_deg,
        )

        return gearbox_config_excitation_type_0_orders_item
