"""What the bench hears and records, on the project's real CEA engine (issue 14): observation and measurement.

A perfect model scores as one (predicted modes closer than the detector resolves are one tone, as measured
tones are); hearing limited by radiation (modes of low disc participation never heard, no physics effect
at work) is answered as observation, not damping; an offset in the recorded pressure is answered as the
measurement, with its value. Matrix and settings as in test_engine_diagnosis.py (48 applications, 50
bootstrap resamples); numbers in docs/gap.md, "What the bench hears and records".
"""

from __future__ import annotations

import dataclasses
import functools

from gap_diagnosis.chain import MEASUREMENT, MIN_RADIATION, OBSERVATION, PRESSURE_OFFSET, chain_effects
from gap_diagnosis.comparison.metrics import model_gap
from gap_diagnosis.diagnosis import Diagnosis, DiagnosisConfig, diagnose
from gap_diagnosis.fitting.grid import predictions
from gap_diagnosis.prediction import CachedSolver, InBand, engine_solver
from gap_diagnosis.simulation.campaign import BenchModel, grid_steps, simulate_campaign

SEED = 1
STEPS = grid_steps([2.0, 3.0, 4.0, 5.0], [120.0, 30.0], [20.0, 60.0, 100.0], repeats=2)
CONFIG = DiagnosisConfig(bootstrap=50)
SOLVE, EFFECTS = engine_solver()
SOLVER = CachedSolver(SOLVE)
# every unstable mode in the band is heard, at its own frequency: the data are the model's
EXACT_BENCH = BenchModel(
    growth_ref_per_s=1e-6, spurious_per_run=0.0, detection_floor_dba=0.0, pad_scatter_sd_fraction=0.0
)


@functools.cache
def diagnosed(case: str) -> Diagnosis:
    """The blind diagnosis of a campaign made from the baseline itself with the named bench (cached)."""
    bench = {
        'radiation': BenchModel(radiation_by_disc_participation=True),
        'pressure': BenchModel(recorded_pressure_offset_bar=0.5),
    }[case]
    campaign = simulate_campaign(STEPS, {}, SOLVE, EFFECTS, bench, seed=SEED, source=case)
    return diagnose(campaign, SOLVE, EFFECTS, CONFIG, solver=SOLVER)


def test_a_perfect_model_scores_f1_of_at_least_0_95_on_its_own_data():
    """The clip triplet (4322/4357/4362 Hz) is heard as one tone, so it is predicted as one: no false alarms."""
    campaign = simulate_campaign(STEPS, {}, SOLVE, EFFECTS, EXACT_BENCH, seed=SEED, source='exact')
    grouped = model_gap(campaign, predictions(campaign, InBand(SOLVER, campaign.band_hz), {}), 0.05).metrics
    assert grouped.f1 >= 0.95
    assert grouped.false_alarms <= 0.05 * grouped.true_hits
    # the control: predicted modes kept apart (resolution far finer than the detector's) charge the triplet
    apart = model_gap(campaign, predictions(campaign, InBand(SOLVER, campaign.band_hz, 1e-9), {}), 0.05).metrics
    assert apart.false_alarms > 20 * max(grouped.false_alarms, 1)
    assert apart.f1 < 0.9


def test_radiation_limited_hearing_is_answered_as_observation_not_damping():
    """The clip modes (disc participation ~0) never radiate to the microphone: what the bench hears, not physics."""
    d = diagnosed('radiation')
    assert d.answer['class'] == OBSERVATION
    assert d.decision.identified[0] == MIN_RADIATION
    assert 'material_damping' not in d.decision.identified
    unheard = d.answer['unheard']
    assert isinstance(unheard, list)
    assert unheard[0]['label'] == 'clip'
    assert unheard[0]['disc_participation'] < 0.05
    assert d.comparison is not None
    assert d.comparison.shrink['one_minus_f1'].value > 0.3
    # each part of the gap by class: the observation account identified, physics and measurement named apart
    parts = d.answer['by_class']
    assert isinstance(parts, list)
    assert parts[0]['class'] == OBSERVATION and parts[0]['status'] == 'identified'
    assert {'physics', MEASUREMENT, 'none'} <= {p['class'] for p in parts}


def test_an_offset_in_the_recorded_pressure_is_answered_as_the_measurement_with_its_value():
    """Recorded pressure 0.5 bar above the true one: the measurement, fitted within 10 % of its range."""
    d = diagnosed('pressure')
    assert d.answer['class'] == MEASUREMENT
    assert d.decision.identified[0] == PRESSURE_OFFSET
    info = chain_effects()[PRESSURE_OFFSET]
    assert d.model is not None
    fitted = d.model.parameters[0]
    assert fitted.unit == 'bar'
    assert abs(fitted.value - 0.5) <= 0.1 * (info.high - info.low)


def test_the_bench_chain_can_be_left_out():
    """With bench_chain off the registry holds only the CEA's effects (the earlier method, for comparison)."""
    campaign = simulate_campaign(STEPS[:12], {}, SOLVE, EFFECTS, seed=SEED, source='off')
    d = diagnose(campaign, SOLVE, EFFECTS, dataclasses.replace(CONFIG, bench_chain=False, bootstrap=20), solver=SOLVER)
    assert all(c.name in EFFECTS for c in d.ranked)
