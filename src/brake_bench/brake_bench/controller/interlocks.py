"""Bench interlocks: stale sensors, over-pressure, over-speed, over-temperature and driver error diagnostics."""

from __future__ import annotations

import math
from dataclasses import dataclass

from brake_bench.errors import BenchError

# diagnostic_msgs/DiagnosticStatus levels.
DIAG_ERROR = 2
DIAG_STALE = 3


@dataclass(frozen=True)
class InterlockLimits:
    """Limits the controller enforces; a run that would exceed them is refused at start."""

    stale_pressure_s: float = 0.5  # fault when no pressure message for this long [s]
    stale_speed_s: float = 0.5  # fault when no speed message for this long [s]
    stale_temperature_s: float = 2.0  # fault when no temperature message for this long [s]
    max_pressure_bar: float = 8.0  # over-pressure limit [bar]
    max_speed_rpm: float = 400.0  # over-speed limit [rpm]
    max_temperature_c: float = 150.0  # over-temperature limit [degC]

    def __post_init__(self) -> None:
        for name in (
            'stale_pressure_s',
            'stale_speed_s',
            'stale_temperature_s',
            'max_pressure_bar',
            'max_speed_rpm',
            'max_temperature_c',
        ):
            value = getattr(self, name)
            if not math.isfinite(value) or value <= 0.0:
                msg = f'interlock limit {name} must be a finite number > 0, got {value!r}'
                raise BenchError(msg)


class Interlocks:
    """Tracks the latest sensor values and driver diagnostics and says which interlock, if any, trips.

    Times are seconds on a monotonic clock chosen by the caller (the node uses the steady wall clock, so
    that a dead simulator that also stopped /clock still trips the staleness interlocks).
    """

    def __init__(self, limits: InterlockLimits) -> None:
        self.limits = limits
        self._pressure: tuple[float, float] | None = None  # (arrival time, value)
        self._speed: tuple[float, float] | None = None
        self._temperature: tuple[float, float] | None = None
        self._driver_errors: dict[str, str] = {}  # diagnostic name -> message while at ERROR/STALE
        self._driver_stale: str = ''  # driver's own stale flag, with its reason

    def note_pressure(self, now_s: float, pressure_bar: float) -> None:
        """Record a brake-line pressure measurement [bar] that arrived at now_s."""
        self._pressure = (now_s, pressure_bar)

    def note_speed(self, now_s: float, speed_rpm: float) -> None:
        """Record a disc speed measurement [rpm] that arrived at now_s."""
        self._speed = (now_s, speed_rpm)

    def note_temperature(self, now_s: float, temperature_c: float) -> None:
        """Record a disc temperature measurement [degC] that arrived at now_s."""
        self._temperature = (now_s, temperature_c)

    def note_driver_stale(self, stale: bool, detail: str = 'the drivers flag the operating point stale') -> None:
        """Record the drivers' own stale flag (OperatingPoint.stale)."""
        self._driver_stale = detail if stale else ''

    def note_diagnostic(self, name: str, level: int, message: str) -> None:
        """Record a driver diagnostic status; ERROR and STALE levels trip until the status clears."""
        if level >= DIAG_ERROR:
            self._driver_errors[name] = message or ('stale' if level == DIAG_STALE else 'error')
        else:
            self._driver_errors.pop(name, None)

    @property
    def pressure_bar(self) -> float:
        """Latest pressure [bar], NaN before the first message."""
        return self._pressure[1] if self._pressure else math.nan

    @property
    def speed_rpm(self) -> float:
        """Latest speed [rpm], NaN before the first message."""
        return self._speed[1] if self._speed else math.nan

    @property
    def temperature_c(self) -> float:
        """Latest disc temperature [degC], NaN before the first message."""
        return self._temperature[1] if self._temperature else math.nan

    def check(self, now_s: float) -> str:
        """Return the reason of the first tripped interlock at now_s, or '' when all are clear."""
        lim = self.limits
        for what, sample, stale_s, unit in (
            ('pressure', self._pressure, lim.stale_pressure_s, 'bar'),
            ('speed', self._speed, lim.stale_speed_s, 'rpm'),
            ('disc temperature', self._temperature, lim.stale_temperature_s, 'degC'),
        ):
            if sample is None:
                return f'stale {what}: no {what} measurement received yet'
            age = now_s - sample[0]
            if age > stale_s:
                return f'stale {what}: no message for {age:.2f} s (limit {stale_s:g} s; last {sample[1]:.2f} {unit})'
            if not math.isfinite(sample[1]):
                return f'invalid {what}: measurement is {sample[1]!r}'
        if self._driver_stale:
            ages = {
                what: now_s - arrived[0]
                for what, arrived in (
                    ('pressure', self._pressure),
                    ('speed', self._speed),
                    ('disc temperature', self._temperature),
                )
                if arrived is not None  # always: a missing input returned above
            }
            oldest = max(ages, key=lambda k: ages[k])
            return f'stale sensor: {self._driver_stale} (oldest input: {oldest}, {ages[oldest]:.2f} s old)'
        if self.pressure_bar > lim.max_pressure_bar:
            return f'over-pressure: {self.pressure_bar:.2f} bar > limit {lim.max_pressure_bar:g} bar'
        if self.speed_rpm > lim.max_speed_rpm:
            return f'over-speed: {self.speed_rpm:.1f} rpm > limit {lim.max_speed_rpm:g} rpm'
        if self.temperature_c > lim.max_temperature_c:
            return f'over-temperature: {self.temperature_c:.1f} degC > limit {lim.max_temperature_c:g} degC'
        if self._driver_errors:
            name, message = sorted(self._driver_errors.items())[0]
            return f'driver error: {name}: {message}'
        return ''
