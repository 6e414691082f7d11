from __future__ import annotations

import math

import numpy as np
import pytest

from gap_diagnosis.comparison.metrics import evaluate, run_stats, score_of_sums
from gap_diagnosis.inputs import Event, Run, build_campaign
from gap_diagnosis.prediction import Prediction


def _campaign(tones_per_run):
    runs = [Run('bench', 'r', i, 10.0 * i, 10.0 * i + 8, 4.0, 45.0, 35.0) for i in range(len(tones_per_run))]
    events = [
        Event('bench', 'audio', 10.0 * i + 1, 10.0 * i + 2, f, lv, 1, 'r', i)
        for i, tones in enumerate(tones_per_run)
        for f, lv in tones
    ]
    return build_campaign(runs, events, 0.05)


def _pred(*modes):
    f = np.array([m[0] for m in modes], dtype=float)
    s = np.array([m[1] for m in modes], dtype=float)
    return Prediction(f, s, tuple(m[2] for m in modes))


def test_thesis_like_run_counts_hits_false_alarms_and_misses():
    """7 unstable modes, one squeal at 3400 Hz and one at 2400 Hz: 1 hit, 6 false alarms, 1 miss."""
    camp = _campaign([[(3400.0, 95.0), (2400.0, 80.0)]])
    pred = _pred(
        (881, 5, 'clip'),
        (3514, 20, 'disc 5ND'),
        (3786, 3, 'clip'),
        (4325, 2, 'clip'),
        (4358, 2, 'clip'),
        (4363, 2, 'clip'),
        (4639, 1, 'clip'),
    )
    m, pairs, unmatched = evaluate(camp, [pred], 0.05)
    assert (m.true_hits, m.false_alarms, m.misses) == (1, 6, 1)
    assert m.precision == pytest.approx(1 / 7)
    assert m.recall == pytest.approx(0.5)
    assert m.f1 == pytest.approx(2 / (2 + 6 + 1))
    assert m.mean_error_hz == pytest.approx(-114.0)
    assert m.mean_abs_error_hz == pytest.approx(114.0)
    assert m.score == pytest.approx(1 - 2 / 9 * (1 - 114.0 / (0.05 * 3514)))
    assert pairs[0].label == 'disc 5ND'
    assert sorted(u.kind for u in unmatched).count('false_alarm') == 6


def test_silent_run_with_no_prediction_is_agreement_and_costs_nothing():
    """Silence where the model predicts stability: no counts and a gap score of zero."""
    camp = _campaign([[]])
    m, _, _ = evaluate(camp, [_pred()], 0.05)
    assert (m.true_hits, m.false_alarms, m.misses) == (0, 0, 0)
    assert m.score == 0.0
    assert m.run_agreement == 1.0
    assert math.isnan(m.mean_error_hz)


def test_stats_are_additive_over_runs():
    """Summing per-run counts of two runs gives the metrics of both together."""
    camp = _campaign([[(3500.0, 90.0)], [(3400.0, 90.0)]])
    preds = [_pred((3514, 10, 'd')), _pred((3514, 10, 'd'), (881, 2, 'c'))]
    stats = run_stats(camp, preds, 0.05)
    m, _, _ = evaluate(camp, preds, 0.05)
    assert float(score_of_sums(stats.sum(axis=0))) == pytest.approx(m.score)
    assert m.mean_error_hz == pytest.approx(((3500 - 3514) + (3400 - 3514)) / 2)


def test_spearman_of_growth_with_level():
    """Louder tones from faster-growing modes: rank correlation +1."""
    camp = _campaign([[(3500.0, 80.0 + i)] for i in range(5)])
    preds = [_pred((3514, 10.0 * (i + 1), 'd')) for i in range(5)]
    m, _, _ = evaluate(camp, preds, 0.05)
    assert m.growth_level_spearman == pytest.approx(1.0)


def test_predicting_everything_unstable_does_not_close_the_gap():
    """A shotgun model (20 unstable modes, one near the tone) scores almost as badly as predicting nothing."""
    camp = _campaign([[(3400.0, 95.0)]])
    shotgun = _pred(*[(1000.0 + 400.0 * k, 5.0, 'm') for k in range(20)])
    m, _, _ = evaluate(camp, [shotgun], 0.05)
    nothing, _, _ = evaluate(camp, [_pred()], 0.05)
    assert m.true_hits == 1 and m.false_alarms == 19
    assert nothing.score == 1.0
    assert m.score > 0.9


