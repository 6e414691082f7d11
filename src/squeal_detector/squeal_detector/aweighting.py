"""IEC 61672-1 A-weighting: the frequency weighting of dB(A) levels."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

# Pole frequencies of IEC 61672-1:2013, Annex E (Hz).
_F1 = 20.598997
_F2 = 107.65265
_F3 = 737.86223
_F4 = 12194.217


def _response_db(f: NDArray[np.float64]) -> NDArray[np.float64]:
    """Unnormalised A-weighting response in dB."""
    f2 = f * f
    num = (_F4**2) * f2 * f2
    den = (f2 + _F1**2) * np.sqrt((f2 + _F2**2) * (f2 + _F3**2)) * (f2 + _F4**2)
    with np.errstate(divide='ignore'):
        return 20.0 * np.log10(num / den)


# Normalisation so that A(1 kHz) = 0 dB exactly (the standard's A1000 = -2.000 dB).
_A1000 = float(_response_db(np.array([1000.0]))[0])


def a_weighting_db(frequency_hz: ArrayLike) -> NDArray[np.float64]:
    """A-weighting gain in dB at the given frequencies (0 dB at 1 kHz, -inf at 0 Hz).

    Args:
        frequency_hz: frequencies [Hz], scalar or array, >= 0.

    Returns:
        The gain to add to an unweighted level to get its A-weighted level [dB].
    """
    f = np.asarray(frequency_hz, dtype=np.float64)
    return _response_db(f) - _A1000
