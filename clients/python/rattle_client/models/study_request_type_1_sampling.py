from enum import StrEnum


class StudyRequestType1Sampling(StrEnum):
    LATIN_HYPERCUBE = "latin_hypercube"
    RANDOM = "random"

    def __str__(self) -> str:
        return str(self.value)
