"""Bench actuator limits and the validation of setpoint requests against them."""

from __future__ import annotations

import math
from dataclasses import dataclass

from brake_bench_drivers.errors import DriverError


@dataclass(frozen=True)
class Setpoints:
    """Actuator setpoints: brake-line pressure [bar] and disc speed [rpm]."""

    pressure_bar: float
    speed_rpm: float


@dataclass(frozen=True)
class SetpointLimits:
    """The bench's safe actuator span (narrower than the DBC's signal range).

    The nodes set the maxima from bench_config.limits, the one set of interlock limits.
    """

    pressure_min_bar: float = 0.0
    pressure_max_bar: float = 10.0
    speed_min_rpm: float = 0.0
    speed_max_rpm: float = 400.0

    def __post_init__(self) -> None:
        """Refuse an empty or non-finite span."""
        for name, low, high in (
            ('pressure', self.pressure_min_bar, self.pressure_max_bar),
            ('speed', self.speed_min_rpm, self.speed_max_rpm),
        ):
            if not (math.isfinite(low) and math.isfinite(high) and low <= high):
                msg = f'{name} limits [{low}, {high}] are not a finite span'
                raise DriverError(msg)

    def check(self, setpoints: Setpoints) -> None:
        """Raise DriverError naming the field and value when a setpoint is NaN or outside the limits."""
        for field, value, low, high, unit in (
            ('pressure_bar', setpoints.pressure_bar, self.pressure_min_bar, self.pressure_max_bar, 'bar'),
            ('speed_rpm', setpoints.speed_rpm, self.speed_min_rpm, self.speed_max_rpm, 'rpm'),
        ):
            if not math.isfinite(value):
                msg = f'{field} = {value} is not a finite number'
                raise DriverError(msg)
            if not low <= value <= high:
                msg = f'{field} = {value:g} {unit} is outside the bench limits [{low:g}, {high:g}] {unit}'
                raise DriverError(msg)
