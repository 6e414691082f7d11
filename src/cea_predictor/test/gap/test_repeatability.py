"""The bench's tone repeatability, measured on the repeats of simulated campaigns with a known tone drift."""

from __future__ import annotations

import math

import pytest

from cea_predictor.gap.campaign import BenchModel, grid_steps, simulate_campaign
from cea_predictor.gap.repeatability import tone_repeatability_hz
from cea_predictor.gap.toy import TOY_EFFECTS, toy_solve

STEPS = [2.5, 3.3, 4.0], [30.0, 100.0], [30.0, 90.0]


def campaign(drift_hz: float, repeats: int):
    steps = grid_steps(*STEPS, repeats=repeats)
    return simulate_campaign(steps, {}, toy_solve, TOY_EFFECTS, BenchModel(frequency_sd_hz=drift_hz), seed=3)


def test_repeatability_follows_the_bench_tone_drift():
    """Two draws with sd s differ by |N(0, s sqrt 2)| (median 0.95 s); the nearest of two others lies closer."""
    fine, coarse = (tone_repeatability_hz(campaign(s, repeats=3), 0.05) for s in (8.0, 24.0))
    assert 0.3 * 8.0 <= fine <= 0.95 * 8.0
    assert coarse / fine == pytest.approx(3.0, rel=0.3)


def test_without_repeated_cells_no_repeatability_is_claimed():
    assert math.isnan(tone_repeatability_hz(campaign(8.0, repeats=1), 0.05))