def test_displaced_mode_is_a_false_alarm_and_a_miss_but_the_score_forgives_the_false_alarm():
    """A mode 10 % off its tone: reported as 1 false alarm + 1 miss; deleting it gains nothing in the score."""
    camp = _campaign([[(3000.0, 90.0), (3514.0, 95.0)]])
    shifted, _, _ = evaluate(camp, [_pred((3300, 10, 'pad'), (3514, 20, 'disc'))], 0.05)
    deleted, _, _ = evaluate(camp, [_pred((3514, 20, 'disc'))], 0.05)
    far, _, _ = evaluate(camp, [_pred((3514, 20, 'disc'), (4500, 10, 'clip'))], 0.05)
    assert (shifted.true_hits, shifted.false_alarms, shifted.misses, shifted.displaced) == (1, 1, 1, 1)
    assert shifted.f1 == pytest.approx(0.5)
    assert shifted.score == pytest.approx(deleted.score) == pytest.approx(1 - 2 / 3)
    assert far.displaced == 0
    assert far.score == pytest.approx(0.5)


def test_silence_predicted_where_the_bench_is_silent_counts_as_agreement():
    """Ten silent runs and one with a spurious tone: predicting silence beats predicting a squeal everywhere."""
    camp = _campaign([[] for _ in range(10)] + [[(5000.0, 66.0)]])
    quiet, _, _ = evaluate(camp, [_pred() for _ in range(11)], 0.05)
    loud, _, _ = evaluate(camp, [_pred((3514, 20, 'disc')) for _ in range(11)], 0.05)
    assert quiet.f1 == 0.0 and loud.f1 == 0.0  # the reported F1 has no true negatives
    # 10 silent agreements against 1 miss and 1 squealing run predicted silent (the silence credit's counterpart)
    assert quiet.score == pytest.approx(1 - 20 / 22)
    assert loud.score == 1.0


def test_silencing_a_squealing_brake_cannot_beat_keeping_its_modes_on_the_tones():
    """8 runs squeal at 3400 Hz, 4 are silent: a model keeping the 3514 Hz mode (114 Hz off) beats silence.

    Without the charge for squealing runs predicted silent, silence would score 0.5 and the kept mode 0.56.
    """
    camp = _campaign([[(3400.0, 95.0)] for _ in range(8)] + [[] for _ in range(4)])
    kept = [_pred((3514, 20, 'disc 5ND')) for _ in range(10)] + [_pred(), _pred()]
    silent = [_pred() for _ in range(12)]
    m, _, _ = evaluate(camp, kept, 0.05)
    s, _, _ = evaluate(camp, silent, 0.05)
    e = 8 * 114.0 / (0.05 * 3514) / 10
    assert m.score == pytest.approx(1 - 20 / 22 * (1 - e))
    assert s.score == pytest.approx(1 - 8 / 24)
    assert m.score < s.score


def test_modes_outside_the_detector_band_are_not_false_alarms_and_are_kept_apart():
    """The 881 Hz clip mode lies below SAE J2521's 1.25 kHz: seen through the band it is neither hit nor false alarm."""
    from gap_diagnosis.prediction import CachedSolver, InBand, OperatingPoint

    def solve(point, effects):
        return _pred((881, 5, 'clip'), (3514, 20, 'disc 5ND'), (4358, 2, 'clip'))

    camp = _campaign([[(3400.0, 95.0)]])
    banded = InBand(CachedSolver(solve))
    assert banded.band_hz == (1250.0, 16000.0)
    pred = banded(OperatingPoint(4.0, 45.0), {})
    m, _, _ = evaluate(camp, [pred], 0.05)
    assert (m.true_hits, m.false_alarms, m.misses) == (1, 1, 0)
    assert banded.outside(OperatingPoint(4.0, 45.0), {}).frequency_hz.tolist() == [881.0]
    wide = InBand(CachedSolver(solve), (500.0, 16000.0))
    assert evaluate(camp, [wide(OperatingPoint(4.0, 45.0), {})], 0.05)[0].false_alarms == 2
    with pytest.raises(Exception, match='band_hz'):
        InBand(CachedSolver(solve), (2000.0, 1000.0))
