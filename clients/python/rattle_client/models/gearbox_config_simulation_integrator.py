from enum import StrEnum


class GearboxConfigSimulationIntegrator(StrEnum):
    DOP853 = "dop853"
    DOPRI5 = "dopri5"
    NEWMARK = "newmark"

    def __str__(self) -> str:
        return str(self.value)
