"""The bench's tone repeatability, measured on the repeats of simulated campaigns with a known tone drift."""

from __future__ import annotations

import math

import pytest

from gap_diagnosis.comparison.repeatability import tone_repeatability_hz
from gap_diagnosis.simulation.campaign import BenchModel, grid_steps, simulate_campaign

STEPS = [2.5, 3.3, 4.0], [30.0, 100.0], [30.0, 90.0]


def campaign(toy, drift_hz: float, repeats: int):
    steps = grid_steps(*STEPS, repeats=repeats)
    solve, effects = toy
    return simulate_campaign(steps, {}, solve, effects, BenchModel(frequency_sd_hz=drift_hz), seed=3)


def test_repeatability_follows_the_bench_tone_drift(toy):
    """Two draws with sd s differ by |N(0, s sqrt 2)| (median 0.95 s); the nearest of two others lies closer."""
    fine, coarse = (tone_repeatability_hz(campaign(toy, s, repeats=3), 0.05) for s in (8.0, 24.0))
    assert 0.3 * 8.0 <= fine <= 0.95 * 8.0
    assert coarse / fine == pytest.approx(3.0, rel=0.3)


def test_without_repeated_cells_no_repeatability_is_claimed(toy):
    assert math.isnan(tone_repeatability_hz(campaign(toy, 8.0, repeats=1), 0.05))
