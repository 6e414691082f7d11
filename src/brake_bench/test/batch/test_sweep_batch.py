"""`brake-bench cea sweep` on a 2-worker LocalCluster and in one process: the same table."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from brake_bench.cli import main
from cea_predictor.table import FIELDS, SWEEP_CHUNK, CeaTable

AXES = ['--pressure-bar', '2:5:0.5', '--speed-rpm', '0,45,120', '--mu', '0.3,0.4,0.5,0.6', '--temperature-c', '20,60']


def test_two_workers_and_one_process_sweep_the_same_table(tmp_path: Path) -> None:
    tables = {}
    for workers in (1, 2):
        out = tmp_path / f'sweep{workers}.npz'
        assert main(['cea', 'sweep', *AXES, '--out', str(out), '--quiet', '--workers', str(workers)]) == 0
        tables[workers] = CeaTable.load(out)
    one, two = tables[1], tables[2]
    points = 7 * 3 * 4 * 2
    assert points > 2 * SWEEP_CHUNK  # several chunks, so both workers solve some
    assert one.shape[:4] == two.shape[:4] == (7, 3, 4, 2)
    assert one.content_hash() == two.content_hash()  # axes, every mode field and label, bit for bit
    for f in FIELDS:
        assert np.array_equal(one.data[f], two.data[f], equal_nan=True)
    assert one.labels == two.labels
    same_meta = {k: v for k, v in one.meta.items() if k != 'created_utc'}
    assert same_meta == {k: v for k, v in two.meta.items() if k != 'created_utc'}
