from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="GearboxConfigPhysics")


@_attrs_define
class GearboxConfigPhysics:
    """
    Attributes:
        contact_length (str | Unset):  Default: 'helical'.
        film_floor_nm (float | Unset): Unit: nm Default: 2.0.
        flank_friction (bool | Unset):  Default: True.
        friction_arm (str | Unset):  Default: 'contact_radius'.
        impact_level_um (float | Unset): Unit: um Default: 5.0.
        needle_drag (bool | Unset):  Default: True.
        rearm_level_um (float | Unset): Unit: um Default: 10.0.
        squeeze_film (bool | Unset):  Default: True.
        squeeze_load (str | Unset):  Default: 'inlet_half'.
    """

    contact_length: str | Unset = "helical"
    film_floor_nm: float | Unset = 2.0
    flank_friction: bool | Unset = True
    friction_arm: str | Unset = "contact_radius"
    impact_level_um: float | Unset = 5.0
    needle_drag: bool | Unset = True
    rearm_level_um: float | Unset = 10.0
    squeeze_film: bool | Unset = True
    squeeze_load: str | Unset = "inlet_half"
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        contact_length = self.contact_length

        film_floor_nm = self.film_floor_nm

        flank_friction = self.flank_friction

        friction_arm = self.friction_arm

        impact_level_um = self.impact_level_um

        needle_drag = self.needle_drag

        rearm_level_um = self.rearm_level_um

        squeeze_film = self.squeeze_film

        squeeze_load = self.squeeze_load

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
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
        contact_length = d.pop("contact_length", UNSET)

        film_floor_nm = d.pop("film_floor_nm", UNSET)

        flank_friction = d.pop("flank_friction", UNSET)

        friction_arm = d.pop("friction_arm", UNSET)

        impact_level_um = d.pop("impact_level_um", UNSET)

        needle_drag = d.pop("needle_drag", UNSET)

        rearm_level_um = d.pop("rearm_level_um", UNSET)

        squeeze_film = d.pop("squeeze_film", UNSET)

        squeeze_load = d.pop("squeeze_load", UNSET)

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

        gearbox_config_physics.additional_properties = d
        return gearbox_config_physics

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
