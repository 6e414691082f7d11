"""`brake-bench analyze` over 20 simulated recordings: a 2-worker LocalCluster and one process write the same."""

from __future__ import annotations

from pathlib import Path

import pytest

from brake_bench.cli import main
from brake_bench.testing.simulated_recordings import write_simulated_recording

N_RECORDINGS = 20
TABLES = ('events.csv', 'vibration_events.csv', 'runs.csv')


@pytest.fixture(scope='module')
def archive(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    root = tmp_path_factory.mktemp('archive')
    paths = []
    for seed in range(N_RECORDINGS):
        path = root / f'rec{seed:02d}'
        write_simulated_recording(path, seed, duration_s=4.0, applications=2)
        paths.append(path)
    return paths


def _files(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob('*')) if p.is_file()}


def test_two_workers_and_one_process_write_identical_tables_and_dataset(archive: list[Path], tmp_path: Path) -> None:
    outs = {}
    for workers in (1, 2):
        out, data = tmp_path / f'out{workers}', tmp_path / f'data{workers}'
        argv = ['analyze', *map(str, archive), '--out', str(out), '--dataset', str(data), '--no-plots', '--quiet']
        assert main([*argv, '--workers', str(workers)]) == 0
        outs[workers] = (out, data)
    (one, one_data), (two, two_data) = outs[1], outs[2]
    for name in TABLES:
        assert (one / name).read_bytes() == (two / name).read_bytes(), name
    runs = (one / 'runs.csv').read_text().splitlines()
    assert len(runs) == 1 + 2 * N_RECORDINGS  # header + two applications per recording, in input order
    assert [r.split(',')[0] for r in runs[1::2]] == [p.name for p in archive]
    assert sum(1 for _ in (one / 'events.csv').open()) > N_RECORDINGS  # most applications squeal
    files_one, files_two = _files(one_data), _files(two_data)
    assert sorted(files_one) == sorted(files_two)
    assert sum(1 for f in files_one if f.startswith('recordings/')) == N_RECORDINGS
    assert files_one == files_two  # the Parquet parts byte for byte
