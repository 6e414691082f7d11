"""Identifiable beyond the observation account: what a trial's truth adds on top of what the bench hears."""

from __future__ import annotations

import math

import pytest

from bench_config import config_path
from gap_diagnosis.diagnosis import DiagnosisConfig
from gap_diagnosis.prediction import CachedSolver, engine_solver
from gap_diagnosis.simulation.campaign import load_matrix
from gap_diagnosis.validation.oracle import MIN_BEYOND_OBSERVATION
from gap_diagnosis.validation.validate import draw_trials, run_trial

SOLVE, EFFECTS = engine_solver()
SOLVER = CachedSolver(SOLVE)
SEED = 345895  # the blind seed of docs/results/2026-12-17-gap-blind-345895.md


@pytest.fixture(scope='module')
def steps():
    """The validation matrix every event-level trial runs."""
    return load_matrix(config_path('gap', 'validation_matrix.yaml'))


def _trial(index: int, steps):
    spec = draw_trials(60, EFFECTS, SEED)[index]
    return run_trial(spec, steps, SOLVE, EFFECTS, DiagnosisConfig(bootstrap=50), solver=SOLVER)


def test_a_damping_the_radiation_threshold_makes_alike_is_identifiable_only_by_its_own_share(steps) -> None:
    """Trial 52: damping 0.00076 explains 72 % of the gap alone, and 13.5 % of what the radiation threshold leaves.

    The diagnosis answers the observation (the damping adds too little on top of it); the trial is identifiable by
    the plain oracle share, not beyond the observation account.
    """
    result, _ = _trial(52, steps)
    assert (result.spec.effect, result.top1) == ('material_damping', 'observation_min_radiation')
    assert result.identifiable and result.oracle_share > 0.7
    assert result.beyond_observation == pytest.approx(0.135, abs=0.01)
    assert not result.identifiable_beyond_observation


def test_an_effect_the_observation_cannot_make_keeps_its_whole_share_beyond_it(steps) -> None:
    """Trial 1: pad_modulus_temperature -0.0034 is identified; no observation account explains any of its gap."""
    result, _ = _trial(1, steps)
    assert result.top1 == result.spec.effect == 'pad_modulus_temperature'
    assert math.isfinite(result.beyond_observation)
    assert result.beyond_observation == pytest.approx(result.oracle_share, abs=0.01)
    assert result.beyond_observation >= MIN_BEYOND_OBSERVATION and result.identifiable_beyond_observation
