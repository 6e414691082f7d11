from __future__ import annotations

import math

import numpy as np

from gap_diagnosis.diagnosis import DiagnosisConfig
from gap_diagnosis.validation.validate import NONE, draw_strength, draw_trials, summarise, validate


def test_trials_cycle_candidates_and_include_both_negative_controls(toy):
    """Every 4th trial is a negative control, alternating no effect and the non-candidate; strengths in range."""
    _, effects = toy
    trials = draw_trials(16, effects, seed=3)
    kinds = [t.kind for t in trials]
    assert kinds.count('none') == 2 and kinds.count('non_candidate') == 2
    assert {t.effect for t in trials if t.kind == 'candidate'} == {k for k, e in effects.items() if e.candidate}
    for t in trials:
        if t.effect != NONE:
            e = effects[t.effect]
            assert e.low <= t.value <= e.high and t.value != e.default


def test_strength_keeps_away_from_the_off_value(toy):
    """Drawn strengths lie at least 20 % of the reach away from the effect's off value."""
    _, effects = toy
    rng = np.random.default_rng(0)
    info = effects['mu_temperature']
    values = [draw_strength(info, rng) for _ in range(200)]
    assert min(abs(v) for v in values) >= 0.2 * 0.004 - 1e-12


def test_blind_validation_on_the_toy_scores_identification_and_controls(toy, toy_steps):
    """Eight blind trials on the toy: the table's numbers are there, consistent and good."""
    solve, effects = toy
    v = validate(
        8, 1, toy_steps, solve, effects, DiagnosisConfig(bootstrap=100, bench_chain=False)
    )  # toy physics alone
    s = v.summary
    assert s['trials'] == 8 and s['negative_controls'] == 2
    assert v.confusion.sum() == 8
    assert s['top1_accuracy_identifiable'] >= 0.8
    assert s['false_attribution_rate'] == 0.0
    assert s['median_shrink_score'] > 0.1
    again = summarise(v.trials, effects)
    assert (again.confusion == v.confusion).all()
    assert not math.isnan(s['median_parameter_error_rel'])


def _reversed_map(task, specs, on_result):
    """A batch's map that runs the trials last first (tasks end out of order elsewhere), results in order."""
    out = [None] * len(specs)
    for i in reversed(range(len(specs))):
        out[i] = task(specs[i])
        on_result(i, out[i])
    return out


def test_trials_as_separate_tasks_give_the_same_results(toy, toy_steps):
    """Trials as tasks of their own (fresh solver cache each, any order) are the same trials: identical outcomes."""
    solve, effects = toy
    config = DiagnosisConfig(bootstrap=50, forward_selection=False)
    one = validate(3, 5, toy_steps[::2], solve, effects, config)
    seen = []
    two = validate(3, 5, toy_steps[::2], solve, effects, config, progress=seen.append, map_trials=_reversed_map)
    assert [r.spec.index for r in seen] == [2, 1, 0]
    assert [t.spec.index for t in two.trials] == [0, 1, 2]
    assert [t.top1 for t in one.trials] == [t.top1 for t in two.trials]
    np.testing.assert_array_equal([t.recovered_value for t in one.trials], [t.recovered_value for t in two.trials])
    assert (one.confusion == two.confusion).all()
