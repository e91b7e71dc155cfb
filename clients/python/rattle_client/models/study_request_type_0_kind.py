from enum import StrEnum


class StudyRequestType0Kind(StrEnum):
    GRID = "grid"

    def __str__(self) -> str:
        return str(self.value)
