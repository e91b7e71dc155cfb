from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.gate import Gate
    from ..models.progress import Progress
    from ..models.study_member import StudyMember
    from ..models.study_spec import StudySpec
    from ..models.study_summary import StudySummary


T = TypeVar("T", bound="Study")


@_attrs_define
class Study:
    """A study.

    Attributes:
        created_at (int): Submission time, ms since the epoch.
        id (str): Random id (the study's share link is `/s/{id}` on the page).
        members (list[StudyMember]): The members.
        name (str): Its name.
        progress (Progress): Members done and in all.
        spec (StudySpec): The request.
        status (str): `queued` (no member started), `running`, `succeeded` (every member), `failed` (every
            member done, some failed) or `cancelled`.
        summary (StudySummary): What the model makes of the members done so far (`model::study::summarize`).
        gate (Gate | None | Unset):
    """

    created_at: int
    id: str
    members: list[StudyMember]
    name: str
    progress: Progress
    spec: StudySpec
    status: str
    summary: StudySummary
    gate: Gate | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.gate import Gate

        created_at = self.created_at

        id = self.id

        members = []
        for members_item_data in self.members:
            members_item = members_item_data.to_dict()
            members.append(members_item)

        name = self.name

        progress = self.progress.to_dict()

        spec = self.spec.to_dict()

        status = self.status

        summary = self.summary.to_dict()

        gate: dict[str, Any] | None | Unset
        if isinstance(self.gate, Unset):
            gate = UNSET
        elif isinstance(self.gate, Gate):
            gate = self.gate.to_dict()
        else:
            gate = self.gate

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "created_at": created_at,
                "id": id,
                "members": members,
                "name": name,
                "progress": progress,
                "spec": spec,
                "status": status,
                "summary": summary,
            }
        )
        if gate is not UNSET:
            field_dict["gate"] = gate

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gate import Gate
        from ..models.progress import Progress
        from ..models.study_member import StudyMember
        from ..models.study_spec import StudySpec
        from ..models.study_summary import StudySummary

        d = dict(src_dict)
        created_at = d.pop("created_at")

        id = d.pop("id")

        members = []
        _members = d.pop("members")
        for members_item_data in _members:
            members_item = StudyMember.from_dict(members_item_data)

            members.append(members_item)

        name = d.pop("name")

        progress = Progress.from_dict(d.pop("progress"))

        spec = StudySpec.from_dict(d.pop("spec"))

        status = d.pop("status")

        summary = StudySummary.from_dict(d.pop("summary"))

        def _parse_gate(data: object) -> Gate | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                gate_type_1 = Gate.from_dict(data)

                return gate_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(Gate | None | Unset, data)

        gate = _parse_gate(d.pop("gate", UNSET))

        study = cls(
            created_at=created_at,
            id=id,
            members=members,
            name=name,
            progress=progress,
            spec=spec,
            status=status,
            summary=summary,
            gate=gate,
        )

        study.additional_properties = d
        return study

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
