"""Rolling spectrogram of a sample stream as an RGB image on a fixed dB colour scale.

Columns are Hann-windowed STFT frames `hop_s` apart; each image row holds the loudest bin it covers (tones stay
visible however many bins a row spans), calibrated so that a tone's row reads its level [dB re the channel's
reference]. The colour scale is fixed by the settings (db_min..db_max), never fitted to the data, so two views or
two days compare. A strip on the right marks frequencies given by the caller (the CEA's predicted unstable modes)
beside the spectrogram's tones.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from numpy.typing import NDArray

from bench_live.errors import LiveError
from bench_live.settings import BridgeSettings

MARK_STRIP_PX = 8
"""Width of the strip right of the spectrogram where marked frequencies are drawn [px]."""
MARK_RGB = (255, 255, 255)
STRIP_RGB = (48, 48, 48)
EMPTY_RGB = (0, 0, 0)
"""Colour of columns with no data yet, or lost in a gap."""


@cache
def colour_table(name: str) -> NDArray[np.uint8]:
    """256 RGB colours of a matplotlib colour map, bottom of the scale first."""
    from matplotlib import colormaps

    rgba = colormaps[name](np.linspace(0.0, 1.0, 256))
    return np.round(rgba[:, :3] * 255.0).astype(np.uint8)


def colour_index(level_db: NDArray[np.float64], db_min: float, db_max: float) -> NDArray[np.intp]:
    """Index into the 256-colour table of each level on the fixed scale (clipped at both ends)."""
    share = (np.asarray(level_db, dtype=np.float64) - db_min) / (db_max - db_min)
    return np.clip(np.round(np.nan_to_num(share, nan=0.0) * 255.0), 0, 255).astype(np.intp)


@dataclass(frozen=True)
class SpectrogramImage:
    """One rolling image: rgb8 pixels, top row = f_max_hz, rightmost spectrogram column = t_end_s."""

    width: int
    height: int
    rgb: bytes
    """Row-major rgb8 pixels (step = 3 x width)."""
    t_end_s: float
    """Time of the newest column's frame centre [s]."""
    f_min_hz: float
    f_max_hz: float
    history_s: float
    db_min: float
    db_max: float
    reference: str
    """Reference of the dB scale, e.g. "20 uPa"."""
    marks_hz: tuple[float, ...]
    """Frequencies marked in the strip [Hz]."""

    def pixel(self, row: int, column: int) -> tuple[int, int, int]:
        """RGB of one pixel."""
        i = 3 * (row * self.width + column)
        return self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]


