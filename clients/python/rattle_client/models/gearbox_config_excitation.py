from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define

from ..models.gearbox_config_excitation_kind import GearboxConfigExcitationKind

if TYPE_CHECKING:
    from ..models.gearbox_config_excitation_orders_item import (
        GearboxConfigExcitationOrdersItem,
    )


T = TypeVar("T", bound="GearboxConfigExcitation")


@_attrs_define
class GearboxConfigExcitation:
    """
    Attributes:
        kind (GearboxConfigExcitationKind):
        mean_speed_rpm (float): Unit: rpm
        orders (list[GearboxConfigExcitationOrdersItem]):
    """

    kind: GearboxConfigExcitationKind
    mean_speed_rpm: float
    orders: list[GearboxConfigExcitationOrdersItem]

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind.value

        mean_speed_rpm = self.mean_speed_rpm

        orders = []
        for orders_item_data in self.orders:
            orders_item = orders_item_data.to_dict()
            orders.append(orders_item)

        field_dict: dict[str, Any] = {}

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
        kind = GearboxConfigExcitationKind(d.pop("kind"))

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

        return gearbox_config_excitation
