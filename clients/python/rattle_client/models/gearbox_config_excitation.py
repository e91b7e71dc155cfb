from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.gearbox_config_excitation_orders_item import (
        GearboxConfigExcitationOrdersItem,
    )


T = TypeVar("T", bound="GearboxConfigExcitation")


@_attrs_define
class GearboxConfigExcitation:
    """
    Attributes:
        kind (str):
        mean_speed_rpm (float): Unit: rpm
        orders (list[GearboxConfigExcitationOrdersItem]):
    """

    kind: str
    mean_speed_rpm: float
    orders: list[GearboxConfigExcitationOrdersItem]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        mean_speed_rpm = self.mean_speed_rpm

        orders = []
        for orders_item_data in self.orders:
            orders_item = orders_item_data.to_dict()
            orders.append(orders_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
                "mean_speed_rpm": mean_speed_rpm,
                "orders": orders,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gearbox_config_excitation_orders_item import (
            GearboxConfigExcitationOrdersItem,
        )

        d = dict(src_dict)
        kind = d.pop("kind")

        mean_speed_rpm = d.pop("mean_speed_rpm")

        orders = []
        _orders = d.pop("orders")
        for orders_item_data in _orders:
            orders_item = GearboxConfigExcitationOrdersItem.from_dict(orders_item_data)

            orders.append(orders_item)

        gearbox_config_excitation = cls(
            kind=kind,
            mean_speed_rpm=mean_speed_rpm,
            orders=orders,
        )

        gearbox_config_excitation.additional_properties = d
        return gearbox_config_excitation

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
