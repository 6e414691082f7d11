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


def test_an_extrapolation_split_refuses_only_a_loss_its_interval_holds_below_the_limit():
    """A first effect losing 17 % on a split refuses only when the split's bootstrap interval stays below -5 %.

    The truth fitted on the rest of the campaign can miss on the hottest runs by its fit's scatter (its
    interval reaching above the limit); a wrongly shaped fit loses there whatever the resample.
    """
    from types import SimpleNamespace

    from gap_diagnosis.guards import extrapolation_lost

    scattered = SimpleNamespace(
        split_shares={'T': -0.17, 'p': 0.30}, split_share_intervals={'T': (-0.40, 0.10), 'p': (0.2, 0.4)}
    )
    wrong = SimpleNamespace(
        split_shares={'T': -0.17, 'p': -0.30}, split_share_intervals={'T': (-0.40, 0.10), 'p': (-0.45, -0.12)}
    )
    no_intervals = SimpleNamespace(split_shares={'T': -0.17, 'p': -0.04}, split_share_intervals={})
    assert extrapolation_lost(scattered, 0.05) == {}
    assert extrapolation_lost(wrong, 0.05) == {'p': -0.30}
    assert extrapolation_lost(no_intervals, 0.05) == {'T': -0.17}


def test_a_split_share_interval_refits_the_parameter_on_each_resample():
    """Two runs per side, a grid of two values: each resample refits on its training runs and scores its test runs.

    Value 1 removes the false alarms of runs 1-3 and adds three to run 0: a resample whose training side is
    run 0 alone refits value 0 (share 0 on the test runs), one that is run 1 alone refits value 1 (share 1).
    """
    from gap_diagnosis.comparison.metrics import STATS
    from gap_diagnosis.fitting.grid import CandidateGrid
    from gap_diagnosis.fitting.holdout import Split
    from gap_diagnosis.selection import split_share_samples

    tp, fp = STATS.index('tp'), STATS.index('fp')
    base = np.zeros((4, len(STATS)))
    base[:, tp], base[:, fp] = 1.0, 1.0
    stats = np.stack([base.copy(), base.copy()])
    stats[1, :, fp] = 0.0
    stats[1, 0, fp] = 4.0
    grid = CandidateGrid('x', np.array([0.0, 1.0]), stats)
    split = Split('extrapolate', 'extrapolation', np.array([0, 1]), np.array([2, 3]))
    weights = np.array([[2.0, 0.0, 0.0, 2.0], [0.0, 2.0, 1.0, 1.0]])
    samples = split_share_samples(grid, split, base, weights)
    assert samples.shape == (2,) and samples == pytest.approx([0.0, 1.0])


def test_an_identified_model_must_explain_the_minimum_share_down_to_its_interval():
    """14 % whose interval reaches 7 % (5 % less the penalty) is refused by share_low; 30 % [22 %, 38 %] stands.

    The best of many candidates is chosen for its high share: its point share is biased upward, so the low end
    of its interval (penalty taken off) must reach the minimum share.
    """
    from types import SimpleNamespace

    from gap_diagnosis.guards import SHARE_LOW, share_low_refusal
    from gap_diagnosis.selection import SelectionConfig

    def cand(share: float, low: float, high: float) -> SimpleNamespace:
        return SimpleNamespace(name='x', n_parameters=1, penalised_share=share - 0.02, share_interval=(low, high))

    weak = share_low_refusal(cand(0.14, 0.07, 0.23), SelectionConfig())
    assert weak is not None and weak.guard == SHARE_LOW and 'reaches 5%' in weak.message
    assert share_low_refusal(cand(0.30, 0.22, 0.38), SelectionConfig()) is None
    assert share_low_refusal(cand(0.13, 0.125, 0.20), SelectionConfig()) is None
