from enum import StrEnum


class GearboxConfigExcitationType0Kind(StrEnum):
    FOURIER = "fourier"

    def __str__(self) -> str:
        return str(self.value)
