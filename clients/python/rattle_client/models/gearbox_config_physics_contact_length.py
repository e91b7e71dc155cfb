from enum import StrEnum


class GearboxConfigPhysicsContactLength(StrEnum):
    CONSTANT = "constant"
    HELICAL = "helical"

    def __str__(self) -> str:
        return str(self.value)
