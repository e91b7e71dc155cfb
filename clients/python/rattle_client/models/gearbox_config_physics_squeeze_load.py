from enum import StrEnum


class GearboxConfigPhysicsSqueezeLoad(StrEnum):
    INLET_HALF = "inlet_half"
    WHOLE_FILM = "whole_film"

    def __str__(self) -> str:
        return str(self.value)