class RollingSpectrogram:
    """Feeds on a sample stream chunk by chunk; keeps the last history_s of columns in dB."""

    def __init__(self, settings: BridgeSettings, sample_rate_hz: float, reference_value: float, reference: str):
        if not (np.isfinite(sample_rate_hz) and sample_rate_hz > 0.0):
            msg = f'sample_rate_hz must be a positive number, got {sample_rate_hz!r}'
            raise LiveError(msg)
        self.settings = settings
        self.sample_rate_hz = float(sample_rate_hz)
        self.reference_value = float(reference_value)
        self.reference = reference
        self.n = round(settings.window_length_s * sample_rate_hz)
        self.hop = max(1, round(settings.hop_s * sample_rate_hz))
        if self.n < 16:
            msg = f'window_length_s {settings.window_length_s} gives {self.n} samples at {sample_rate_hz} Hz; need 16'
            raise LiveError(msg)
        self.window = np.hanning(self.n + 2)[1:-1]
        self._scale = 2.0 / float(np.sum(self.window)) ** 2
        self.f_max_hz = min(settings.f_max_hz, sample_rate_hz / 2.0)
        self.f_min_hz = settings.f_min_hz
        if self.f_min_hz >= self.f_max_hz:
            msg = f'f_min_hz {self.f_min_hz} is not below the drawn top {self.f_max_hz} Hz at {sample_rate_hz} Hz'
            raise LiveError(msg)
        self._last_bin = 0
        self._row_starts = self._rows()
        self.columns = max(1, round(settings.history_s / settings.hop_s))
        self.levels_db = np.full((settings.image_rows, self.columns), np.nan)
        """Ring of columns, oldest first after `ordered()`; NaN where no data [dB]."""
        self._head = 0
        self._pending = np.empty(0, dtype=np.float64)
        self._next_index: int | None = None
        """Stream index of the first pending sample."""
        self._stamp_of_index: tuple[int, float] = (0, 0.0)
        self.t_end_s = float('nan')

    def _rows(self) -> NDArray[np.intp]:
        """First FFT bin of each image row, bottom row (f_min_hz) first."""
        rows = self.settings.image_rows
        df = self.sample_rate_hz / self.n
        edges = np.linspace(self.f_min_hz, self.f_max_hz, rows + 1)
        starts = np.ceil(edges[:-1] / df - 1e-9).astype(np.intp)
        self._last_bin = int(np.floor(self.f_max_hz / df + 1e-9))
        return np.minimum(starts, self._last_bin)

    def feed(self, data: NDArray[np.floating], first_sample_index: int, stamp_s: float) -> int:
        """Add a chunk (its first sample's stream index and time); returns how many new columns it completed.

        A jump in the sample index (dropped chunks) leaves empty columns for the time lost.
        """
        samples = np.asarray(data, dtype=np.float64)
        if self._next_index is None or first_sample_index != self._next_index + len(self._pending):
            if self._next_index is not None:
                lost = first_sample_index - (self._next_index + len(self._pending))
                self._push(np.full((self.settings.image_rows, min(max(lost // self.hop, 0), self.columns)), np.nan))
            self._pending = np.empty(0, dtype=np.float64)
            self._next_index = int(first_sample_index)
        self._stamp_of_index = (int(first_sample_index), float(stamp_s))
        self._pending = np.concatenate([self._pending, np.nan_to_num(samples, nan=0.0)])
        if len(self._pending) < self.n:
            return 0
        frames = sliding_window_view(self._pending, self.n)[:: self.hop]
        spectra = np.abs(np.fft.rfft(frames * self.window, axis=1)) ** 2 * self._scale
        with np.errstate(divide='ignore'):
            level = 10.0 * np.log10(np.maximum(spectra, 1e-30) / self.reference_value**2)
        rows = np.maximum.reduceat(level[:, : self._last_bin + 1], self._row_starts, axis=1).T
        self._push(rows)
        used = len(frames) * self.hop
        last_centre = self._next_index + (len(frames) - 1) * self.hop + self.n / 2.0
        index0, stamp0 = self._stamp_of_index
        self.t_end_s = stamp0 + (last_centre - index0) / self.sample_rate_hz
        self._pending = self._pending[used:]
        self._next_index += used
        return len(frames)

    def _push(self, columns: NDArray[np.float64]) -> None:
        for k in range(columns.shape[1]):
            self.levels_db[:, self._head] = columns[:, k]
            self._head = (self._head + 1) % self.columns

    def ordered(self) -> NDArray[np.float64]:
        """Levels [dB] as rows (bottom = f_min_hz) x columns (oldest first)."""
        return np.roll(self.levels_db, -self._head, axis=1)

    def row_of(self, frequency_hz: float) -> int | None:
        """Image row (0 = top) that holds a frequency, None outside the drawn band."""
        if not self.f_min_hz <= frequency_hz <= self.f_max_hz:
            return None
        share = (frequency_hz - self.f_min_hz) / (self.f_max_hz - self.f_min_hz)
        bottom_up = min(int(share * self.settings.image_rows), self.settings.image_rows - 1)
        return self.settings.image_rows - 1 - bottom_up

    def image(self, marks_hz: Sequence[float] = ()) -> SpectrogramImage:
        """The rolling image on the fixed scale, with marks_hz drawn in the strip on the right."""
        s = self.settings
        levels = self.ordered()[::-1]  # top row = highest frequency
        lut = colour_table(s.colormap)
        pixels = lut[colour_index(levels, s.db_min, s.db_max)]
        pixels[np.isnan(levels)] = EMPTY_RGB
        strip = np.empty((s.image_rows, MARK_STRIP_PX, 3), dtype=np.uint8)
        strip[:] = STRIP_RGB
        drawn: list[float] = []
        for f in marks_hz:
            row = self.row_of(float(f))
            if row is not None:
                strip[max(row - 1, 0) : row + 2] = MARK_RGB
                drawn.append(float(f))
        full = np.ascontiguousarray(np.concatenate([pixels, strip], axis=1))
        return SpectrogramImage(
            width=full.shape[1],
            height=full.shape[0],
            rgb=full.tobytes(),
            t_end_s=self.t_end_s,
            f_min_hz=self.f_min_hz,
            f_max_hz=self.f_max_hz,
            history_s=self.columns * s.hop_s,
            db_min=s.db_min,
            db_max=s.db_max,
            reference=self.reference,
            marks_hz=tuple(drawn),
        )
