from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define

from ..models.gearbox_config_modal_reference_film import GearboxConfigModalReferenceFilm
from ..types import UNSET, Unset

T = TypeVar("T", bound="GearboxConfigModal")


@_attrs_define
class GearboxConfigModal:
    """
    Attributes:
        reference_film (GearboxConfigModalReferenceFilm | Unset):  Default: GearboxConfigModalReferenceFilm.PER_MESH.
    """

    reference_film: GearboxConfigModalReferenceFilm | Unset = (
        GearboxConfigModalReferenceFilm.PER_MESH
    )

    def to_dict(self) -> dict[str, Any]:
        reference_film: str | Unset = UNSET
        if not isinstance(self.reference_film, Unset):
            reference_film = self.reference_film.value

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if reference_film is not UNSET:
            field_dict["reference_film"] = reference_film

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        _reference_film = d.pop("reference_film", UNSET)
        reference_film: GearboxConfigModalReferenceFilm | Unset
        if isinstance(_reference_film, Unset):
            reference_film = UNSET
        else:
            reference_film = GearboxConfigModalReferenceFilm(_reference_film)

        gearbox_config_modal = cls(
            reference_film=reference_film,
        )

        return gearbox_config_modal
