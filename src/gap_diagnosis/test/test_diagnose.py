"""The whole method on the analytic toy brake: known effects injected, blind diagnosis, scored."""

from __future__ import annotations

import pytest

from gap_diagnosis.diagnosis import DiagnosisConfig, diagnose
from gap_diagnosis.simulation.campaign import simulate_campaign

# which step-1 metric each toy effect moves: frequency error, the F1 gap, or both
SIGNATURE = {
    'pad_compressibility': {'frequency_error', 'one_minus_f1'},
    'pad_modulus_temperature': {'frequency_error', 'one_minus_f1'},
    'friction_velocity_slope': {'one_minus_f1'},
    'material_damping': {'one_minus_f1'},
    'mu_temperature': {'one_minus_f1'},
    'pad_scatter': {'frequency_error'},
}
# The toy's physics alone: its damping subtracts zeta*pi*f from modes at 3.5-4.3 kHz, a near-uniform shift that a
# growth threshold of the observation model reproduces (test_toy_damping_cannot_be_told_from_a_growth_threshold)
CONFIG = DiagnosisConfig(bootstrap=150, bench_chain=False)


@pytest.mark.parametrize('effect', sorted(SIGNATURE))
def test_each_candidate_at_mid_strength_is_identified_and_its_gap_shrinks(toy, toy_mid, toy_steps, effect):
    """An effect injected alone at mid range is named, and its metrics improve on held-out runs."""
    solve, effects = toy
    campaign = simulate_campaign(toy_steps, {effect: toy_mid[effect]}, solve, effects, seed=11)
    d = diagnose(campaign, solve, effects, CONFIG)
    assert d.decision.identified[0] == effect
    assert d.comparison.shrink['score'].value > 0.1
    for metric in SIGNATURE[effect]:
        assert d.comparison.shrink[metric].value > 0.1, metric
    # what the effect does not move may not get markedly worse
    assert d.comparison.after.mean_abs_error_hz <= d.comparison.before.mean_abs_error_hz + 2.0
    assert d.comparison.after.f1 >= d.comparison.before.f1 - 0.02


def test_fitted_parameter_is_near_the_injected_strength(toy, toy_steps):
    """The temperature slope of the pad modulus comes back within two grid steps, its interval holding it."""
    solve, effects = toy
    campaign = simulate_campaign(toy_steps, {'pad_modulus_temperature': 0.0025}, solve, effects, seed=5)
    d = diagnose(campaign, solve, effects, CONFIG)
    (param,) = d.model.parameters
    assert param.unit == '1/K'
    assert abs(param.value - 0.0025) <= 2 * param.grid_step
    assert param.interval[0] - param.grid_step <= 0.0025 <= param.interval[1] + param.grid_step


def test_no_effect_gives_none(toy, toy_steps):
    """Truth = baseline (plus noise and pad scatter): the answer is none of the candidates."""
    solve, effects = toy
    campaign = simulate_campaign(toy_steps, {}, solve, effects, seed=2)
    d = diagnose(campaign, solve, effects, CONFIG)
    assert d.decision.identified == ()
    assert d.model is None
    assert d.decision.unexplained_share > 0.8
    assert 'none of the candidates' in d.decision.reason


def test_non_candidate_effect_is_not_attributed(toy, toy_mid, toy_steps):
    """Clip preload, outside the candidate list, is not pinned on a candidate."""
    solve, effects = toy
    campaign = simulate_campaign(toy_steps, {'clip_preload': toy_mid['clip_preload']}, solve, effects, seed=4)
    d = diagnose(campaign, solve, effects, CONFIG)
    assert d.decision.identified == ()
    assert d.baseline.misses > 20  # the clip tones moved away from every predicted mode
    assert any('no unstable mode predicted' in f for f in d.localisation.findings)


def test_second_effect_is_added_only_when_it_explains_more(toy, toy_mid, toy_steps):
    """Two effects injected: forward selection names both; one effect injected: it stops at one."""
    solve, effects = toy
    truth = {'material_damping': toy_mid['material_damping'], 'pad_compressibility': toy_mid['pad_compressibility']}
    campaign = simulate_campaign(toy_steps, truth, solve, effects, seed=8)
    d = diagnose(campaign, solve, effects, CONFIG)
    assert set(d.decision.identified) == set(truth)
    single = simulate_campaign(toy_steps, {'material_damping': toy_mid['material_damping']}, solve, effects, seed=8)
    d1 = diagnose(single, solve, effects, CONFIG)
    assert d1.decision.identified == ('material_damping',)
    assert d1.second_effect_tried  # it did try the others


