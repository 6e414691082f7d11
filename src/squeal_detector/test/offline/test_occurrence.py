"""Tests of the SAE J2521-style occurrence summary."""

from __future__ import annotations

import math

import pytest

from squeal_detector.offline.occurrence import occurrence_summary, third_octave_band
from squeal_detector.offline.runs import RunRow


def _run(k: int, p: float, v: float, freqs: tuple[float, ...], level: float = math.nan) -> RunRow:
    return RunRow('camp', 'r1', k, 10.0 * k, 10.0 * k + 8, p, v, 35.0, len(freqs), level, freqs)


def test_third_octave_bands() -> None:
    """3400 Hz is in the 3150 Hz band, 3600 Hz above its 3548 Hz edge in 4000; 1000 and 19000 Hz in none."""
    assert third_octave_band(3400.0) == 3150
    assert third_octave_band(3600.0) == 4000
    assert third_octave_band(2450.0) == 2500
    assert third_octave_band(1000.0) is None
    assert third_octave_band(17000.0) == 16000
    assert third_octave_band(19000.0) is None


def test_shares_by_band_level_and_condition() -> None:
    """Four applications, two squealing: shares overall, per band, level class and pressure bin."""
    runs = [
        _run(0, 3.5, 45.0, (3400.0, 6800.0), 85.0),
        _run(1, 3.5, 45.0, ()),
        _run(2, 4.2, 80.0, (2450.0,), 72.0),
        _run(3, 4.2, 80.0, ()),
    ]
    s = occurrence_summary(runs)
    assert s['applications'] == 4
    assert s['applications_with_squeal'] == 2
    assert s['share_with_squeal'] == pytest.approx(0.5)
    bands = {b['band_centre_hz']: b['share'] for b in s['by_band']}
    assert bands[3150] == pytest.approx(0.25)
    assert bands[2500] == pytest.approx(0.25)
    assert bands[6300] == pytest.approx(0.25)
    assert bands[10000] == 0.0
    levels = {tuple(c['level_dba']): c['applications'] for c in s['by_level']}
    assert levels[(70.0, 80.0)] == 1
    assert levels[(80.0, 90.0)] == 1
    pressure = {tuple(c['range']): (c['applications'], c['share']) for c in s['by_pressure']}
    assert pressure[(3.5, 4.0)] == (2, 0.5)
    assert pressure[(4.0, 4.5)] == (2, 0.5)
    assert sum(c['applications'] for c in s['by_speed']) == 4


def test_empty_campaign() -> None:
    """No applications: zero counts and no shares (NaN), no crash."""
    s = occurrence_summary([])
    assert s['applications'] == 0
    assert math.isnan(s['share_with_squeal'])


def test_conditions_are_the_setpoints_when_known() -> None:
    """With setpoints on every application, pressure and speed groups are the setpoints, not value bins."""
    import dataclasses

    def at(run: RunRow, p: float, v: float) -> RunRow:
        return dataclasses.replace(run, pressure_setpoint_bar=p, speed_setpoint_rpm=v)

    runs = [
        at(_run(0, 3.97, 44.8, (3400.0,), 85.0), 4.0, 45.0),
        at(_run(1, 4.02, 45.3, ()), 4.0, 45.0),
        at(_run(2, 1.99, 80.1, ()), 2.0, 80.0),
    ]
    s = occurrence_summary(runs)
    assert [(c['setpoint'], c['applications'], c['share']) for c in s['by_pressure']] == [(2.0, 1, 0.0), (4.0, 2, 0.5)]
    assert [c['setpoint'] for c in s['by_speed']] == [45.0, 80.0]
