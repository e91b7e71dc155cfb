from enum import StrEnum


class TimeFrequencyTransform(StrEnum):
    MORLET = "morlet"
    STFT = "stft"

    def __str__(self) -> str:
        return str(self.value)
