from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Self, TypeVar

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.gearbox_config_gear_pairs_1_st import GearboxConfigGearPairs1St
    from ..models.gearbox_config_gear_pairs_2_nd import GearboxConfigGearPairs2Nd
    from ..models.gearbox_config_gear_pairs_3_rd import GearboxConfigGearPairs3Rd
    from ..models.gearbox_config_gear_pairs_4_th import GearboxConfigGearPairs4Th
    from ..models.gearbox_config_gear_pairs_5_th import GearboxConfigGearPairs5Th
    from ..models.gearbox_config_gear_pairs_6_th import GearboxConfigGearPairs6Th
    from ..models.gearbox_config_gear_pairs_reverse import GearboxConfigGearPairsReverse


T = TypeVar("T", bound="GearboxConfigGearPairs")


@_attrs_define
class GearboxConfigGearPairs:
    """
    Attributes:
        field_1st (GearboxConfigGearPairs1St):
        field_2nd (GearboxConfigGearPairs2Nd):
        field_3rd (GearboxConfigGearPairs3Rd):
        field_4th (GearboxConfigGearPairs4Th):
        field_5th (GearboxConfigGearPairs5Th):
        field_6th (GearboxConfigGearPairs6Th):
        reverse (GearboxConfigGearPairsReverse):
    """

    field_1st: GearboxConfigGearPairs1St
    field_2nd: GearboxConfigGearPairs2Nd
    field_3rd: GearboxConfigGearPairs3Rd
    field_4th: GearboxConfigGearPairs4Th
    field_5th: GearboxConfigGearPairs5Th
    field_6th: GearboxConfigGearPairs6Th
    reverse: GearboxConfigGearPairsReverse

    def to_dict(self) -> dict[str, Any]:
        field_1st = self.field_1st.to_dict()

        field_2nd = self.field_2nd.to_dict()

        field_3rd = self.field_3rd.to_dict()

        field_4th = self.field_4th.to_dict()

        field_5th = self.field_5th.to_dict()

        field_6th = self.field_6th.to_dict()

        reverse = self.reverse.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "1st": field_1st,
                "2nd": field_2nd,
                "3rd": field_3rd,
                "4th": field_4th,
                "5th": field_5th,
                "6th": field_6th,
                "reverse": reverse,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        from ..models.gearbox_config_gear_pairs_1_st import GearboxConfigGearPairs1St
        from ..models.gearbox_config_gear_pairs_2_nd import GearboxConfigGearPairs2Nd
        from ..models.gearbox_config_gear_pairs_3_rd import GearboxConfigGearPairs3Rd
        from ..models.gearbox_config_gear_pairs_4_th import GearboxConfigGearPairs4Th
        from ..models.gearbox_config_gear_pairs_5_th import GearboxConfigGearPairs5Th
        from ..models.gearbox_config_gear_pairs_6_th import GearboxConfigGearPairs6Th
        from ..models.gearbox_config_gear_pairs_reverse import (
            GearboxConfigGearPairsReverse,
        )

        d = dict(src_dict)
        field_1st = GearboxConfigGearPairs1St.from_dict(d.pop("1st"))

        field_2nd = GearboxConfigGearPairs2Nd.from_dict(d.pop("2nd"))

        field_3rd = GearboxConfigGearPairs3Rd.from_dict(d.pop("3rd"))

        field_4th = GearboxConfigGearPairs4Th.from_dict(d.pop("4th"))

        field_5th = GearboxConfigGearPairs5Th.from_dict(d.pop("5th"))

        field_6th = GearboxConfigGearPairs6Th.from_dict(d.pop("6th"))

        reverse = GearboxConfigGearPairsReverse.from_dict(d.pop("reverse"))

        gearbox_config_gear_pairs = cls(
            field_1st=field_1st,
            field_2nd=field_2nd,
            field_3rd=field_3rd,
            field_4th=field_4th,
            field_5th=field_5th,
            field_6th=field_6th,
            reverse=reverse,
        )

        return gearbox_config_gear_pairs
