from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="Links")


@_attrs_define
class Links:
    """Links of a job.

    Attributes:
        cancel (str): Cancels the job (POST).
        channel (str): One channel of the result: replace `{name}` by a name of the summary's `channels`.
        result (str): The result summary (once succeeded).
        self_ (str): This job.
        share (str): The share page.
        spectra_csv (str): The full-resolution spectra as CSV.
        spectra_parquet (str): The full-resolution spectra as Parquet.
        time_histories_csv (str): The time histories as CSV (once succeeded).
        time_histories_parquet (str): The time histories as Parquet (once succeeded).
    """

    cancel: str
    channel: str
    result: str
    self_: str
    share: str
    spectra_csv: str
    spectra_parquet: str
    time_histories_csv: str
    time_histories_parquet: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        cancel = self.cancel

        channel = self.channel

        result = self.result

        self_ = self.self_

        share = self.share

        spectra_csv = self.spectra_csv

        spectra_parquet = self.spectra_parquet

        time_histories_csv = self.time_histories_csv

        time_histories_parquet = self.time_histories_parquet

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cancel": cancel,
                "channel": channel,
                "result": result,
                "self": self_,
                "share": share,
                "spectra_csv": spectra_csv,
                "spectra_parquet": spectra_parquet,
                "time_histories_csv": time_histories_csv,
                "time_histories_parquet": time_histories_parquet,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        cancel = d.pop("cancel")

        channel = d.pop("channel")

        result = d.pop("result")

        self_ = d.pop("self")

        share = d.pop("share")

        spectra_csv = d.pop("spectra_csv")

        spectra_parquet = d.pop("spectra_parquet")

        time_histories_csv = d.pop("time_histories_csv")

        time_histories_parquet = d.pop("time_histories_parquet")

        links = cls(
            cancel=cancel,
            channel=channel,
            result=result,
            self_=self_,
            share=share,
            spectra_csv=spectra_csv,
            spectra_parquet=spectra_parquet,
            time_histories_csv=time_histories_csv,
            time_histories_parquet=time_histories_parquet,
        )

        links.additional_properties = d
        return links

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
