from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define

from ..models.gearbox_config_excitation_type_0_kind import (
    GearboxConfigExcitationType0Kind,
)

if TYPE_CHECKING:
    from ..models.gearbox_config_excitation_type_0_orders_item import (
        GearboxConfigExcitationType0OrdersItem,
    )


T = TypeVar("T", bound="GearboxConfigExcitationType0")


@_attrs_define
class GearboxConfigExcitationType0:
    """
    Attributes:
        kind (GearboxConfigExcitationType0Kind):
        mean_speed_rpm (float): Unit: rpm
        orders (list[GearboxConfigExcitationType0OrdersItem]):
    """

    kind: GearboxConfigExcitationType0Kind
    mean_speed_rpm: float
    orders: list[GearboxConfigExcitationType0OrdersItem]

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
        from ..models.gearbox_config_excitation_type_0_orders_item import (
            GearboxConfigExcitationType0OrdersItem,
        )

        d = dict(src_dict)
        kind = GearboxConfigExcitationType0Kind(d.pop("kind"))

        mean_speed_rpm = d.pop("mean_speed_rpm")

        orders = []
        _orders = d.pop("orders")
        for orders_item_data in _orders:
            orders_item = GearboxConfigExcitationType0OrdersItem.from_dict(
                orders_item_data
            )

            orders.append(orders_item)

        gearbox_config_excitation_type_0 = cls(
            kind=kind,
            mean_speed_rpm=mean_speed_rpm,
            orders=orders,
        )

        return gearbox_config_excitation_type_0
