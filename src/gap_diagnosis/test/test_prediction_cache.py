"""The cached solver: runs the engine answers alike share one solve, and grouping keeps np.median's numbers."""

from __future__ import annotations

import numpy as np
from gap_toy import toy_solve

from cea_predictor.conditions import OperatingConditions
from gap_diagnosis.prediction import CachedSolver, UnstableModes, engine_solver, group_resolved


def test_speeds_share_one_engine_solve() -> None:
    """Two runs differing in speed only cost one engine solve and get the same modes; a new pressure costs one more."""
    solve, _ = engine_solver()
    solver = CachedSolver(solve)
    slow, fast = OperatingConditions(4.0, 30.0, 0.4), OperatingConditions(4.0, 120.0, 0.4)
    a, b = solver(slow, {}), solver(fast, {})
    assert solver.calls == 1
    assert a.frequency_hz.tolist() == b.frequency_hz.tolist() and a.n > 0
    solver(OperatingConditions(4.5, 30.0, 0.4), {})
    assert solver.calls == 2
    # the gyroscopic term brings the speed back into the matrices: two solves
    solver(slow, {'disc_gyroscopic': 0.5})
    solver(fast, {'disc_gyroscopic': 0.5})
    assert solver.calls == 4


def test_a_model_without_key_is_solved_per_point() -> None:
    """A SolveFn without `key` (the toy, a CEA table) is cached on the rounded point and effects only."""
    solver = CachedSolver(toy_solve)
    solver(OperatingConditions(3.5, 30.0, 0.4), {})
    solver(OperatingConditions(3.5, 120.0, 0.4), {})
    solver(OperatingConditions(3.52, 120.0, 0.4), {})  # rounds to the same 0.1 bar
    assert solver.calls == 2


def test_grouping_takes_the_median_as_numpy_does() -> None:
    """Groups of one, two and three modes: the group's frequency is np.median of its members, bit for bit."""
    f = np.array([3000.0, 4322.3, 4357.1, 4362.9, 5000.1, 5001.7, 7000.0])
    sigma = np.array([1.0, 2.0, 5.0, 3.0, 4.0, 6.0, 1.0])
    grouped = group_resolved(UnstableModes(f, sigma, tuple(f'm{i}' for i in range(f.size))), 0.05)
    expected = [3000.0, float(np.median(f[1:4])), float(np.median(f[4:6])), 7000.0]
    assert grouped.frequency_hz.tolist() == expected
    assert grouped.labels == ('m0', 'm2', 'm5', 'm6')
    assert grouped.real_part_per_s.tolist() == [1.0, 5.0, 6.0, 1.0]


def test_a_given_solver_is_used_and_counts_one_diagnosis_solves(toy, toy_steps) -> None:
    """Diagnose keeps the (empty) solver it is given; a second diagnosis on its cache solves nothing, same answer."""
    from gap_diagnosis.diagnosis import DiagnosisConfig, diagnose
    from gap_diagnosis.simulation.campaign import simulate_campaign

    solve, effects = toy
    campaign = simulate_campaign(toy_steps, {'pad_modulus_temperature': 0.0025}, solve, effects, seed=5)
    config = DiagnosisConfig(bootstrap=50, bench_chain=False, forward_selection=False)
    solver = CachedSolver(solve)
    first = diagnose(campaign, solve, effects, config, solver=solver)
    assert first.n_solves == solver.calls > 0
    again = diagnose(campaign, solve, effects, config, solver=solver)
    assert again.n_solves == 0
    assert again.decision == first.decision
    assert [p.value for p in again.model.parameters] == [p.value for p in first.model.parameters]


def _grouped_by_median(f: np.ndarray, sigma: np.ndarray, tolerance_rel: float) -> tuple[list[float], list[float]]:
    """The grouping rule written plainly (np.median of each group, its most unstable mode's growth rate)."""
    groups: list[list[int]] = [[0]]
    for i in range(1, f.size):
        if f[i] - f[i - 1] > 0.5 * tolerance_rel * f[i]:
            groups.append([i])
        else:
            groups[-1].append(i)
    return [float(np.median(f[g])) for g in groups], [float(sigma[g][np.argmax(sigma[g])]) for g in groups]


def test_grouping_matches_the_plain_rule_on_random_spectra() -> None:
    """Random sorted spectra with groups of 1-5 modes: the same frequencies and growth rates, bit for bit."""
    rng = np.random.default_rng(7)
    for _ in range(200):
        centres = np.sort(rng.uniform(1500.0, 9000.0, rng.integers(1, 6)))
        f = np.sort(np.concatenate([c + rng.uniform(0.0, 40.0, rng.integers(1, 6)) for c in centres]))
        sigma = rng.uniform(0.2, 30.0, f.size)
        grouped = group_resolved(UnstableModes(f, sigma, tuple(f'm{i}' for i in range(f.size))), 0.05)
        freq, growth = _grouped_by_median(f, sigma, 0.05)
        assert grouped.frequency_hz.tolist() == freq
        assert grouped.real_part_per_s.tolist() == growth
