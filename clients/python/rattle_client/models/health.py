from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="Health")


@_attrs_define
class Health:
    """The health report.

    Attributes:
        model_version (str): Version of the model that computes results.
        queue_capacity (int): Capacity of the queue.
        queued (int): Jobs waiting.
        running (int): Jobs running: in this process (SQLite), or in every process sharing the database
            (PostgreSQL).
        status (str): Always `ok` (otherwise the answer is a 503 problem).
        workers (int): Simulations run at the same time: by this process (SQLite), or by every process
            sharing the database that was seen within a lease (PostgreSQL: servers and `rattle
            worker` processes; 0 when none runs jobs).
    """

    model_version: str
    queue_capacity: int
    queued: int
    running: int
    status: str
    workers: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        model_version = self.model_version

        queue_capacity = self.queue_capacity

        queued = self.queued

        running = self.running

        status = self.status

        workers = self.workers

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "model_version": model_version,
                "queue_capacity": queue_capacity,
                "queued": queued,
                "running": running,
                "status": status,
                "workers": workers,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        model_version = d.pop("model_version")

        queue_capacity = d.pop("queue_capacity")

        queued = d.pop("queued")

        running = d.pop("running")

        status = d.pop("status")

        workers = d.pop("workers")

        health = cls(
            model_version=model_version,
            queue_capacity=queue_capacity,
            queued=queued,
            running=running,
            status=status,
            workers=workers,
        )

        health.additional_properties = d
        return health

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
