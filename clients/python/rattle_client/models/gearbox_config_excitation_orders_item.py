from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="GearboxConfigExcitationOrdersItem")


@_attrs_define
class GearboxConfigExcitationOrdersItem:
    """
    Attributes:
        amplitude_rpm (float):
        order (float):
        phase_deg (float):
    """

    amplitude_rpm: float
    order: float
    phase_deg: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        amplitude_rpm = self.amplitude_rpm

        order = self.order

        phase_deg = self.phase_deg

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "amplitude_rpm": amplitude_rpm,
                "order": order,
                "phase_deg": phase_deg,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        amplitude_rpm = d.pop("amplitude_rpm")

        order = d.pop("order")

        phase_deg = d.pop("phase_deg")

        gearbox_config_excitation_orders_item = cls(
            amplitude_rpm=amplitude_rpm,
            order=order,
            phase_deg=phase_deg,
        )

        gearbox_config_excitation_orders_item.additional_properties = d
        return gearbox_config_excitation_orders_item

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
