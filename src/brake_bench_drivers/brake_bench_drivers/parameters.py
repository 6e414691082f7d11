"""Checks of the drivers' numeric parameters: a bad value is refused at start-up naming the parameter."""

from __future__ import annotations

import math

from brake_bench_drivers.errors import DriverError


def positive(name: str, value: float) -> float:
    """The value when finite and > 0; else DriverError naming the parameter and value."""
    if not (math.isfinite(value) and value > 0.0):
        msg = f'parameter {name} = {value} must be a positive number'
        raise DriverError(msg)
    return value
