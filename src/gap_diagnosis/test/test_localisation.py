from __future__ import annotations

import pytest

from gap_diagnosis.comparison.metrics import evaluate, run_stats
from gap_diagnosis.fitting.grid import predictions
from gap_diagnosis.localisation import localise
from gap_diagnosis.prediction import CachedSolver
from gap_diagnosis.simulation.campaign import simulate_campaign


def _loc(toy, steps, truth, seed=3):
    solve, effects = toy
    camp = simulate_campaign(steps, truth, solve, effects, seed=seed)
    preds = predictions(camp, CachedSolver(solve), {})
    _, pairs, unmatched = evaluate(camp, preds, 0.05)
    return localise(camp, run_stats(camp, preds, 0.05), pairs, unmatched, 0.05)


def test_frequency_error_trend_with_pressure_is_found(toy, toy_steps):
    """Pad stiffening of 0.5/bar in the toy adds 120 x 0.5 = 60 Hz per bar: the trend says so."""
    loc = _loc(toy, toy_steps, {'pad_compressibility': 0.5})
    (trend,) = [t for t in loc.trends if t.variable == 'pressure_bar' and t.mode.startswith('disc 5ND')]
    assert trend.significant
    assert trend.slope_hz_per_unit == pytest.approx(60.0, abs=15.0)
    assert any(f.startswith('disc 5ND') and 'per bar of pressure_bar' in f for f in loc.findings)


def test_temperature_trend_sign_and_silent_clip_mode_are_named(toy, toy_steps):
    """A softening pad lowers frequency with temperature; damped clip modes show as false alarms."""
    loc = _loc(toy, toy_steps, {'pad_modulus_temperature': 0.002, 'material_damping': 0.002})
    (trend,) = [t for t in loc.trends if t.variable == 'disc_temperature_c' and t.mode.startswith('disc 5ND')]
    assert trend.slope_hz_per_unit < 0 and trend.significant
    clip = [m for m in loc.modes if m.label == 'clip' and abs(m.frequency_hz - 4325) < 50]
    assert clip and clip[0].n_false_alarms == clip[0].n_predicted == clip[0].n_runs == 72
    assert any(
        'clip near 4325 Hz: predicted unstable in 72 runs, heard 0 times (false alarm 100%)' in f for f in loc.findings
    )


def test_bins_cover_every_run_once(toy, toy_steps):
    """Each operating variable's bins partition the campaign."""
    loc = _loc(toy, toy_steps, {})
    for rows in loc.bins.values():
        assert sum(b.n_runs for b in rows) == 72
