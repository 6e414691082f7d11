"""Tests of the reduced spectrogram and the pressure smoothing."""

from __future__ import annotations

import numpy as np

from squeal_detector.levels import SOUND_REFERENCE
from squeal_detector.offline.plots import smooth_pressure
from squeal_detector.offline.spectrogram import ReducedSpectrogram


def test_pooling_keeps_columns_bounded_and_the_maximum() -> None:
    """10000 frames pool to at most 1600 columns; a single loud frame survives the max-pooling."""
    freqs = np.arange(1000) * 10.0
    spec = ReducedSpectrogram.for_band(SOUND_REFERENCE, freqs)
    rng = np.random.default_rng(0)
    loud_t = 0.03 * 7777
    for start in range(0, 10000, 333):
        n = min(333, 10000 - start)
        t = 0.03 * np.arange(start, start + n)
        p = rng.exponential(1e-8, size=(n, 1000))
        if start <= 7777 < start + n:
            p[7777 - start, 500] = 1.0  # 94 dB
        spec.add(t, p)
    times, rows, levels = spec.matrix()
    assert levels.shape == (len(rows), len(times))
    assert len(times) <= 1600
    assert len(rows) <= 500
    assert np.all(np.diff(times) > 0)
    assert levels.max() == np.float32(10 * np.log10(1.0 / (20e-6) ** 2))
    col = int(np.searchsorted(times, loud_t, side='right')) - 1
    assert levels[:, col].max() > 90.0


def test_savitzky_golay_smooths_fluctuation_and_keeps_the_ramp() -> None:
    """Caliper-vibration ripple on a 0-5 bar ramp is reduced more than tenfold, the ramp kept."""
    t = np.arange(0.0, 50.0, 0.02)
    ramp = 0.1 * t
    ripple = 0.2 * np.sin(2 * np.pi * 12.0 * t)
    smooth = smooth_pressure(t, ramp + ripple)
    inner = slice(50, -50)
    assert np.std((smooth - ramp)[inner]) < 0.1 * np.std(ripple)
    assert len(smooth_pressure(t[:3], ramp[:3])) == 3
