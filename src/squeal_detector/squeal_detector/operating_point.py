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
        return not (math.isnan(self.pressure_bar) and math.isnan(self.speed_rpm)
                    and math.isnan(self.disc_temperature_c))


UNKNOWN = OperatingPoint()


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
        """The latest operating point stamped at or before time_s; UNKNOWN if there is none."""
        if not self._times or time_s < self._times[0]:
            return UNKNOWN
        if time_s >= self._times[-1]:
            return self._points[-1]
        i = bisect.bisect_right(self._times, time_s) - 1
        return self._points[i]

    @property
    def latest_time_s(self) -> float:
        """Stamp of the latest operating point [s]; -inf when there is none."""
        return self._times[-1] if self._times else -math.inf

    def __len__(self) -> int:
        return len(self._times)
