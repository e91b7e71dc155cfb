from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

from ..models.gearbox_config_physics_contact_length import (
    GearboxConfigPhysicsContactLength,
)
from ..models.gearbox_config_physics_friction_arm import GearboxConfigPhysicsFrictionArm
from ..models.gearbox_config_physics_squeeze_load import GearboxConfigPhysicsSqueezeLoad
from ..types import UNSET, Unset

T = TypeVar("T", bound="GearboxConfigPhysics")


@_attrs_define
class GearboxConfigPhysics:
    """
    Attributes:
        contact_length (GearboxConfigPhysicsContactLength | Unset):  Default: GearboxConfigPhysicsContactLength.HELICAL.
        film_floor_nm (float | Unset): Unit: nm Default: 2.0.
        flank_friction (bool | Unset):  Default: True.
        friction_arm (GearboxConfigPhysicsFrictionArm | Unset):  Default:
            GearboxConfigPhysicsFrictionArm.CONTACT_RADIUS.
        impact_level_um (float | Unset): Unit: um Default: 5.0.
        needle_drag (bool | Unset):  Default: True.
        rearm_level_um (float | Unset): Unit: um Default: 10.0.
        squeeze_film (bool | Unset):  Default: True.
        squeeze_load (GearboxConfigPhysicsSqueezeLoad | Unset):  Default: GearboxConfigPhysicsSqueezeLoad.INLET_HALF.
    """

    contact_length: GearboxConfigPhysicsContactLength | Unset = (
        GearboxConfigPhysicsContactLength.HELICAL
    )
    film_floor_nm: float | Unset = 2.0
    flank_friction: bool | Unset = True
    friction_arm: GearboxConfigPhysicsFrictionArm | Unset = (
        GearboxConfigPhysicsFrictionArm.CONTACT_RADIUS
    )
    impact_level_um: float | Unset = 5.0
    needle_drag: bool | Unset = True
    rearm_level_um: float | Unset = 10.0
    squeeze_film: bool | Unset = True
    squeeze_load: GearboxConfigPhysicsSqueezeLoad | Unset = (
        GearboxConfigPhysicsSqueezeLoad.INLET_HALF
    )

    def to_dict(self) -> dict[str, Any]:
        contact_length: str | Unset = UNSET
        if not isinstance(self.contact_length, Unset):
            contact_length = self.contact_length.value

        film_floor_nm = self.film_floor_nm

        flank_friction = self.flank_friction

        friction_arm: str | Unset = UNSET
        if not isinstance(self.friction_arm, Unset):
            friction_arm = self.friction_arm.value

        impact_level_um = self.impact_level_um

        needle_drag = self.needle_drag

        rearm_level_um = self.rearm_level_um

        squeeze_film = self.squeeze_film

        squeeze_load: str | Unset = UNSET
        if not isinstance(self.squeeze_load, Unset):
            squeeze_load = self.squeeze_load.value

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if contact_length is not UNSET:
            field_dict["contact_length"] = contact_length
        if film_floor_nm is not UNSET:
            field_dict["film_floor_nm"] = film_floor_nm
        if flank_friction is not UNSET:
            field_dict["flank_friction"] = flank_friction
        if friction_arm is not UNSET:
            field_dict["friction_arm"] = friction_arm
        if impact_level_um is not UNSET:
            field_dict["impact_level_um"] = impact_level_um
        if needle_drag is not UNSET:
            field_dict["needle_drag"] = needle_drag
        if rearm_level_um is not UNSET:
            field_dict["rearm_level_um"] = rearm_level_um
        if squeeze_film is not UNSET:
            field_dict["squeeze_film"] = squeeze_film
        if squeeze_load is not UNSET:
            field_dict["squeeze_load"] = squeeze_load

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        _contact_length = d.pop("contact_length", UNSET)
        contact_length: GearboxConfigPhysicsContactLength | Unset
        if isinstance(_contact_length, Unset):
            contact_length = UNSET
        else:
            contact_length = GearboxConfigPhysicsContactLength(_contact_length)

        film_floor_nm = d.pop("film_floor_nm", UNSET)

        flank_friction = d.pop("flank_friction", UNSET)

        _friction_arm = d.pop("friction_arm", UNSET)
        friction_arm: GearboxConfigPhysicsFrictionArm | Unset
        if isinstance(_friction_arm, Unset):
            friction_arm = UNSET
        else:
            friction_arm = GearboxConfigPhysicsFrictionArm(_friction_arm)

        impact_level_um = d.pop("impact_level_um", UNSET)

        needle_drag = d.pop("needle_drag", UNSET)

        rearm_level_um = d.pop("rearm_level_um", UNSET)

        squeeze_film = d.pop("squeeze_film", UNSET)

        _squeeze_load = d.pop("squeeze_load", UNSET)
        squeeze_load: GearboxConfigPhysicsSqueezeLoad | Unset
        if isinstance(_squeeze_load, Unset):
            squeeze_load = UNSET
        else:
            squeeze_load = GearboxConfigPhysicsSqueezeLoad(_squeeze_load)

        gearbox_config_physics = cls(
            contact_length=contact_length,
            film_floor_nm=film_floor_nm,
            flank_friction=flank_friction,
            friction_arm=friction_arm,
            impact_level_um=impact_level_um,
            needle_drag=needle_drag,
            rearm_level_um=rearm_level_um,
            squeeze_film=squeeze_film,
            squeeze_load=squeeze_load,
        )

        return gearbox_config_physics
