"""`brake-bench gap validate` with 4 trials on a 2-worker LocalCluster and in one process: the same validation."""

from __future__ import annotations

import json
from pathlib import Path

from brake_bench.cli import main

MATRIX = 'grid:\n  pressures_bar: [3.0, 4.0, 5.0]\n  speeds_rpm: [45, 90]\n  temperatures_c: [30, 80]\n'
SMALL = ['--candidates', 'pad_compressibility,material_damping', '--grid-size', '4', '--bootstrap', '40']
WALL_TIMES = {'elapsed_s', 'median_trial_time_s'}


def _without_wall_times(value: object) -> object:
    if isinstance(value, dict):
        return {k: _without_wall_times(v) for k, v in value.items() if k not in WALL_TIMES}
    if isinstance(value, list):
        return [_without_wall_times(v) for v in value]
    return value


def test_two_workers_and_one_process_validate_alike(tmp_path: Path) -> None:
    matrix = tmp_path / 'm.yaml'
    matrix.write_text(MATRIX)
    docs = {}
    for workers in (1, 2):
        out = tmp_path / f'v{workers}'
        argv = ['gap', 'validate', '--trials', '4', '--seed', '3', '--matrix', str(matrix), '--out', str(out)]
        assert main([*argv, *SMALL, '--no-forward', '--quiet', '--workers', str(workers)]) == 0
        (path,) = out.glob('*.json')
        docs[workers] = json.loads(path.read_text())
    one, two = docs[1], docs[2]
    assert [t['spec']['index'] for t in two['trials']] == [0, 1, 2, 3]
    assert one['summary']['trials'] == 4
    assert _without_wall_times(one) == _without_wall_times(two)  # every trial's answer, number and the confusion
