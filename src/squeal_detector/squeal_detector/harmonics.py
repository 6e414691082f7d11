"""Harmonics: which tones are the n-th harmonic of another tone, per frame and per event."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from squeal_detector.settings import DetectorSettings


def label_harmonics(
    frame: NDArray[np.int64], freq: NDArray[np.float64], settings: DetectorSettings, delta_f: float
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Harmonic order and fundamental of each peak: n when a peak of the same frame lies at freq / n.

    The lowest such fundamental (largest n <= harmonic_max_order) is taken; peaks without one are order 1.
    """
    order = np.ones(len(frame), dtype=np.int64)
    fundamental = freq.copy()
    if len(frame) < 2:
        return order, fundamental
    counts = np.bincount(frame)
    multi = np.nonzero(counts[frame] > 1)[0]
    if len(multi) == 0:
        return order, fundamental
    sub_frame, sub_freq = frame[multi], freq[multi]
    frames, inverse = np.unique(sub_frame, return_inverse=True)
    starts = np.searchsorted(sub_frame, frames)
    col = np.arange(len(sub_frame)) - starts[inverse]
    grid = np.full((len(frames), int(col.max()) + 1), np.nan)
    grid[inverse, col] = sub_freq
    with np.errstate(invalid='ignore'):
        ratio = grid[:, :, None] / grid[:, None, :]  # [frame, j (tone), i (candidate fundamental)]
        n = np.rint(ratio)
        tol = np.maximum(settings.harmonic_tolerance * grid, 1.5 * delta_f)[:, :, None]
        ok = (n >= 2) & (n <= settings.harmonic_max_order) & (np.abs(grid[:, :, None] - n * grid[:, None, :]) <= tol)
    n = np.where(ok, n, 0)
    best = np.argmax(n, axis=2)  # largest order = lowest fundamental
    best_n = np.take_along_axis(n, best[:, :, None], axis=2)[:, :, 0]
    best_f = np.take_along_axis(np.broadcast_to(grid[:, None, :], n.shape), best[:, :, None], axis=2)[:, :, 0]
    sel_n = best_n[inverse, col]
    sel_f = best_f[inverse, col]
    is_h = sel_n >= 2
    order[multi[is_h]] = sel_n[is_h].astype(np.int64)
    fundamental[multi[is_h]] = sel_f[is_h]
    return order, fundamental
