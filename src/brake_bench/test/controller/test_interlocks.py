"""Tests of the interlocks: staleness, limits and driver diagnostics."""

from __future__ import annotations

import math

import pytest

from brake_bench.controller.interlocks import DIAG_ERROR, DIAG_STALE, InterlockLimits, Interlocks
from brake_bench.errors import BenchError

LIMITS = InterlockLimits(
    stale_pressure_s=0.5,
    stale_speed_s=0.5,
    stale_temperature_s=2.0,
    max_pressure_bar=8.0,
    max_speed_rpm=400.0,
    max_temperature_c=150.0,
)


def _fresh(now: float = 10.0, p: float = 4.0, v: float = 45.0, t: float = 35.0) -> Interlocks:
    il = Interlocks(LIMITS)
    il.note_pressure(now, p)
    il.note_speed(now, v)
    il.note_temperature(now, t)
    return il


def test_clear_when_fresh_and_within_limits() -> None:
    """Fresh in-range measurements trip nothing."""
    assert _fresh().check(10.2) == ''


def test_no_data_yet_trips() -> None:
    """Before any message the interlock says what is missing."""
    assert Interlocks(LIMITS).check(0.0) == 'stale pressure: no pressure measurement received yet'


@pytest.mark.parametrize(
    ('what', 'age', 'expect'),
    [
        ('pressure', 0.6, 'stale pressure: no message for 0.60 s (limit 0.5 s'),
        ('speed', 0.7, 'stale speed: no message for 0.70 s (limit 0.5 s'),
        ('temperature', 2.5, 'stale disc temperature: no message for 2.50 s (limit 2 s'),
    ],
)
def test_stale_input_trips_after_its_limit(what: str, age: float, expect: str) -> None:
    """An input that stops arriving trips once its age exceeds its own limit, not before."""
    il = _fresh(now=0.0)
    now = age
    for other in ('pressure', 'speed', 'temperature'):
        if other != what:
            getattr(il, f'note_{other}')(now, 1.0)
    assert il.check(0.4) == ''
    assert il.check(now).startswith(expect)


@pytest.mark.parametrize(
    ('kw', 'expect'),
    [
        ({'p': 8.5}, 'over-pressure: 8.50 bar > limit 8 bar'),
        ({'v': 420.0}, 'over-speed: 420.0 rpm > limit 400 rpm'),
        ({'t': 151.0}, 'over-temperature: 151.0 degC > limit 150 degC'),
        ({'p': math.nan}, 'invalid pressure: measurement is nan'),
    ],
)
def test_limits_trip_with_value_and_limit(kw: dict[str, float], expect: str) -> None:
    """Each limit trips with the measured value and the limit in the reason."""
    assert _fresh(**kw).check(10.0) == expect


def test_at_limit_does_not_trip() -> None:
    """A value exactly at the limit is allowed."""
    assert _fresh(p=8.0, v=400.0, t=150.0).check(10.0) == ''


def test_driver_error_diagnostic_trips_until_cleared() -> None:
    """An ERROR or STALE diagnostic trips with its name and message; an OK status clears it."""
    il = _fresh()
    il.note_diagnostic('bench_drivers: can', DIAG_ERROR, 'bus off')
    assert il.check(10.0) == 'driver error: bench_drivers: can: bus off'
    il.note_diagnostic('bench_drivers: can', 0, 'ok')
    assert il.check(10.0) == ''
    il.note_diagnostic('bench_drivers: daq', DIAG_STALE, '')
    assert il.check(10.0) == 'driver error: bench_drivers: daq: stale'


def test_driver_stale_flag_trips() -> None:
    """The drivers' own stale flag on the operating point trips."""
    il = _fresh()
    il.note_pressure(10.3, 4.0)
    il.note_speed(10.3, 45.0)
    il.note_driver_stale(True)
    assert il.check(10.4) == (
        'stale sensor: the drivers flag the operating point stale (oldest input: disc temperature, 0.40 s old)'
    )
    il.note_driver_stale(False)
    assert il.check(10.0) == ''


def test_bad_limits_refused() -> None:
    """A limit that is not a positive finite number is refused naming it."""
    with pytest.raises(BenchError, match='max_pressure_bar must be a finite number > 0, got -1'):
        InterlockLimits(max_pressure_bar=-1.0)
