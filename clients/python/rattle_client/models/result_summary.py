from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="ResultSummary")


@_attrs_define
class ResultSummary:
    """The summary of a result (`summary_format` 1): `model_version`, `metrics`, `solver`, `geometry`, `peaks`, `modal`,
    `modal_run_mean`, `warnings` as in the full result of `rattle simulate`; `time_histories` (`sample_rate_hz`,
    `sample_count`, `start_s`, `end_s`); `channels` (the index of `/channels/{name}`: `name`, `unit`, `kind`, `group`,
    `axis`, `sample_rate_hz` or `resolution_hz`, `sample_count`, `first`, `last`; the derived `vibration:phi_*` too,
    kind `derived_time_history`, each angle about its mean rotation); `spectra` (`frequency_hz`, `channels`: max-pooled
    to at most 1024 points, 5 significant digits) and `time_frequency` (coarse maps over the spectra's range, max-pooled
    to at most 32 x 32; the fine map is `/time-frequency/{name}`); `orders` (engine speed, firing order and harmonics,
    mesh orders one mark per distinct frequency), `resonances` (per spectrum, the firing comb grouped into resonances)
    and `levels` (ISO 1683 references, each plot spectrum as peak levels `spectra_db`, `rms_offset_db`, A-weighting at
    each plot frequency, 1/3-octave band levels). See docs/service.md.

    """

    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        result_summary = cls()

        result_summary.additional_properties = d
        return result_summary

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
