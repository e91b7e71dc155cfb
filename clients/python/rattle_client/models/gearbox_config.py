from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.gearbox_config_excitation_type_0 import GearboxConfigExcitationType0
    from ..models.gearbox_config_excitation_type_1 import GearboxConfigExcitationType1
    from ..models.gearbox_config_excitation_type_2 import GearboxConfigExcitationType2
    from ..models.gearbox_config_gear_pairs import GearboxConfigGearPairs
    from ..models.gearbox_config_input_shaft import GearboxConfigInputShaft
    from ..models.gearbox_config_lubricant_type_0 import GearboxConfigLubricantType0
    from ..models.gearbox_config_lubricant_type_1 import GearboxConfigLubricantType1
    from ..models.gearbox_config_modal import GearboxConfigModal
    from ..models.gearbox_config_output_shafts import GearboxConfigOutputShafts
    from ..models.gearbox_config_physics import GearboxConfigPhysics
    from ..models.gearbox_config_simulation import GearboxConfigSimulation


T = TypeVar("T", bound="GearboxConfig")


@_attrs_define
class GearboxConfig:
    """A gearbox configuration, as `GET /api/v1/reference-config` returns it and `rattle simulate --config` reads it
    (docs/configuration.md). Units are in the field names where not SI; ranges are those validation checks.

        Attributes:
            excitation (GearboxConfigExcitationType0 | GearboxConfigExcitationType1 | GearboxConfigExcitationType2): `kind:
                fourier` (mean speed and engine orders) or `kind: measured` (samples against `time_s`, strictly increasing:
                `speed_rpm`, or `angle_rad`, of as many samples; the record repeats, so a speed record's last sample equals its
                first)
            gear_pairs (GearboxConfigGearPairs):
            input_shaft (GearboxConfigInputShaft):
            lubricant (GearboxConfigLubricantType0 | GearboxConfigLubricantType1): Exactly one of `viscosity_pa_s` (the
                dynamic viscosity) or `viscosity_temperature` (two points of the ASTM D341 line, the density and the oil
                temperature)
            output_shafts (GearboxConfigOutputShafts):
            simulation (GearboxConfigSimulation):
            modal (GearboxConfigModal | Unset):
            name (str | Unset):  Default: ''.
            physics (GearboxConfigPhysics | Unset):
    """

    excitation: (
        GearboxConfigExcitationType0
        | GearboxConfigExcitationType1
        | GearboxConfigExcitationType2
    )
    gear_pairs: GearboxConfigGearPairs
    input_shaft: GearboxConfigInputShaft
    lubricant: GearboxConfigLubricantType0 | GearboxConfigLubricantType1
    output_shafts: GearboxConfigOutputShafts
    simulation: GearboxConfigSimulation
    modal: GearboxConfigModal | Unset = UNSET
    name: str | Unset = ""
    physics: GearboxConfigPhysics | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.gearbox_config_excitation_type_0 import (
            GearboxConfigExcitationType0,
        )
        from ..models.gearbox_config_excitation_type_1 import (
            GearboxConfigExcitationType1,
        )
        from ..models.gearbox_config_lubricant_type_0 import GearboxConfigLubricantType0

        excitation: dict[str, Any]
        if isinstance(self.excitation, GearboxConfigExcitationType0) or isinstance(
            self.excitation, GearboxConfigExcitationType1
        ):
            excitation = self.excitation.to_dict()
        else:
            excitation = self.excitation.to_dict()

        gear_pairs = self.gear_pairs.to_dict()

        input_shaft = self.input_shaft.to_dict()

        lubricant: dict[str, Any]
        if isinstance(self.lubricant, GearboxConfigLubricantType0):
            lubricant = self.lubricant.to_dict()
        else:
            lubricant = self.lubricant.to_dict()

        output_shafts = self.output_shafts.to_dict()

        simulation = self.simulation.to_dict()

        modal: dict[str, Any] | Unset = UNSET
        if not isinstance(self.modal, Unset):
            modal = self.modal.to_dict()

        name = self.name

        physics: dict[str, Any] | Unset = UNSET
        if not isinstance(self.physics, Unset):
            physics = self.physics.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "excitation": excitation,
                "gear_pairs": gear_pairs,
                "input_shaft": input_shaft,
                "lubricant": lubricant,
                "output_shafts": output_shafts,
                "simulation": simulation,
            }
        )
        if modal is not UNSET:
            field_dict["modal"] = modal
        if name is not UNSET:
            field_dict["name"] = name
        if physics is not UNSET:
            field_dict["physics"] = physics

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gearbox_config_excitation_type_0 import (
            GearboxConfigExcitationType0,
        )
        from ..models.gearbox_config_excitation_type_1 import (
            GearboxConfigExcitationType1,
        )
        from ..models.gearbox_config_excitation_type_2 import (
            GearboxConfigExcitationType2,
        )
        from ..models.gearbox_config_gear_pairs import GearboxConfigGearPairs
        from ..models.gearbox_config_input_shaft import GearboxConfigInputShaft
        from ..models.gearbox_config_lubricant_type_0 import GearboxConfigLubricantType0
        from ..models.gearbox_config_lubricant_type_1 import GearboxConfigLubricantType1
        from ..models.gearbox_config_modal import GearboxConfigModal
        from ..models.gearbox_config_output_shafts import GearboxConfigOutputShafts
        from ..models.gearbox_config_physics import GearboxConfigPhysics
        from ..models.gearbox_config_simulation import GearboxConfigSimulation

        d = dict(src_dict)

        def _parse_excitation(
            data: object,
        ) -> (
            GearboxConfigExcitationType0
            | GearboxConfigExcitationType1
            | GearboxConfigExcitationType2
        ):
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                excitation_type_0 = GearboxConfigExcitationType0.from_dict(data)

                return excitation_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                excitation_type_1 = GearboxConfigExcitationType1.from_dict(data)

                return excitation_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            excitation_type_2 = GearboxConfigExcitationType2.from_dict(data)

            return excitation_type_2

        excitation = _parse_excitation(d.pop("excitation"))

        gear_pairs = GearboxConfigGearPairs.from_dict(d.pop("gear_pairs"))

        input_shaft = GearboxConfigInputShaft.from_dict(d.pop("input_shaft"))

        def _parse_lubricant(
            data: object,
        ) -> GearboxConfigLubricantType0 | GearboxConfigLubricantType1:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                lubricant_type_0 = GearboxConfigLubricantType0.from_dict(data)

                return lubricant_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            lubricant_type_1 = GearboxConfigLubricantType1.from_dict(data)

            return lubricant_type_1

        lubricant = _parse_lubricant(d.pop("lubricant"))

        output_shafts = GearboxConfigOutputShafts.from_dict(d.pop("output_shafts"))

        simulation = GearboxConfigSimulation.from_dict(d.pop("simulation"))

        _modal = d.pop("modal", UNSET)
        modal: GearboxConfigModal | Unset
        if isinstance(_modal, Unset):
            modal = UNSET
        else:
            modal = GearboxConfigModal.from_dict(_modal)

        name = d.pop("name", UNSET)

        _physics = d.pop("physics", UNSET)
        physics: GearboxConfigPhysics | Unset
        if isinstance(_physics, Unset):
            physics = UNSET
        else:
            physics = GearboxConfigPhysics.from_dict(_physics)

        gearbox_config = cls(
            excitation=excitation,
            gear_pairs=gear_pairs,
            input_shaft=input_shaft,
            lubricant=lubricant,
            output_shafts=output_shafts,
            simulation=simulation,
            modal=modal,
            name=name,
            physics=physics,
        )

        return gearbox_config
