"""A spectrogram of a whole recording kept small enough to plot: frames max-pooled in time and frequency."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from squeal_detector.levels import LevelReference

_MAX_COLUMNS = 1600
_MAX_ROWS = 500
ANALYSIS_COLUMNS = 24000
"""Columns the offline analysis keeps (about 50 MB per channel at most): at a 21-minute campaign one column per
~50 ms, fine enough for a thumbnail of each brake application; overviews pool it down to 1600 (downsample)."""


@dataclass
class ReducedSpectrogram:
    """Per-bin levels [dB re the channel reference] of a channel, max-pooled to at most max_columns x 500 cells.

    Time pooling doubles whenever the columns exceed the limit, so memory stays bounded for any length.
    """

    reference: LevelReference
    frequencies_hz: NDArray[np.float64]
    """Centre frequency of each row [Hz]."""
    row_group: int
    """STFT bins per row."""
    pool: int = 1
    """Frames per column."""
    max_columns: int = _MAX_COLUMNS
    _cols: list[NDArray[np.float32]] = field(default_factory=list)
    _times: list[NDArray[np.float64]] = field(default_factory=list)
    _pending: NDArray[np.float32] | None = None
    _pending_t: NDArray[np.float64] | None = None
    _n_cols: int = 0

    @classmethod
    def for_band(
        cls, reference: LevelReference, band_frequencies_hz: NDArray[np.float64], max_columns: int = _MAX_COLUMNS
    ) -> ReducedSpectrogram:
        """An empty spectrogram for a band of STFT bins."""
        group = max(1, -(-len(band_frequencies_hz) // _MAX_ROWS))
        n_rows = len(band_frequencies_hz) // group
        freqs = band_frequencies_hz[: n_rows * group].reshape(n_rows, group).mean(axis=1)
        return cls(reference, freqs, group, max_columns=max_columns)

    def add(self, times_s: NDArray[np.float64], power: NDArray[np.float64]) -> None:
        """Add frames (their times and per-bin powers)."""
        if len(times_s) == 0:
            return
        n_rows = len(self.frequencies_hz)
        g = self.row_group
        pooled = power[:, 0 : n_rows * g : g].astype(np.float32)  # max over groups of g bins, slice by slice
        for j in range(1, g):
            np.maximum(pooled, power[:, j : n_rows * g : g], out=pooled, casting='same_kind')
        times = np.asarray(times_s, dtype=np.float64)
        if self._pending is not None:
            pooled = np.concatenate((self._pending, pooled))
            times = np.concatenate((self._pending_t, times))
        full = len(times) // self.pool * self.pool
        if full:
            cols = pooled[0 : full : self.pool].copy()
            for j in range(1, self.pool):
                np.maximum(cols, pooled[j : full : self.pool], out=cols)
            self._cols.append(_db(cols, self.reference.value))
            self._times.append(times[: full : self.pool])
            self._n_cols += len(cols)
        self._pending = pooled[full:] if full < len(times) else None
        self._pending_t = times[full:] if full < len(times) else None
        if self._n_cols > self.max_columns:
            self._halve()

    def _halve(self) -> None:
        cols = np.concatenate(self._cols)
        times = np.concatenate(self._times)
        n = len(cols) // 2 * 2
        self._cols = [np.maximum(cols[0:n:2], cols[1:n:2])]
        self._times = [times[0:n:2]]
        self._n_cols = len(self._cols[0])
        if len(cols) % 2:  # an odd last column waits, as levels, for its partner
            extra = (self.reference.value**2 * 10.0 ** (cols[-1:].astype(np.float64) / 10.0)).astype(np.float32)
            self._pending = extra if self._pending is None else np.concatenate((extra, self._pending))
            self._pending_t = times[-1:] if self._pending_t is None else np.concatenate((times[-1:], self._pending_t))
        self.pool *= 2

    def matrix(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float32]]:
        """(times [s] of each column, frequencies [Hz] of each row, levels [dB] as rows x columns)."""
        cols = list(self._cols)
        times = list(self._times)
        if self._pending is not None and len(self._pending):
            cols.append(_db(self._pending.max(axis=0, keepdims=True), self.reference.value))
            times.append(self._pending_t[:1])
        if not cols:
            return np.empty(0), self.frequencies_hz, np.empty((len(self.frequencies_hz), 0), dtype=np.float32)
        return np.concatenate(times), self.frequencies_hz, np.concatenate(cols).T


def window(
    matrix: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float32]], start_s: float, end_s: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float32]]:
    """The columns of a matrix() between start_s and end_s."""
    times, freqs, levels = matrix
    sel = (times >= start_s) & (times <= end_s)
    return times[sel], freqs, levels[:, sel]


def downsample(
    matrix: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float32]], max_columns: int = _MAX_COLUMNS
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float32]]:
    """A matrix() max-pooled in time to at most max_columns columns (a tone of one column survives)."""
    times, freqs, levels = matrix
    n = len(times)
    if n <= max_columns:
        return matrix
    k = -(-n // max_columns)
    m = n // k * k
    pooled = levels[:, :m].reshape(len(freqs), m // k, k).max(axis=2)
    t = times[:m:k]
    if m < n:
        pooled = np.concatenate((pooled, levels[:, m:].max(axis=1, keepdims=True)), axis=1)
        t = np.concatenate((t, times[m : m + 1]))
    return t, freqs, pooled


def _db(power: NDArray[np.float32], reference: float) -> NDArray[np.float32]:
    """Levels in dB (float32) of per-bin powers re a reference RMS value."""
    out = np.maximum(power, np.float32(1e-30))
    np.log10(out, out=out)
    out *= np.float32(10.0)
    out -= np.float32(20.0 * np.log10(reference))
    return out
