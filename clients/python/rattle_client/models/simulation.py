from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.status import Status
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.links import Links
    from ..models.simulation_config_type_0 import SimulationConfigType0


T = TypeVar("T", bound="Simulation")


@_attrs_define
class Simulation:
    """A simulation job.

    Attributes:
        attempts (int): Runs of the job that ended by themselves (succeeded or failed, at most 1), or the
            one running. A run cut short by the server process dying does not count.
        created_at (str): When it was submitted (RFC 3339).
        id (str): Random id (also the share link `/r/{id}`).
        interruptions (int): Runs cut short by the server process dying (kill -9, a crash), each resumed from the
            start by the next process; after 10 the job is given up.
        links (Links): Links of a job.
        model_version (str): Model version the job runs under.
        progress (float): Fraction done, 0 to 1.
        reused (bool): True when a submission found this identical configuration already computed (`200`)
            or being computed (`202`) under the same model version: that job is answered instead
            of computing again.
        status (Status): The state of a job.
        config (None | SimulationConfigType0 | Unset): The validated configuration the job runs (only in `GET
            /api/v1/simulations/{id}`, not
            in lists and submissions): what a shared link's reader opens to edit and run again.
        error (None | str | Unset): Why it failed.
        finished_at (None | str | Unset): When it finished.
        started_at (None | str | Unset): When its (last) run started.
    """

    attempts: int
    created_at: str
    id: str
    interruptions: int
    links: Links
    model_version: str
    progress: float
    reused: bool
    status: Status
    config: None | SimulationConfigType0 | Unset = UNSET
    error: None | str | Unset = UNSET
    finished_at: None | str | Unset = UNSET
    started_at: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.simulation_config_type_0 import SimulationConfigType0

        attempts = self.attempts

        created_at = self.created_at

        id = self.id

        interruptions = self.interruptions

        links = self.links.to_dict()

        model_version = self.model_version

        progress = self.progress

        reused = self.reused

        status = self.status.value

        config: dict[str, Any] | None | Unset
        if isinstance(self.config, Unset):
            config = UNSET
        elif isinstance(self.config, SimulationConfigType0):
            config = self.config.to_dict()
        else:
            config = self.config

        error: None | str | Unset
        if isinstance(self.error, Unset):
            error = UNSET
        else:
            error = self.error

        finished_at: None | str | Unset
        if isinstance(self.finished_at, Unset):
            finished_at = UNSET
        else:
            finished_at = self.finished_at

        started_at: None | str | Unset
        if isinstance(self.started_at, Unset):
            started_at = UNSET
        else:
            started_at = self.started_at

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "attempts": attempts,
                "created_at": created_at,
                "id": id,
                "interruptions": interruptions,
                "links": links,
                "model_version": model_version,
                "progress": progress,
                "reused": reused,
                "status": status,
            }
        )
        if config is not UNSET:
            field_dict["config"] = config
        if error is not UNSET:
            field_dict["error"] = error
        if finished_at is not UNSET:
            field_dict["finished_at"] = finished_at
        if started_at is not UNSET:
            field_dict["started_at"] = started_at

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.links import Links
        from ..models.simulation_config_type_0 import SimulationConfigType0

        d = dict(src_dict)
        attempts = d.pop("attempts")

        created_at = d.pop("created_at")

        id = d.pop("id")

        interruptions = d.pop("interruptions")

        links = Links.from_dict(d.pop("links"))

        model_version = d.pop("model_version")

        progress = d.pop("progress")

        reused = d.pop("reused")

        status = Status(d.pop("status"))

        def _parse_config(data: object) -> None | SimulationConfigType0 | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                config_type_0 = SimulationConfigType0.from_dict(data)

                return config_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | SimulationConfigType0 | Unset, data)

        config = _parse_config(d.pop("config", UNSET))

        def _parse_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        error = _parse_error(d.pop("error", UNSET))

        def _parse_finished_at(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        finished_at = _parse_finished_at(d.pop("finished_at", UNSET))

        def _parse_started_at(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        started_at = _parse_started_at(d.pop("started_at", UNSET))

        simulation = cls(
            attempts=attempts,
            created_at=created_at,
            id=id,
            interruptions=interruptions,
            links=links,
            model_version=model_version,
            progress=progress,
            reused=reused,
            status=status,
            config=config,
            error=error,
            finished_at=finished_at,
            started_at=started_at,
        )

        simulation.additional_properties = d
        return simulation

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
