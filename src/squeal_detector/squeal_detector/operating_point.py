"""Operating point of the bench over time: the pressure, speed and temperature a tone happened at."""

from __future__ import annotations

import bisect
import math
from collections import deque
from dataclasses import dataclass


@dataclass(frozen=True)
class OperatingPoint:
    """Bench operating point as measured: brake-line pressure, disc speed and disc temperature."""

    pressure_bar: float = math.nan
    speed_rpm: float = math.nan
    disc_temperature_c: float = math.nan
    stale: bool = False

    @property
    def known(self) -> bool:
        """Whether any of the three quantities is known."""
        return not (
            math.isnan(self.pressure_bar) and math.isnan(self.speed_rpm) and math.isnan(self.disc_temperature_c)
        )


UNKNOWN = OperatingPoint()
STAMP_TOLERANCE_S = 1e-6
"""Stamps this close count as equal. Frame times (from chunk stamps rounded to ns) and operating-point stamps fall on
common instants (a 30 ms hop and a 50 ms point period meet every 150 ms); without it, one nanosecond of rounding
decides which point a peak on such an instant takes, differently live and offline."""


class OperatingPointHistory:
    """Operating points by time; at(t) is the latest one at or before t (sample and hold)."""

    def __init__(self, keep_s: float = 120.0) -> None:
        self._times: deque[float] = deque()
        self._points: deque[OperatingPoint] = deque()
        self._keep_s = keep_s

    def add(self, time_s: float, point: OperatingPoint) -> None:
        """Record an operating point stamped time_s; out-of-order stamps are inserted in place."""
        if self._times and time_s < self._times[-1]:
            i = bisect.bisect_right(list(self._times), time_s)
            self._times.insert(i, time_s)
            self._points.insert(i, point)
        else:
            self._times.append(time_s)
            self._points.append(point)
        while len(self._times) > 2 and self._times[-1] - self._times[1] > self._keep_s:
            self._times.popleft()
            self._points.popleft()

    def at(self, time_s: float) -> OperatingPoint:
        """The latest operating point stamped at or before time_s (within STAMP_TOLERANCE_S); UNKNOWN if none."""
        t = time_s + STAMP_TOLERANCE_S
        if not self._times or t < self._times[0]:
            return UNKNOWN
        if t >= self._times[-1]:
            return self._points[-1]
        i = bisect.bisect_right(self._times, t) - 1
        return self._points[i]

    def known_at(self, time_s: float) -> bool:
        """Whether at(time_s) is final: a point stamped after it has arrived (points come in stamp order)."""
        return bool(self._times) and self._times[-1] > time_s + STAMP_TOLERANCE_S

    def __len__(self) -> int:
        return len(self._times)
