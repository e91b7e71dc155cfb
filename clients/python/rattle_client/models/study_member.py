from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.status import Status
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.study_member_metrics_type_0 import StudyMemberMetricsType0
    from ..models.study_member_parameters import StudyMemberParameters


T = TypeVar("T", bound="StudyMember")


@_attrs_define
class StudyMember:
    """One member of a study.

    Attributes:
        index (int): Position in the study.
        parameters (StudyMemberParameters): Parameter path -> value.
        simulation_id (str): Its simulation (open it at `/r/{simulation_id}` like any run).
        status (Status): The state of a job.
        metrics (None | StudyMemberMetricsType0 | Unset): Its metrics (shaped as a simulation's), once succeeded.
    """

    index: int
    parameters: StudyMemberParameters
    simulation_id: str
    status: Status
    metrics: None | StudyMemberMetricsType0 | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.study_member_metrics_type_0 import StudyMemberMetricsType0

        index = self.index

        parameters = self.parameters.to_dict()

        simulation_id = self.simulation_id

        status = self.status.value

        metrics: dict[str, Any] | None | Unset
        if isinstance(self.metrics, Unset):
            metrics = UNSET
        elif isinstance(self.metrics, StudyMemberMetricsType0):
            metrics = self.metrics.to_dict()
        else:
            metrics = self.metrics

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "index": index,
                "parameters": parameters,
                "simulation_id": simulation_id,
                "status": status,
            }
        )
        if metrics is not UNSET:
            field_dict["metrics"] = metrics

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.study_member_metrics_type_0 import StudyMemberMetricsType0
        from ..models.study_member_parameters import StudyMemberParameters

        d = dict(src_dict)
        index = d.pop("index")

        parameters = StudyMemberParameters.from_dict(d.pop("parameters"))

        simulation_id = d.pop("simulation_id")

        status = Status(d.pop("status"))

        def _parse_metrics(data: object) -> None | StudyMemberMetricsType0 | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                metrics_type_0 = StudyMemberMetricsType0.from_dict(data)

                return metrics_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | StudyMemberMetricsType0 | Unset, data)

        metrics = _parse_metrics(d.pop("metrics", UNSET))

        study_member = cls(
            index=index,
            parameters=parameters,
            simulation_id=simulation_id,
            status=status,
            metrics=metrics,
        )

        study_member.additional_properties = d
        return study_member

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
