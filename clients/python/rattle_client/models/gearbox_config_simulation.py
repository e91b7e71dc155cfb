from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="GearboxConfigSimulation")


@_attrs_define
class GearboxConfigSimulation:
    """
    Attributes:
        discard_s (float): Unit: s
        duration_s (float): Unit: s
        integrator (str | Unset):  Default: 'dopri5'.
        max_film_change (float | Unset):  Default: 0.1.
        sample_rate_hz (float | Unset): Unit: Hz Default: 12000.0.
        step_s (float | Unset): Unit: s Default: 1e-06.
        tolerance (float | Unset):  Default: 1e-06.
    """

    discard_s: float
    duration_s: float
    integrator: str | Unset = "dopri5"
    max_film_change: float | Unset = 0.1
    sample_rate_hz: float | Unset = 12000.0
    step_s: float | Unset = 1e-06
    tolerance: float | Unset = 1e-06
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        discard_s = self.discard_s

        duration_s = self.duration_s

        integrator = self.integrator

        max_film_change = self.max_film_change

        sample_rate_hz = self.sample_rate_hz

        step_s = self.step_s

        tolerance = self.tolerance

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "discard_s": discard_s,
                "duration_s": duration_s,
            }
        )
        if integrator is not UNSET:
            field_dict["integrator"] = integrator
        if max_film_change is not UNSET:
            field_dict["max_film_change"] = max_film_change
        if sample_rate_hz is not UNSET:
            field_dict["sample_rate_hz"] = sample_rate_hz
        if step_s is not UNSET:
            field_dict["step_s"] = step_s
        if tolerance is not UNSET:
            field_dict["tolerance"] = tolerance

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        discard_s = d.pop("discard_s")

        duration_s = d.pop("duration_s")

        integrator = d.pop("integrator", UNSET)

        max_film_change = d.pop("max_film_change", UNSET)

        sample_rate_hz = d.pop("sample_rate_hz", UNSET)

        step_s = d.pop("step_s", UNSET)

        tolerance = d.pop("tolerance", UNSET)

        gearbox_config_simulation = cls(
            discard_s=discard_s,
            duration_s=duration_s,
            integrator=integrator,
            max_film_change=max_film_change,
            sample_rate_hz=sample_rate_hz,
            step_s=step_s,
            tolerance=tolerance,
        )

        gearbox_config_simulation.additional_properties = d
        return gearbox_config_simulation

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
