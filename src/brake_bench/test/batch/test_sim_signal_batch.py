"""`brake-bench sim campaign --level signal` with detection on a 2-worker LocalCluster and in one process."""

from __future__ import annotations

from pathlib import Path

from brake_bench.cli import main

MATRIX = 'grid:\n  pressures_bar: [3.5, 4.0]\n  speeds_rpm: [45]\n  temperatures_c: [40]\n'


def test_signal_campaign_is_the_same_on_two_workers(tmp_path: Path) -> None:
    matrix = tmp_path / 'm.yaml'
    matrix.write_text(MATRIX)
    outs = {}
    for workers in (1, 2):
        out = tmp_path / f'c{workers}'
        argv = ['sim', 'campaign', '--matrix', str(matrix), '--level', 'signal', '--repeats', '2', '--hold-s', '2']
        assert main([*argv, '--seed', '4', '--out', str(out), '--workers', str(workers)]) == 0
        outs[workers] = out
    for name in ('events.csv', 'runs.csv'):
        assert (outs[1] / name).read_bytes() == (outs[2] / name).read_bytes(), name
    runs = (outs[1] / 'runs.csv').read_text().splitlines()
    assert len(runs) == 1 + 4  # two pressures, two repeats, in matrix order
    assert [r.split(',')[2] for r in runs[1:]] == ['0', '1', '2', '3']
