from enum import StrEnum


class StudyRequestType1Kind(StrEnum):
    MONTE_CARLO = "monte_carlo"

    def __str__(self) -> str:
        return str(self.value)
