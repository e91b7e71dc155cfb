from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.gearbox_config_gear_pairs_1_st_needle_bearing import (
        GearboxConfigGearPairs1StNeedleBearing,
    )


T = TypeVar("T", bound="GearboxConfigGearPairs1St")


@_attrs_define
class GearboxConfigGearPairs1St:
    """
    Attributes:
        backlash_um (float): Unit: um
        centre_distance_mm (float): Unit: mm
        face_width_mm (float): Unit: mm
        helix_angle_deg (float): Unit: deg
        needle_bearing (GearboxConfigGearPairs1StNeedleBearing):
        normal_module_mm (float): Unit: mm
        normal_pressure_angle_deg (float): Unit: deg
        pinion_teeth (int):
        reference_film_um (float): Unit: um
        wheel_inertia_kg_m2 (float): Unit: kg m^2
        wheel_teeth (int):
        addendum_coefficient (float | Unset):  Default: 1.0.
        pinion_clocking_deg (float | Unset): Unit: deg
        pinion_inertia_kg_m2 (float | Unset): Unit: kg m^2
        pinion_profile_shift (float | Unset):  Default: 0.0.
        reference_coast_film_um (float | Unset): Unit: um
        wheel_profile_shift (float | Unset):  Default: 0.0.
    """

    backlash_um: float
    centre_distance_mm: float
    face_width_mm: float
    helix_angle_deg: float
    needle_bearing: GearboxConfigGearPairs1StNeedleBearing
    normal_module_mm: float
    normal_pressure_angle_deg: float
    pinion_teeth: int
    reference_film_um: float
    wheel_inertia_kg_m2: float
    wheel_teeth: int
    addendum_coefficient: float | Unset = 1.0
    pinion_clocking_deg: float | Unset = UNSET
    pinion_inertia_kg_m2: float | Unset = UNSET
    pinion_profile_shift: float | Unset = 0.0
    reference_coast_film_um: float | Unset = UNSET
    wheel_profile_shift: float | Unset = 0.0

    def to_dict(self) -> dict[str, Any]:
        backlash_um = self.backlash_um

        centre_distance_mm = self.centre_distance_mm

        face_width_mm = self.face_width_mm

        helix_angle_deg = self.helix_angle_deg

        needle_bearing = self.needle_bearing.to_dict()

        normal_module_mm = self.normal_module_mm

        normal_pressure_angle_deg = self.normal_pressure_angle_deg

        pinion_teeth = self.pinion_teeth

        reference_film_um = self.reference_film_um

        wheel_inertia_kg_m2 = self.wheel_inertia_kg_m2

        wheel_teeth = self.wheel_teeth

        addendum_coefficient = self.addendum_coefficient

        pinion_clocking_deg = self.pinion_clocking_deg

        pinion_inertia_kg_m2 = self.pinion_inertia_kg_m2

        pinion_profile_shift = self.pinion_profile_shift

        reference_coast_film_um = self.reference_coast_film_um

        wheel_profile_shift = self.wheel_profile_shift

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "backlash_um": backlash_um,
                "centre_distance_mm": centre_distance_mm,
                "face_width_mm": face_width_mm,
                "helix_angle_deg": helix_angle_deg,
                "needle_bearing": needle_bearing,
                "normal_module_mm": normal_module_mm,
                "normal_pressure_angle_deg": normal_pressure_angle_deg,
                "pinion_teeth": pinion_teeth,
                "reference_film_um": reference_film_um,
                "wheel_inertia_kg_m2": wheel_inertia_kg_m2,
                "wheel_teeth": wheel_teeth,
            }
        )
        if addendum_coefficient is not UNSET:
            field_dict["addendum_coefficient"] = addendum_coefficient
        if pinion_clocking_deg is not UNSET:
            field_dict["pinion_clocking_deg"] = pinion_clocking_deg
        if pinion_inertia_kg_m2 is not UNSET:
            field_dict["pinion_inertia_kg_m2"] = pinion_inertia_kg_m2
        if pinion_profile_shift is not UNSET:
            field_dict["pinion_profile_shift"] = pinion_profile_shift
        if reference_coast_film_um is not UNSET:
            field_dict["reference_coast_film_um"] = reference_coast_film_um
        if wheel_profile_shift is not UNSET:
            field_dict["wheel_profile_shift"] = wheel_profile_shift

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gearbox_config_gear_pairs_1_st_needle_bearing import (
            GearboxConfigGearPairs1StNeedleBearing,
        )

        d = dict(src_dict)
        backlash_um = d.pop("backlash_um")

        centre_distance_mm = d.pop("centre_distance_mm")

        face_width_mm = d.pop("face_width_mm")

        helix_angle_deg = d.pop("helix_angle_deg")

        needle_bearing = GearboxConfigGearPairs1StNeedleBearing.from_dict(
            d.pop("needle_bearing")
        )

        normal_module_mm = d.pop("normal_module_mm")

        normal_pressure_angle_deg = d.pop("normal_pressure_angle_deg")

        pinion_teeth = d.pop("pinion_teeth")

        reference_film_um = d.pop("reference_film_um")

        wheel_inertia_kg_m2 = d.pop("wheel_inertia_kg_m2")

        wheel_teeth = d.pop("wheel_teeth")

        addendum_coefficient = d.pop("addendum_coefficient", UNSET)

        pinion_clocking_deg = d.pop("pinion_clocking_deg", UNSET)

        pinion_inertia_kg_m2 = d.pop("pinion_inertia_kg_m2", UNSET)

        pinion_profile_shift = d.pop("pinion_profile_shift", UNSET)

        reference_coast_film_um = d.pop("reference_coast_film_um", UNSET)

        wheel_profile_shift = d.pop("wheel_profile_shift", UNSET)

        gearbox_config_gear_pairs_1_st = cls(
            backlash_um=backlash_um,
            centre_distance_mm=centre_distance_mm,
            face_width_mm=face_width_mm,
            helix_angle_deg=helix_angle_deg,
            needle_bearing=needle_bearing,
            normal_module_mm=normal_module_mm,
            normal_pressure_angle_deg=normal_pressure_angle_deg,
            pinion_teeth=pinion_teeth,
            reference_film_um=reference_film_um,
            wheel_inertia_kg_m2=wheel_inertia_kg_m2,
            wheel_teeth=wheel_teeth,
            addendum_coefficient=addendum_coefficient,
            pinion_clocking_deg=pinion_clocking_deg,
            pinion_inertia_kg_m2=pinion_inertia_kg_m2,
            pinion_profile_shift=pinion_profile_shift,
            reference_coast_film_um=reference_coast_film_um,
            wheel_profile_shift=wheel_profile_shift,
        )

        return gearbox_config_gear_pairs_1_st
