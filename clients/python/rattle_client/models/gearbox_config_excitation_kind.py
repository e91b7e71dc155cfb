from enum import StrEnum


class GearboxConfigExcitationKind(StrEnum):
    FOURIER = "fourier"

    def __str__(self) -> str:
        return str(self.value)
