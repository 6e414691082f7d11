"""The hold of a brake application, found in its pressure trace, and the operating point of an event inside it.

An event's peak often falls in the release ramp (the tone dies as the pressure drops), so the pressure at the
peak says less about where the brake squeals than the pressure it held while squealing: the median over the
event's time inside the hold.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from squeal_detector.operating_point import OperatingPoint

HOLD_TOLERANCE_BAR = 0.15
"""A pressure sample belongs to the hold when within this much of the hold level [bar] ..."""
HOLD_TOLERANCE_REL = 0.04
"""... or within this share of it, whichever is larger."""
_LEVEL_SHARE = 0.9
"""The hold level: the median of the samples at >= this share of the application's maximum pressure."""


@dataclass(frozen=True)
class Hold:
    """The constant-pressure part of one brake application, as the pressure trace shows it."""

    start_s: float
    end_s: float
    """Span [s] in the recording's time base."""
    level_bar: float
    """Median pressure over the hold [bar]."""

    def overlap(self, start_s: float, end_s: float) -> tuple[float, float] | None:
        """The part of [start_s, end_s] inside the hold, or None when they do not meet."""
        lo, hi = max(self.start_s, start_s), min(self.end_s, end_s)
        return (lo, hi) if hi >= lo else None


def find_hold(
    times_s: NDArray[np.float64], pressure_bar: NDArray[np.float64], start_s: float, end_s: float
) -> Hold | None:
    """The hold inside [start_s, end_s]: the longest run of samples near the plateau level; None without pressure."""
    sel = (times_s >= start_s) & (times_s <= end_s) & np.isfinite(pressure_bar)
    t, p = times_s[sel], pressure_bar[sel]
    if len(p) == 0 or float(np.max(p)) <= 0.0:
        return None
    level = float(np.median(p[p >= _LEVEL_SHARE * float(np.max(p))]))
    near = np.abs(p - level) <= max(HOLD_TOLERANCE_BAR, HOLD_TOLERANCE_REL * level)
    best: tuple[int, int] = (0, 0)
    i = 0
    while i < len(near):
        if not near[i]:
            i += 1
            continue
        j = i
        while j + 1 < len(near) and near[j + 1]:
            j += 1
        if t[j] - t[i] > t[best[1]] - t[best[0]] or not near[best[0]]:
            best = (i, j)
        i = j + 1
    lo, hi = best
    return Hold(float(t[lo]), float(t[hi]), float(np.median(p[lo : hi + 1])))


def _median(x: NDArray[np.float64]) -> float:
    x = x[np.isfinite(x)]
    return float(np.median(x)) if len(x) else math.nan


def median_point(
    operating_points: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]],
    start_s: float,
    end_s: float,
) -> OperatingPoint | None:
    """Median pressure, speed and disc temperature of the operating points in [start_s, end_s]; None if none."""
    t, p, v, temp = operating_points
    sel = (t >= start_s) & (t <= end_s)
    if not np.any(sel):  # a span shorter than the points' period: the point held at its start
        i = int(np.searchsorted(t, start_s, side='right')) - 1
        if i < 0:
            return None
        sel = np.zeros(len(t), dtype=bool)
        sel[i] = True
    return OperatingPoint(_median(p[sel]), _median(v[sel]), _median(temp[sel]))


def event_point(
    operating_points: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]],
    hold: Hold | None,
    start_s: float,
    end_s: float,
    at_peak: OperatingPoint,
) -> OperatingPoint:
    """The operating point of an event: the median over its time inside the hold, else the one at its peak."""
    span = hold.overlap(start_s, end_s) if hold is not None else None
    if span is None:
        return at_peak
    point = median_point(operating_points, *span)
    return at_peak if point is None or not point.known else point
