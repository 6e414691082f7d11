"""SAE J2521-style squeal matrices: band x level class, and 2-D matrices of operating conditions.

J2521 reports squeal occurrence as the share of brake applications with a tone >= 70 dB(A), by one-third-octave
band and level class, and over the matrix's operating conditions. Each cell here counts applications.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from squeal_detector.offline.occurrence import LEVEL_CLASSES_DBA, THIRD_OCTAVE_CENTRES_HZ, third_octave_band
from squeal_detector.offline.runs import EventRow, RunRow

SQUEAL_LEVEL_DBA = 70.0
"""SAE J2521: an application squeals when a tone reaches this level [dB(A)]."""


@dataclass(frozen=True)
class Tone:
    """A squeal (fundamental) of one brake application: what the matrices count and the report lists."""

    source: str
    run_id: str
    step_index: int
    frequency_hz: float
    level_dba: float
    """Peak level [dB(A)]."""
    start_s: float = math.nan
    end_s: float = math.nan
    """Span from the recording's start [s]."""
    pressure_bar: float = math.nan
    speed_rpm: float = math.nan
    disc_temperature_c: float = math.nan
    """Operating point (median in the hold)."""
    confirmed: bool = False


def tones_of(events: Sequence[EventRow]) -> list[Tone]:
    """The squeals (harmonics left out) of event rows, with a level."""
    return [
        Tone(
            r.source,
            r.run_id,
            r.step_index,
            r.event.frequency_hz,
            r.event.peak_spl_dba,
            r.start_s,
            r.end_s,
            r.point.pressure_bar,
            r.point.speed_rpm,
            r.point.disc_temperature_c,
            r.event.confirmed,
        )
        for r in events
        if r.event.is_squeal and math.isfinite(r.event.peak_spl_dba)
    ]


def _key(source: str, run_id: str, step_index: int) -> tuple[str, str, int]:
    return source, run_id, step_index


def _tones_by_run(runs: Sequence[RunRow], tones: Sequence[Tone]) -> list[list[Tone]]:
    """Per application (in runs' order) its squeals at >= 70 dB(A)."""
    by_key: dict[tuple[str, str, int], list[Tone]] = {}
    for t in tones:
        if t.level_dba >= SQUEAL_LEVEL_DBA:
            by_key.setdefault(_key(t.source, t.run_id, t.step_index), []).append(t)
    return [by_key.get(_key(r.source, r.run_id, r.step_index), []) for r in runs]


@dataclass(frozen=True)
class BandLevelMatrix:
    """Applications per one-third-octave band (rows) and level class of their loudest tone in the band (columns)."""

    bands_hz: tuple[int, ...]
    classes_dba: tuple[tuple[float, float], ...]
    counts: tuple[tuple[int, ...], ...]
    """counts[band][class]: applications whose loudest tone in the band lies in the class."""
    applications: int
    applications_with_squeal: int
    """Applications with a tone >= 70 dB(A) in any band."""

    @property
    def share_with_squeal(self) -> float:
        """Share of applications with squeal >= 70 dB(A) [0-1]; NaN without applications."""
        return self.applications_with_squeal / self.applications if self.applications else math.nan


def band_level_matrix(runs: Sequence[RunRow], tones: Sequence[Tone]) -> BandLevelMatrix:
    """The J2521 band x level-class matrix over 1.25-16 kHz and the classes 70/80/90/100 dB(A)."""
    per_run = _tones_by_run(runs, tones)
    counts = [[0] * len(LEVEL_CLASSES_DBA) for _ in THIRD_OCTAVE_CENTRES_HZ]
    for run_tones in per_run:
        loudest: dict[int, float] = {}
        for t in run_tones:
            band = third_octave_band(t.frequency_hz)
            if band is not None:
                loudest[band] = max(loudest.get(band, -math.inf), t.level_dba)
        for band, level in loudest.items():
            k = next(i for i, (lo, hi) in enumerate(LEVEL_CLASSES_DBA) if lo <= level < hi)
            counts[THIRD_OCTAVE_CENTRES_HZ.index(band)][k] += 1
    return BandLevelMatrix(
        THIRD_OCTAVE_CENTRES_HZ,
        LEVEL_CLASSES_DBA,
        tuple(tuple(row) for row in counts),
        len(runs),
        sum(1 for ts in per_run if ts),
    )


@dataclass(frozen=True)
class Cell:
    """One cell of a 2-D squeal matrix."""

    applications: int
    applications_with_squeal: int
    dominant_frequency_hz: float
    """Median frequency of the cell's squeals in its most frequent one-third-octave band [Hz]; NaN if silent."""

    @property
    def share(self) -> float:
        """Share of the cell's applications with squeal [0-1]; NaN for an empty cell."""
        return self.applications_with_squeal / self.applications if self.applications else math.nan


@dataclass(frozen=True)
class SquealMatrix:
    """Applications on a grid of two operating conditions, rows x columns (levels found in the runs)."""

    row_quantity: str
    column_quantity: str
    row_unit: str
    column_unit: str
    rows: tuple[float, ...]
    columns: tuple[float, ...]
    cells: tuple[tuple[Cell, ...], ...]
    """cells[row][column]."""

    @property
    def applications(self) -> int:
        """Applications placed in the matrix (those with both conditions known)."""
        return sum(c.applications for row in self.cells for c in row)


