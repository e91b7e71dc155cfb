from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="GearboxConfigModal")


@_attrs_define
class GearboxConfigModal:
    """
    Attributes:
        reference_film (str | Unset):  Default: 'per_mesh'.
    """

    reference_film: str | Unset = "per_mesh"
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        reference_film = self.reference_film

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({})
        if reference_film is not UNSET:
            field_dict["reference_film"] = reference_film

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        reference_film = d.pop("reference_film", UNSET)

        gearbox_config_modal = cls(
            reference_film=reference_film,
        )

        gearbox_config_modal.additional_properties = d
        return gearbox_config_modal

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
