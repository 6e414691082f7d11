from __future__ import annotations

import numpy as np

from gap_diagnosis.fitting.holdout import bootstrap_weights, cell_groups, make_splits
from gap_diagnosis.simulation.campaign import grid_steps, simulate_campaign


def test_kfold_leaves_out_whole_cells_and_covers_every_run_once(toy):
    """Repeats of one operating cell never straddle a split; every run is held out exactly once."""
    solve, effects = toy
    steps = grid_steps([3.0, 4.0], [45.0, 90.0], [30.0, 90.0], repeats=3)
    camp = simulate_campaign(steps, {}, solve, effects, seed=0)
    groups = cell_groups(camp)
    splits = make_splits(camp, k=4, seed=0)
    held = np.concatenate([s.test for s in splits if s.kind == 'kfold'])
    assert sorted(held.tolist()) == list(range(len(camp)))
    for s in splits:
        assert not set(groups[s.train]) & set(groups[s.test]) or s.kind == 'extrapolation'
        assert not set(s.train) & set(s.test)


def test_temperature_extrapolation_split_tests_above_what_it_trains_on(toy, toy_steps):
    """The extrapolating split trains on the cooler runs and tests on the hotter ones."""
    solve, effects = toy
    camp = simulate_campaign(toy_steps, {}, solve, effects, seed=0)
    (s,) = [s for s in make_splits(camp) if 'disc_temperature_c' in s.name]
    t = camp.column('disc_temperature_c')
    assert t[s.train].max() < t[s.test].min()


def test_bootstrap_resamples_whole_cells():
    """Runs of one cell share a weight in every resample; total weight equals the run count on average."""
    groups = np.array([0, 0, 1, 1, 1, 2])
    w = bootstrap_weights(groups, 200, np.random.default_rng(0))
    assert np.all(w[:, 0] == w[:, 1]) and np.all(w[:, 2] == w[:, 4])
    assert abs(w.sum(axis=1).mean() - 6.0) < 0.5


def test_extrapolation_cuts_between_cell_levels_not_inside_one(toy):
    """With two speeds, the speed split trains on every slow run and tests on every fast one."""
    solve, effects = toy
    steps = grid_steps([3.0, 4.0], [30.0, 120.0], [30.0, 90.0], repeats=3)
    camp = simulate_campaign(steps, {}, solve, effects, seed=0)
    (s,) = [s for s in make_splits(camp) if 'speed_rpm' in s.name]
    v = camp.column('speed_rpm')
    assert np.all(v[s.train] < 75.0) and np.all(v[s.test] > 75.0)
    assert s.train.size + s.test.size == len(camp)
    assert 'speed_rpm > 7' in s.name  # the cut lies between the levels