def levels_of(values: Sequence[float], tolerance: float) -> list[float]:
    """The distinct levels in a set of values: sorted values split where two neighbours differ by > tolerance.

    A test matrix's setpoints come back as measured values scattered around each level; each level is named
    by the median of its values.
    """
    x = np.sort(np.asarray([v for v in values if math.isfinite(v)], dtype=np.float64))
    if not len(x):
        return []
    splits = np.nonzero(np.diff(x) > tolerance)[0] + 1
    return [float(np.median(group)) for group in np.split(x, splits)]


def _nearest(levels: Sequence[float], values: Sequence[float]) -> list[int | None]:
    """Per value the index of its nearest level (the first of two equally near); None for NaN or no levels."""
    x = np.asarray(values, dtype=np.float64)
    if not len(levels) or not len(x):
        return [None] * len(x)
    index = np.argmin(np.abs(np.asarray(levels, dtype=np.float64)[None, :] - x[:, None]), axis=1)
    return [int(k) if math.isfinite(v) else None for k, v in zip(index, x, strict=True)]


def dominant_frequency(frequencies: Sequence[float], levels_dba: Sequence[float] | None = None) -> float:
    """Median of the frequencies in the one-third-octave band holding most of them (ties: the loudest); NaN if none."""
    if not frequencies:
        return math.nan
    levels = list(levels_dba) if levels_dba is not None else [0.0] * len(frequencies)
    bands = [third_octave_band(f) for f in frequencies]
    count: dict[int | None, int] = {}
    loudest: dict[int | None, float] = {}
    for b, level in zip(bands, levels, strict=True):
        count[b] = count.get(b, 0) + 1
        loudest[b] = max(loudest.get(b, -math.inf), level)
    top = max(count, key=lambda b: (count[b], loudest[b]))
    return float(np.median([f for f, b in zip(frequencies, bands, strict=True) if b == top]))


@dataclass(frozen=True)
class Axis:
    """A matrix axis: the condition, its unit, and how its levels are found."""

    attribute: str
    """RunRow attribute of the measured value."""
    setpoint: str | None
    """RunRow attribute of the setpoint (levels when every application has one), or None."""
    quantity: str
    unit: str
    tolerance: float
    """Measured values within this of each other are one level."""
    bin_width: float | None = None
    """Levels as bins of this width instead (disc temperature drifts rather than steps)."""


PRESSURE = Axis('pressure_bar', 'pressure_setpoint_bar', 'pressure', 'bar', 0.1)
SPEED = Axis('speed_rpm', 'speed_setpoint_rpm', 'speed', 'rpm', 2.5)
TEMPERATURE = Axis('disc_temperature_c', None, 'disc temperature', 'degC', 0.0, bin_width=10.0)


def _axis_values(runs: Sequence[RunRow], axis: Axis) -> tuple[list[float], list[float]]:
    """(levels, value per run) of an axis."""
    if axis.setpoint is not None and runs and all(math.isfinite(getattr(r, axis.setpoint)) for r in runs):
        values = [float(getattr(r, axis.setpoint)) for r in runs]
        return sorted(set(values)), values
    values = [float(getattr(r, axis.attribute)) for r in runs]
    if axis.bin_width is not None:
        w = axis.bin_width
        binned = [math.floor(v / w) * w + w / 2 if math.isfinite(v) else math.nan for v in values]
        return sorted({b for b in binned if math.isfinite(b)}), binned
    return levels_of(values, axis.tolerance), values


def squeal_matrix(runs: Sequence[RunRow], tones: Sequence[Tone], rows: Axis, columns: Axis) -> SquealMatrix:
    """Per cell of two conditions: applications, those with squeal >= 70 dB(A), and the dominant frequency."""
    row_levels, row_values = _axis_values(runs, rows)
    col_levels, col_values = _axis_values(runs, columns)
    per_run = _tones_by_run(runs, tones)
    apps = [[0] * len(col_levels) for _ in row_levels]
    squeals = [[0] * len(col_levels) for _ in row_levels]
    freqs: list[list[list[Tone]]] = [[[] for _ in col_levels] for _ in row_levels]
    nearest_rows, nearest_columns = _nearest(row_levels, row_values), _nearest(col_levels, col_values)
    for i, j, run_tones in zip(nearest_rows, nearest_columns, per_run, strict=True):
        if i is None or j is None:
            continue
        apps[i][j] += 1
        if run_tones:
            squeals[i][j] += 1
            freqs[i][j].extend(run_tones)
    cells = tuple(
        tuple(
            Cell(
                apps[i][j],
                squeals[i][j],
                dominant_frequency([t.frequency_hz for t in freqs[i][j]], [t.level_dba for t in freqs[i][j]]),
            )
            for j in range(len(col_levels))
        )
        for i in range(len(row_levels))
    )
    return SquealMatrix(
        rows.quantity, columns.quantity, rows.unit, columns.unit, tuple(row_levels), tuple(col_levels), cells
    )
