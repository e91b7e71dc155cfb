from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="Allowed")


@_attrs_define
class Allowed:
    """What a refused field allows (`model::ranges::Allowed`): a range or a list of values.

    Attributes:
        integer (bool | Unset): Whether only whole numbers are allowed (absent: any number).
        max_ (float | None | Unset): Largest value allowed.
        min_ (float | None | Unset): Smallest value allowed (excluded when `min_exclusive`).
        min_exclusive (bool | Unset): Whether `min` itself is refused (absent: allowed).
        one_of (list[str] | None | Unset): The values allowed, when the field is a choice.
        unit (None | str | Unset): Unit of `min` and `max`; `entries` or `characters` where they bound a list's or a
            name's length.
    """

    integer: bool | Unset = UNSET
    max_: float | None | Unset = UNSET
    min_: float | None | Unset = UNSET
    min_exclusive: bool | Unset = UNSET
    one_of: list[str] | None | Unset = UNSET
    unit: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        integer = self.integer

        max_: float | None | Unset
        if isinstance(self.max_, Unset):
            max_ = UNSET
        else:
            max_ = self.max_

        min_: float | None | Unset
        if isinstance(self.min_, Unset):
            min_ = UNSET
        else:
            min_ = self.min_

        min_exclusive = self.min_exclusive

        one_of: list[str] | None | Unset
        if isinstance(self.one_of, Unset):
            one_of = UNSET
        elif isinstance(self.one_of, list):
            one_of = self.one_of

        else:
            one_of = self.one_of

        unit: None | str | Unset
        if isinstance(self.unit, Unset):
            unit = UNSET
        else:
            unit = self.unit

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({})
        if integer is not UNSET:
            field_dict["integer"] = integer
        if max_ is not UNSET:
            field_dict["max"] = max_
        if min_ is not UNSET:
            field_dict["min"] = min_
        if min_exclusive is not UNSET:
            field_dict["min_exclusive"] = min_exclusive
        if one_of is not UNSET:
            field_dict["one_of"] = one_of
        if unit is not UNSET:
            field_dict["unit"] = unit

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        integer = d.pop("integer", UNSET)

        def _parse_max_(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        max_ = _parse_max_(d.pop("max", UNSET))

        def _parse_min_(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        min_ = _parse_min_(d.pop("min", UNSET))

        min_exclusive = d.pop("min_exclusive", UNSET)

        def _parse_one_of(data: object) -> list[str] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                one_of_type_0 = cast(list[str], data)

                return one_of_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[str] | None | Unset, data)

        one_of = _parse_one_of(d.pop("one_of", UNSET))

        def _parse_unit(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        unit = _parse_unit(d.pop("unit", UNSET))

        allowed = cls(
            integer=integer,
            max_=max_,
            min_=min_,
            min_exclusive=min_exclusive,
            one_of=one_of,
            unit=unit,
        )

        allowed.additional_properties = d
        return allowed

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
