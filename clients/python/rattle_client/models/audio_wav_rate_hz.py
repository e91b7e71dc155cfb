from enum import IntEnum


class AudioWavRateHz(IntEnum):
    VALUE_48000 = 48000
    VALUE_44100 = 44100

    def __str__(self) -> str:
        return str(self.value)
