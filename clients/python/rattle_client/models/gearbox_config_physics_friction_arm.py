from enum import StrEnum


class GearboxConfigPhysicsFrictionArm(StrEnum):
    CONTACT_RADIUS = "contact_radius"
    CURVATURE_RADIUS = "curvature_radius"

    def __str__(self) -> str:
        return str(self.value)
