"""CEA solves on Dask workers (`gap diagnose --workers`): the diagnosis in process, its solves handed over at once."""

from __future__ import annotations

import pytest

from brake_bench.batch import Batch, BatchOptions
from cea_predictor.conditions import OperatingConditions
from gap_diagnosis.batch_solve import BatchSolve, SolveChunk, solve_chunk
from gap_diagnosis.diagnosis import DiagnosisConfig, diagnose
from gap_diagnosis.prediction import CachedSolver, engine_solver
from gap_diagnosis.report.diagnosis_report import to_json
from gap_diagnosis.simulation.campaign import grid_steps, simulate_campaign

SOLVE, EFFECTS = engine_solver()


def _without_timing(d: dict) -> dict:
    return {k: v for k, v in d.items() if k not in {'timing', 'created_utc'}}


@pytest.fixture(scope='module')
def batch():
    """A local cluster of two forked workers for the module's tests."""
    with Batch(BatchOptions(workers=2)) as b:
        yield b


def test_prefetch_solves_each_distinct_engine_point_once_and_the_calls_then_solve_nothing(batch) -> None:
    """Runs at two speeds share a solve; a measurement offset's true point is solved, not the recorded one."""
    handed: list[int] = []
    many = BatchSolve(batch.map, batch.n_workers)

    def counted(solve, points):
        handed.append(len(points))
        return many(solve, points)

    solver = CachedSolver(SOLVE, solve_many=counted)
    points = [OperatingConditions(p, s, 0.4, disc_temperature_c=t) for p in (2.0, 3.0) for s in (30.0, 120.0)
              for t in (20.0, 60.0, 100.0)]  # fmt: skip
    models = [{}, {'measurement_pressure_offset': 1.0}, {'pad_modulus_temperature': -0.005}]
    made = solver.prefetch(points, models)
    # 2 pressures x 3 temperatures per model (speed is not in the matrices); the 1 bar offset moves one pressure's
    # runs onto the other's points, solved for the baseline already, and the other onto new ones: 6 + 3 + 6
    assert handed == [15] and made == 15 == solver.calls
    reference = CachedSolver(SOLVE)
    for m in models:
        for p in points:
            a, b = solver(p, m), reference(p, m)
            assert a.frequency_hz.tolist() == b.frequency_hz.tolist()
            assert a.real_part_per_s.tolist() == b.real_part_per_s.tolist()
    assert solver.calls == 15  # every answer came from the prefetched solves
    assert solver.prefetch(points, [{}]) == 0


def test_a_point_the_model_refuses_comes_back_as_none() -> None:
    """A refused point in a chunk does not sink the others: None, and the caller asks again to hear why."""
    good = OperatingConditions(3.0, 60.0, 0.4)
    out = solve_chunk(SolveChunk(SOLVE, [(good, {}), (good, {'no_such_effect': 1.0}), (good, {})]))
    assert out[0] is not None and out[1] is None and out[2] is not None
    assert out[0].frequency_hz.tolist() == out[2].frequency_hz.tolist()


def test_a_diagnosis_with_its_solves_on_two_workers_is_the_one_in_process(batch) -> None:
    """Same campaign, seeds and settings: gap.json equal but for its timing, and the same number of solves."""
    steps = grid_steps([2.0, 3.0, 4.0, 5.0], [120.0, 30.0], [20.0, 60.0, 100.0], repeats=2)
    campaign = simulate_campaign(steps, {'mu_temperature': 0.002}, SOLVE, EFFECTS, seed=3, source='engine')
    config = DiagnosisConfig(
        bootstrap=50, candidates=('mu_temperature', 'material_damping', 'observation_min_radiation')
    )
    alone = diagnose(campaign, SOLVE, EFFECTS, config, solver=CachedSolver(SOLVE))
    on_workers = diagnose(
        campaign, SOLVE, EFFECTS, config, solver=CachedSolver(SOLVE, solve_many=BatchSolve(batch.map, batch.n_workers))
    )
    assert alone.decision.identified == ('mu_temperature',), alone.decision.reason
    assert on_workers.n_solves == alone.n_solves > 0
    assert _without_timing(to_json(on_workers)) == _without_timing(to_json(alone))
