"""Tests of the limit-cycle dynamics."""

from __future__ import annotations

import numpy as np
import pytest

from brake_bench_drivers.plant.config import SquealConfig
from brake_bench_drivers.plant.squeal import LimitCycles


def test_unstable_mode_grows_to_limit_set_by_growth_rate() -> None:
    """Growth 30/s settles at amplitude 1, 7.5/s at 0.5 (A = sqrt(sigma / 30))."""
    cycles = LimitCycles(SquealConfig(growth_reference_per_s=30.0), 2)
    for _ in range(2000):
        cycles.step(np.array([30.0, 7.5]), 0.005)
    np.testing.assert_allclose(cycles.amplitude, [1.0, 0.5], rtol=1e-3)


def test_onset_time_follows_growth_rate() -> None:
    """From the seed 1e-4, half the limit is reached after about ln(5000)/sigma."""
    cycles = LimitCycles(SquealConfig(seed_amplitude=1e-4, growth_reference_per_s=30.0), 1)
    t = 0.0
    while cycles.amplitude[0] < 0.5:
        cycles.step(np.array([30.0]), 0.001)
        t += 0.001
    assert t == pytest.approx(np.log(5000.0) / 30.0, rel=0.05)


def test_step_size_does_not_change_result() -> None:
    """Exact integration: one 0.2 s step equals forty 5 ms steps."""
    a = LimitCycles(SquealConfig(), 1)
    b = LimitCycles(SquealConfig(), 1)
    a.step(np.array([20.0]), 0.2)
    for _ in range(40):
        b.step(np.array([20.0]), 0.005)
    assert a.amplitude[0] == pytest.approx(b.amplitude[0], rel=1e-9)


def test_stable_mode_decays_to_seed() -> None:
    """A squealing mode turned stable decays at least at the minimum rate, down to the seed."""
    cycles = LimitCycles(SquealConfig(min_decay_per_s=8.0, seed_amplitude=1e-4), 1)
    cycles.amplitude[:] = 1.0
    cycles.step(np.array([-1.0]), 0.25)
    assert cycles.amplitude[0] == pytest.approx(np.exp(-2.0), rel=1e-9)
    cycles.step(np.array([-1.0]), 10.0)
    assert cycles.amplitude[0] == pytest.approx(1e-4)
