"""`sim campaign --level signal`: the detector's work on a 2-worker LocalCluster and in one process write the same."""

from __future__ import annotations

from pathlib import Path

from bench_config.paths import config_path
from brake_bench.cli import main

TABLES = ('events.csv', 'runs.csv', 'campaign.json')


def test_signal_level_campaign_is_identical_on_two_workers_and_in_one_process(tmp_path: Path) -> None:
    """The plant runs in order in the client; each application's detection is a task; the files match byte for byte."""
    matrix = config_path('matrices', 'demo.yaml')
    outs = {}
    for workers in (1, 2):
        out = tmp_path / f'w{workers}'
        argv = ['sim', 'campaign', '--matrix', str(matrix), '--level', 'signal', '--hold-s', '2', '--seed', '3']
        assert main([*argv, '--repeats', '2', '--workers', str(workers), '--out', str(out)]) == 0
        outs[workers] = out
    for name in TABLES:
        assert (outs[1] / name).read_bytes() == (outs[2] / name).read_bytes(), name
    runs = (outs[1] / 'runs.csv').read_text().splitlines()
    assert len(runs) == 1 + 8  # header + 4 steps x 2 repeats, in matrix order
    events = (outs[1] / 'events.csv').read_text().splitlines()[1:]
    assert {int(e.split(',')[13]) for e in events} >= {2, 4}  # the 3.8 / 4.0 bar steps at 45 rpm squeal