def test_candidate_list_can_be_restricted_and_unknown_names_are_refused(toy, toy_steps):
    """Only the named candidates are fitted; an unknown name is an error naming it."""
    from gap_diagnosis.errors import GapError

    solve, effects = toy
    campaign = simulate_campaign(toy_steps, {}, solve, effects, seed=1)
    d = diagnose(campaign, solve, effects, DiagnosisConfig(grid_size=5, bootstrap=50, candidates=('material_damping',)))
    assert [c.name for c in d.ranked] == ['material_damping']
    with pytest.raises(GapError, match='no_such_effect'):
        diagnose(campaign, solve, effects, DiagnosisConfig(candidates=('no_such_effect',)))


def test_a_fit_that_silences_the_brake_is_refused_by_the_final_guard():
    """An effect silencing a brake that squeals in 30 % of its runs is refused: held-out 1 - F1 would grow."""
    import numpy as np

    from gap_diagnosis.guards import F1_LOSS
    from gap_diagnosis.inputs import RecordedStep, build_campaign
    from gap_diagnosis.prediction import EffectInfo, UnstableModes
    from squeal_detector.offline.tables import EventRecord

    def solve(point, effects):
        if effects.get('quiet', 0.0) > 0.0:
            return UnstableModes(np.zeros(0), np.zeros(0), ())
        return UnstableModes(np.array([3000.0]), np.array([10.0]), ('disc',))

    effects = {'quiet': EffectInfo('quiet', 'quietness', '-', 0.0, 1.0, 0.0)}
    rng = np.random.default_rng(0)
    runs, events = [], []
    for k in range(60):
        p, v = 2.0 + 0.5 * (k % 6), 30.0 + 10.0 * (k // 6)
        runs.append(RecordedStep('b', 'r', k, 10.0 * k, 10.0 * k + 5, p, v, 35.0))
        if rng.random() < 0.3:
            events.append(
                EventRecord('b', 'audio', 10.0 * k + 1, 10.0 * k + 2, 3000.0 + rng.normal(0, 5), 90.0, 1, 'r', k)
            )
    d = diagnose(build_campaign(runs, events, 0.05), solve, effects, CONFIG)
    assert d.ranked[0].penalised_share >= CONFIG.selection.min_share  # it would pass on the score alone
    assert d.comparison.after.f1 < d.comparison.before.f1
    assert d.decision.identified == ()
    assert d.decision.refusal.guard == F1_LOSS


def test_modes_below_the_detector_band_are_reported_apart_not_as_false_alarms(toy, toy_steps):
    """The toy's 881 Hz clip mode is named out of band in every run; a configured wider band counts it again."""
    solve, effects = toy
    campaign = simulate_campaign(toy_steps, {}, solve, effects, seed=2)
    d = diagnose(campaign, solve, effects, DiagnosisConfig(bootstrap=50, candidates=('material_damping',)))
    assert d.band_hz == (1250.0, 16000.0)
    (clip,) = d.out_of_band
    assert clip['label'] == 'clip' and abs(clip['frequency_hz'] - 881) < 50 and clip['n_runs'] == 72
    assert clip['side'] == 'below'
    wide = diagnose(
        campaign,
        solve,
        effects,
        DiagnosisConfig(bootstrap=50, candidates=('material_damping',), band_hz=(500.0, 16000.0)),
    )
    assert wide.band_source == 'config' and wide.out_of_band == []
    assert wide.baseline.false_alarms == d.baseline.false_alarms + 72
    with pytest.raises(Exception, match='band_hz'):
        DiagnosisConfig(band_hz=(3000.0, 2000.0))


def test_a_flat_valley_is_refined_at_its_edge_where_the_score_changes():
    """Tied minima (an effect that silences everything from 0.0025 on) get refined between 0 and 0.0025."""
    import numpy as np

    from gap_diagnosis.fitting.grid import refine_points

    values = np.linspace(0.0, 0.01, 5)
    flat = refine_points(values, np.array([0.93, 0.67, 0.67, 0.67, 0.67]), 4)
    assert flat.tolist() == pytest.approx([0.0025 * f for f in (1 / 6, 1 / 3, 2 / 3, 5 / 6)])
    strict = refine_points(values, np.array([0.93, 0.6, 0.5, 0.7, 0.8]), 4)
    assert strict.tolist() == pytest.approx([0.005 + 0.0025 * f for f in (-2 / 3, -1 / 3, 1 / 3, 2 / 3)])


def test_a_second_effect_that_fails_where_the_campaign_extrapolates_is_refused():
    """The pair's extrapolation-split shares are compared with the first effect's alone: a loss > 5 % refuses it."""
    from types import SimpleNamespace

    from gap_diagnosis.forward_selection import extrapolation_losses

    first = SimpleNamespace(split_shares={'extrapolate T': 0.47, 'extrapolate p': 0.47, 'extrapolate v': 0.37})
    proxy = SimpleNamespace(split_shares={'extrapolate T': 0.18, 'extrapolate p': 0.18, 'extrapolate v': 0.49})
    fine = SimpleNamespace(split_shares={'extrapolate T': 0.45, 'extrapolate p': 0.50, 'extrapolate v': 0.40})
    assert set(extrapolation_losses(first, proxy, 0.05)) == {'extrapolate T', 'extrapolate p'}
    assert extrapolation_losses(first, fine, 0.05) == {}


def test_deleting_modes_heard_shifted_is_told_from_moving_them_onto_their_tones():
    """Removed false alarms that were displaced (a missed tone nearby) count as deleted unless hits replace them."""
    import numpy as np

    from gap_diagnosis.comparison.metrics import FP, FP_DISPLACED, STATS, TP
    from gap_diagnosis.guards import deleted_heard_share

    def stats(tp, fp, displaced):
        row = np.zeros((1, len(STATS)))
        row[0, [TP, FP, FP_DISPLACED]] = tp, fp, displaced
        return row

    base = stats(48, 72, 45)
    assert deleted_heard_share(base, stats(48, 0, 0)) == pytest.approx(45 / 72)  # deleted: no hit gained
    assert deleted_heard_share(base, stats(93, 0, 0)) == 0.0  # moved onto 45 tones
    assert deleted_heard_share(base, stats(48, 72, 45)) == 0.0  # nothing removed


def test_hits_gained_far_looser_than_the_baseline_hits_are_measured_as_such():
    """The marginal |error| of the hits a correction gains, and its ratio to the baseline hits' mean error."""
    import numpy as np

    from gap_diagnosis.comparison.metrics import STATS, SUM_ABS, TP
    from gap_diagnosis.guards import gained_hit_error

    def stats(tp, sum_abs):
        row = np.zeros((1, len(STATS)))
        row[0, [TP, SUM_ABS]] = tp, sum_abs
        return row

    base = stats(116, 116 * 7.0)
    n, ratio, err, low = gained_hit_error(base, stats(146, 116 * 7.0 + 30 * 28.0))  # the gyroscopic case
    assert (n, err) == (30.0, pytest.approx(28.0)) and ratio == pytest.approx(4.0) == low
    # kept pairs brought 1 Hz closer are credited: the gained hits cost (30 * 7 - 116) / 30 Hz each
    _, ratio, err, _ = gained_hit_error(base, stats(146, 116 * 6.0 + 30 * 7.0))
    assert err == pytest.approx((30 * 7.0 - 116) / 30) and ratio < 1.0
    assert gained_hit_error(base, stats(118, 116 * 7.0 + 2 * 50.0)) is None  # 2 hits: too few to judge
    assert gained_hit_error(base, stats(90, 90 * 7.0)) is None  # hits lost, none gained
    # more hits gained than the baseline had (a falling friction curve, validation trial 34: 256 -> 1602 hits)
    assert gained_hit_error(base, stats(116 + 117, 116 * 7.0 + 117 * 28.0)) is None
    # the bootstrap's lower end: 6 gained hits, one cell holding all of their error, prove little
    cells = np.vstack([stats(20, 140.0), stats(20, 140.0), stats(20, 140.0)])
    model = np.vstack([stats(20, 140.0), stats(20, 140.0), stats(26, 140.0 + 6 * 21.0)])
    weights = np.array([[1.0, 1.0, 1.0], [2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 1.0, 2.0]] * 10)
    _, ratio, _, low = gained_hit_error(cells, model, weights)
    assert ratio == pytest.approx(3.0) and low == 0.0


def test_a_correction_must_raise_f1_or_bring_the_kept_tones_closer():
    """The agreement check, as applied to the identified model and to a second effect against the first alone."""
    from types import SimpleNamespace

    from gap_diagnosis.comparison.before_after import Comparison, Interval, KeptPairs
    from gap_diagnosis.guards import AGREEMENT, agreement_refusal
    from gap_diagnosis.selection import SelectionConfig

    def comparison(f1_before, f1_shrink, kept):
        return Comparison(
            SimpleNamespace(f1=f1_before), None, {}, {'one_minus_f1': Interval(f1_shrink, 0.0, 0.0)}, KeptPairs(*kept)
        )

    sel = SelectionConfig()
    # the 200-run benchmark: material_damping on top of pad_modulus_temperature, F1 0.794 -> 0.801
    assert agreement_refusal(comparison(0.794, 0.034, (502, 7.11, 7.43)), sel).guard == AGREEMENT
    assert agreement_refusal(comparison(0.794, 0.142, (502, 7.11, 7.43)), sel) is None  # F1 rises
    assert agreement_refusal(comparison(0.794, 0.0, (529, 8.02, 7.11)), sel) is None  # a pure shift
    assert agreement_refusal(comparison(0.05, 0.0, (3, 7.0, 7.0)), sel) is None  # a silent brake's gap


def test_a_correction_that_deletes_most_of_a_mode_family_heard_shifted_is_refused():
    """Hits far beyond the bench's tone repeatability that become misses: the family's mode deleted, not moved."""
    from types import SimpleNamespace

    from gap_diagnosis.comparison.before_after import Comparison, DeletedShifted, most_deleted_family
    from gap_diagnosis.comparison.metrics import Pair
    from gap_diagnosis.guards import DELETED_SHIFTED, deleted_shifted_refusal
    from gap_diagnosis.selection import SelectionConfig

    def comparison(label, deleted, hits):
        return Comparison(
            SimpleNamespace(), None, {}, {}, deleted_shifted=DeletedShifted(label, deleted, hits), shifted_above_hz=20.4
        )

    sel = SelectionConfig()
    # validation seed 2, trial 23: stiffer clips (+0.18) shift the heard clip modes ~90 Hz; damping deleted 52 of 67
    assert deleted_shifted_refusal(comparison('clip', 52, 67), sel).guard == DELETED_SHIFTED
    # the thesis-like case's true damping: 25 of the 77 disc 5ND hits (heard 110-175 Hz low) deleted
    assert deleted_shifted_refusal(comparison('disc 5ND', 25, 77), sel) is None
    assert deleted_shifted_refusal(comparison('clip', 2, 3), sel) is None  # fewer than 3: too few to judge

    def pair(run, predicted, measured, label):
        return Pair(run, predicted, measured, 1.0, 80.0, label)

    base = [
        pair(0, 4600.0, 4690.0, 'clip'),
        pair(1, 4600.0, 4695.0, 'clip'),
        pair(2, 4600.0, 4605.0, 'clip'),
        pair(0, 3500.0, 3380.0, 'disc 5ND'),
        pair(1, 3500.0, 3502.0, 'disc 5ND'),
    ]
    kept = {(2, 4605.0), (1, 3502.0)}
    assert most_deleted_family(base, kept, 20.0) == ('clip', 2, 3)  # 2/3 of the clip hits, 1/2 of the disc's
    assert most_deleted_family(base, kept, 100.0) == ('disc 5ND', 1, 2)  # only the disc's 120 Hz is shifted
    assert most_deleted_family(base, kept, float('nan')) == ('', 0, 0)  # no repeatability: none counted
    # a single deleted pad hit (1 of 1) does not hide the clip family's 3 of 4, which can be judged
    more = [*base, pair(3, 4600.0, 4700.0, 'clip'), pair(0, 5200.0, 5300.0, 'pad')]
    assert most_deleted_family(more, kept, 20.0) == ('clip', 3, 4)


def test_toy_damping_cannot_be_told_from_a_growth_threshold(toy, toy_mid, toy_steps):
    """With the bench chain the toy's damping ties with a growth threshold: answered as observation, damping named."""
    solve, effects = toy
    campaign = simulate_campaign(toy_steps, {'material_damping': toy_mid['material_damping']}, solve, effects, seed=11)
    d = diagnose(campaign, solve, effects, DiagnosisConfig(bootstrap=150))
    assert d.answer['class'] == 'observation'
    assert d.decision.identified[0] == 'observation_min_growth'
    assert 'material_damping' in d.decision.indistinguishable
