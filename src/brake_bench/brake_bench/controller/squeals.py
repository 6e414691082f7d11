"""Which live squeal-event messages count as squeals: the microphone's fundamentals, as the analysis counts them."""

from __future__ import annotations

import math
from typing import Any


def is_microphone_squeal(msg: Any) -> bool:
    """A SquealEvent update of a microphone tone in its own right (dB(A) known, not a harmonic).

    The accelerometer's events (no dB(A)) and the 2x, 3x harmonics are reported too, but a brake application's
    squeals are the microphone's fundamentals (SAE J2521 counts A-weighted sound), as in `brake-bench analyze`.
    """
    return math.isfinite(msg.peak_spl_dba) and msg.harmonic_order == 1
