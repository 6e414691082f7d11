"""Tests of the bench limits on setpoints."""

from __future__ import annotations

import pytest

from brake_bench_drivers.errors import DriverError
from brake_bench_drivers.setpoints import SetpointLimits, Setpoints


def test_setpoints_inside_limits_pass() -> None:
    """Setpoints on the limits are accepted."""
    SetpointLimits().check(Setpoints(10.0, 400.0))
    SetpointLimits().check(Setpoints(0.0, 0.0))


@pytest.mark.parametrize(
    ('setpoints', 'field'),
    [
        (Setpoints(float('nan'), 50.0), 'pressure_bar = nan'),
        (Setpoints(4.0, float('inf')), 'speed_rpm = inf'),
        (Setpoints(10.5, 50.0), 'pressure_bar = 10.5 bar'),
        (Setpoints(4.0, -1.0), 'speed_rpm = -1 rpm'),
    ],
)
def test_bad_setpoints_name_the_field_and_value(setpoints: Setpoints, field: str) -> None:
    """NaN, infinite and out-of-limit setpoints are refused naming the field and value."""
    with pytest.raises(DriverError, match=field):
        SetpointLimits().check(setpoints)


def test_empty_span_is_refused() -> None:
    """Limits whose minimum exceeds the maximum are refused."""
    with pytest.raises(DriverError, match='pressure limits'):
        SetpointLimits(pressure_min_bar=5.0, pressure_max_bar=1.0)
