"""Synthetic squeal signals with known answers: tones of given frequency, SPL and timing in broadband noise.

Used by the tests, the benchmark and the node self-checks; the numbers are exact by construction.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from squeal_detector.levels import rms_from_spl


@dataclass(frozen=True)
class Tone:
    """A sine of known RMS level, switched on and off abruptly, optionally drifting linearly in frequency."""

    frequency_hz: float
    spl_db: float
    """RMS level [dB re 20 uPa, or re 1 (unit) when used for other channels with reference 1]."""
    start_s: float = 0.0
    end_s: float = math.inf
    drift_to_hz: float | None = None
    """Frequency reached at end_s (linear drift from start_s); None = constant."""
    reference: float = 20e-6
    """RMS value of 0 dB [unit]; 20 uPa for sound."""


def synthesize(
    duration_s: float,
    sample_rate_hz: float,
    tones: Sequence[Tone],
    *,
    noise_spl_db: float | None = 40.0,
    noise_reference: float = 20e-6,
    seed: int = 0,
) -> NDArray[np.float64]:
    """Samples of the tones plus white noise of the given overall RMS level (None = no noise)."""
    n = round(duration_s * sample_rate_hz)
    t = np.arange(n) / sample_rate_hz
    rng = np.random.default_rng(seed)
    x = np.zeros(n)
    if noise_spl_db is not None:
        x += noise_reference * 10.0 ** (noise_spl_db / 20.0) * rng.standard_normal(n)
    for tone in tones:
        on = (t >= tone.start_s) & (t < tone.end_s)
        if not on.any():
            continue
        amplitude = math.sqrt(2.0) * float(rms_from_spl(tone.spl_db)) * tone.reference / 20e-6
        if tone.drift_to_hz is None:
            freq = np.full(n, tone.frequency_hz)
        else:
            end = min(tone.end_s, duration_s)
            span = max(end - tone.start_s, 1e-12)
            frac = np.clip((t - tone.start_s) / span, 0.0, 1.0)
            freq = tone.frequency_hz + (tone.drift_to_hz - tone.frequency_hz) * frac
        phase = 2.0 * np.pi * np.cumsum(freq) / sample_rate_hz + rng.uniform(0.0, 2.0 * np.pi)
        x += np.where(on, amplitude * np.sin(phase), 0.0)
    return x
