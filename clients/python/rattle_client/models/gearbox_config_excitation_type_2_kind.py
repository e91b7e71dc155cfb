from enum import StrEnum


class GearboxConfigExcitationType2Kind(StrEnum):
    MEASURED = "measured"

    def __str__(self) -> str:
        return str(self.value)
