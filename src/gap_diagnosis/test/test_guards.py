"""Guards as values: every refusal names its guard; the one bootstrap interval; too few runs to hold out."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gap_diagnosis.fitting.holdout import bootstrap_interval
from gap_diagnosis.guards import GUARDS, TOO_FEW_RUNS, Refusal, too_few_to_hold_out
from gap_diagnosis.inputs import RecordedStep, build_campaign


def test_a_refusal_names_a_known_guard_and_reads_as_its_message():
    """Refusal(guard, message): the guard is one of GUARDS (a typo is an error), str() is the sentence."""
    r = Refusal(TOO_FEW_RUNS, '4 runs in 2 operating cells')
    assert r.guard in GUARDS and str(r) == '4 runs in 2 operating cells'
    with pytest.raises(ValueError, match='unknown guard'):
        Refusal('too_few', 'x')


def test_the_bootstrap_interval_leaves_out_non_finite_samples():
    """The 90 % interval of 0..100 is its 5th and 95th percentiles; NaN and inf samples are not counted."""
    samples = np.arange(101.0)
    assert bootstrap_interval(samples, 0.90) == pytest.approx((5.0, 95.0))
    with_nan = np.concatenate([samples, [np.nan, np.inf]])
    assert bootstrap_interval(with_nan, 0.90) == pytest.approx((5.0, 95.0))
    low, high = bootstrap_interval(np.array([np.nan, np.nan]), 0.90)
    assert math.isnan(low) and math.isnan(high)


def test_too_few_runs_to_hold_out_is_refused_by_its_guard():
    """5 runs (fewer than 6) in one cell: the too_few_runs guard; 8 runs in 4 cells pass it."""
    few = [RecordedStep('b', 'r', k, 10.0 * k, 10.0 * k + 5, 3.0, 45.0, 35.0) for k in range(5)]
    refusal = too_few_to_hold_out(build_campaign(few, [], 0.05))
    assert refusal is not None and refusal.guard == TOO_FEW_RUNS and '5 runs in 1 operating cells' in refusal.message
    enough = [RecordedStep('b', 'r', k, 10.0 * k, 10.0 * k + 5, 2.0 + k % 4, 45.0, 35.0) for k in range(8)]
    assert too_few_to_hold_out(build_campaign(enough, [], 0.05)) is None
