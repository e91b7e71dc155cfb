from enum import StrEnum


class GearboxConfigModalReferenceFilm(StrEnum):
    DRAG_BALANCE = "drag_balance"
    PER_MESH = "per_mesh"

    def __str__(self) -> str:
        return str(self.value)
