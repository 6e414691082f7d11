"""The hold of a brake application and an event's operating point inside it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from squeal_detector.offline.hold import event_point, find_hold, median_point
from squeal_detector.operating_point import OperatingPoint


def _application(level: float = 3.8) -> tuple[np.ndarray, ...]:
    """0-1 s apply ramp, 1-5 s hold at level (+-0.03 bar ripple), 5-5.5 s release, 20 Hz samples."""
    t = np.arange(0.0, 6.0, 0.05)
    p = np.interp(t, [0.0, 1.0, 5.0, 5.5, 6.0], [0.0, level, level, 0.0, 0.0])
    p = p + np.where((t > 1.0) & (t < 5.0), 0.03 * np.sin(2 * np.pi * 3.0 * t), 0.0)
    v = np.full_like(t, 45.0)
    temp = 35.0 + t
    return t, p, v, temp


def test_hold_is_the_plateau_between_apply_and_release() -> None:
    """The hold starts after the apply ramp and ends before the release; its level is the setpoint."""
    t, p, _, _ = _application()
    hold = find_hold(t, p, 0.0, 6.0)
    assert hold is not None
    assert 0.9 <= hold.start_s <= 1.05
    assert 4.95 <= hold.end_s <= 5.05
    assert hold.level_bar == pytest.approx(3.8, abs=0.02)


def test_an_event_peaking_in_the_release_takes_the_pressure_it_held() -> None:
    """An event from 3.5 s to 5.3 s whose peak (5.2 s, ~1.5 bar) is in the release: median in the hold, 3.8 bar."""
    ops = _application()
    t, p, _, _ = ops
    hold = find_hold(t, p, 0.0, 6.0)
    at_peak = OperatingPoint(float(np.interp(5.2, t, p)), 45.0, 40.2)
    point = event_point(ops, hold, 3.5, 5.3, at_peak)
    assert at_peak.pressure_bar < 3.0
    assert point.pressure_bar == pytest.approx(3.8, abs=0.05)
    assert point.disc_temperature_c == pytest.approx(35.0 + (3.5 + 5.0) / 2, abs=0.1)


def test_an_event_outside_the_hold_keeps_its_peak_point() -> None:
    """An event during the apply ramp only has no time in the hold: the point at its peak stands."""
    ops = _application()
    hold = find_hold(ops[0], ops[1], 0.0, 6.0)
    at_peak = OperatingPoint(2.0, 45.0, 35.6)
    assert event_point(ops, hold, 0.3, 0.6, at_peak) == at_peak


def test_no_pressure_means_no_hold() -> None:
    """A recording without pressure (a WAV file) has no hold; a span between samples takes the one before it."""
    t = np.arange(0.0, 2.0, 0.5)
    assert find_hold(t, np.full_like(t, math.nan), 0.0, 2.0) is None
    assert find_hold(t, np.zeros_like(t), 0.0, 2.0) is None
    ops = (t, np.array([1.0, 2.0, 3.0, 4.0]), np.full(4, 45.0), np.full(4, 30.0))
    point = median_point(ops, 1.1, 1.2)
    assert point is not None and point.pressure_bar == 3.0
