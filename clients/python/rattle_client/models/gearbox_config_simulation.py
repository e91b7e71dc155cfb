from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

from ..models.gearbox_config_simulation_integrator import (
    GearboxConfigSimulationIntegrator,
)
from ..types import UNSET, Unset

T = TypeVar("T", bound="GearboxConfigSimulation")


@_attrs_define
class GearboxConfigSimulation:
    """
    Attributes:
        discard_s (float): Unit: s
        duration_s (float): Unit: s
        integrator (GearboxConfigSimulationIntegrator | Unset):  Default: GearboxConfigSimulationIntegrator.DOPRI5.
        max_film_change (float | Unset):  Default: 0.1.
        sample_rate_hz (float | Unset): Unit: Hz Default: 12000.0.
        step_s (float | Unset): Unit: s Default: 1e-06.
        tolerance (float | Unset):  Default: 1e-06.
    """

    discard_s: float
    duration_s: float
    integrator: GearboxConfigSimulationIntegrator | Unset = (
        GearboxConfigSimulationIntegrator.DOPRI5
    )
    max_film_change: float | Unset = 0.1
    sample_rate_hz: float | Unset = 12000.0
    step_s: float | Unset = 1e-06
    tolerance: float | Unset = 1e-06

    def to_dict(self) -> dict[str, Any]:
        discard_s = self.discard_s

        duration_s = self.duration_s

        integrator: str | Unset = UNSET
        if not isinstance(self.integrator, Unset):
            integrator = self.integrator.value

        max_film_change = self.max_film_change

        sample_rate_hz = self.sample_rate_hz

        step_s = self.step_s

        tolerance = self.tolerance

        field_dict: dict[str, Any] = {}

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

        _integrator = d.pop("integrator", UNSET)
        integrator: GearboxConfigSimulationIntegrator | Unset
        if isinstance(_integrator, Unset):
            integrator = UNSET
        else:
            integrator = GearboxConfigSimulationIntegrator(_integrator)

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

        return gearbox_config_simulation
