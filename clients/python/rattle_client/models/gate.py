from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.gate_failure import GateFailure


T = TypeVar("T", bound="Gate")


@_attrs_define
class Gate:
    """The gate: criteria and the members that fail them.

    Attributes:
        criteria (list[str]): The criteria (`METRIC OP VALUE`), each failing a member when it holds.
        failures (list[GateFailure]): Members that fail a criterion: index and the criteria they fail, with the values.
        passed (bool): Whether every member is done and none fails.
    """

    criteria: list[str]
    failures: list[GateFailure]
    passed: bool
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        criteria = self.criteria

        failures = []
        for failures_item_data in self.failures:
            failures_item = failures_item_data.to_dict()
            failures.append(failures_item)

        passed = self.passed

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "criteria": criteria,
                "failures": failures,
                "passed": passed,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gate_failure import GateFailure

        d = dict(src_dict)
        criteria = cast(list[str], d.pop("criteria"))

        failures = []
        _failures = d.pop("failures")
        for failures_item_data in _failures:
            failures_item = GateFailure.from_dict(failures_item_data)

            failures.append(failures_item)

        passed = d.pop("passed")

        gate = cls(
            criteria=criteria,
            failures=failures,
            passed=passed,
        )

        gate.additional_properties = d
        return gate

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
