"""Segmentation of brake applications from a pressure trace and a stop-number signal."""

from __future__ import annotations

import numpy as np
import pytest

from squeal_detector.errors import DetectorError
from squeal_detector.offline.applications import (
    ApplicationSegmentation,
    is_aborted,
    segment_pressure,
    segment_stop_number,
)


def _trace(spans: list[tuple[float, float, float]], end_s: float, noise_bar: float = 0.0) -> tuple:
    t = np.arange(0.0, end_s, 0.01)
    p = np.zeros_like(t)
    for a, b, level in spans:
        p[(t >= a) & (t < b)] = level
    rng = np.random.default_rng(0)
    return t, p + noise_bar * rng.standard_normal(len(t))


def test_hysteresis_keeps_a_noisy_application_whole() -> None:
    """Noise of +-0.1 bar around 0.45 bar does not split an application or start one at rest."""
    t, p = _trace([(1.0, 4.0, 4.0), (4.0, 4.5, 0.45), (6.0, 9.0, 3.0)], 10.0, noise_bar=0.03)
    steps = segment_pressure(t, p)
    assert [s.step_index for s in steps] == [0, 1]
    assert steps[0].start_s == pytest.approx(1.0, abs=0.011)
    assert steps[0].end_s == pytest.approx(4.5, abs=0.05)
    assert steps[1].start_s == pytest.approx(6.0, abs=0.011)
    assert [s.outcome for s in steps] == ['', '']


def test_blip_shorter_than_min_duration_is_no_application() -> None:
    """A 0.2 s pressure blip is ignored; with min_duration_s = 0.1 it counts."""
    t, p = _trace([(1.0, 1.2, 2.0), (3.0, 6.0, 4.0)], 8.0)
    assert len(segment_pressure(t, p)) == 1
    assert len(segment_pressure(t, p, ApplicationSegmentation(min_duration_s=0.1))) == 2


def test_cut_short_and_open_end() -> None:
    """An application under half the median is CUT_SHORT; one still applied when the trace ends too."""
    t, p = _trace([(1.0, 4.0, 4.0), (5.0, 8.0, 4.0), (9.0, 10.0, 4.0), (11.0, 14.0, 4.0), (15.0, 17.0, 4.0)], 16.0)
    steps = segment_pressure(t, p)
    assert len(steps) == 5
    assert [is_aborted(s.outcome) for s in steps] == [False, False, True, False, True]
    assert 'recording ends' in steps[4].outcome


def test_nan_samples_neither_start_nor_end() -> None:
    """A NaN gap inside an application leaves it one application."""
    t, p = _trace([(1.0, 4.0, 4.0)], 6.0)
    p[200:220] = np.nan
    (step,) = segment_pressure(t, p)
    assert step.end_s == pytest.approx(4.0, abs=0.011)


def test_bad_parameters_are_refused() -> None:
    """An off threshold above the on one, or a negative duration, is refused naming the parameter."""
    with pytest.raises(DetectorError, match='off_bar'):
        ApplicationSegmentation(on_bar=0.3, off_bar=0.5)
    with pytest.raises(DetectorError, match='min_duration_s'):
        ApplicationSegmentation(min_duration_s=-1.0)


def test_stop_number_segments() -> None:
    """Each run of one positive stop number is one application, numbered by it; 0 is between stops."""
    t = np.arange(0.0, 10.0, 1.0)
    n = np.array([0, 7, 7, 7, 0, 8, 8, 9, 9, 9], dtype=float)
    steps = segment_stop_number(t, n)
    assert [(s.step_index, s.start_s, s.end_s) for s in steps] == [(7, 1.0, 3.0), (8, 5.0, 6.0), (9, 7.0, 9.0)]


def test_aborted_outcomes() -> None:
    """STOPPED, FAULT and CUT_SHORT are aborted; DONE and an empty outcome are not."""
    assert [is_aborted(o) for o in ('STOPPED: stop requested', 'FAULT: overpressure', 'CUT_SHORT: x', 'DONE', '')] == [
        True,
        True,
        True,
        False,
        False,
    ]
