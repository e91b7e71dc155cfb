from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.allowed import Allowed


T = TypeVar("T", bound="FieldError")


@_attrs_define
class FieldError:
    """One problem of a configuration or a request.

    Attributes:
        field (str): Path of the offending field, e.g. `gear_pairs.3rd.backlash_um`.
        message (str): What is wrong, with the value and the allowed range.
        allowed (Allowed | None | Unset):
    """

    field: str
    message: str
    allowed: Allowed | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.allowed import Allowed

        field = self.field

        message = self.message

        allowed: dict[str, Any] | None | Unset
        if isinstance(self.allowed, Unset):
            allowed = UNSET
        elif isinstance(self.allowed, Allowed):
            allowed = self.allowed.to_dict()
        else:
            allowed = self.allowed

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "field": field,
                "message": message,
            }
        )
        if allowed is not UNSET:
            field_dict["allowed"] = allowed

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.allowed import Allowed

        d = dict(src_dict)
        field = d.pop("field")

        message = d.pop("message")

        def _parse_allowed(data: object) -> Allowed | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                allowed_type_1 = Allowed.from_dict(data)

                return allowed_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Allowed | None | Unset, data)

        allowed = _parse_allowed(d.pop("allowed", UNSET))

        field_error = cls(
            field=field,
            message=message,
            allowed=allowed,
        )

        field_error.additional_properties = d
        return field_error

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
