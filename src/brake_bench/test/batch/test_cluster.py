"""The batch layer: results in input order in process and on a LocalCluster that listens on loopback only."""

from __future__ import annotations

import os

import pytest

from brake_bench.batch import Batch, BatchOptions
from brake_bench.errors import BenchError


def _square_after(n: int) -> tuple[int, int]:
    """Return n squared with the worker's process id; slower for small n so tasks end out of order."""
    total = 0
    for i in range((20 - n) * 20000):
        total += i
    return n * n, os.getpid()


def test_one_worker_runs_in_this_process() -> None:
    seen: list[int] = []
    with Batch(BatchOptions(workers=1)) as batch:
        assert batch.addresses == []
        out = batch.map(_square_after, list(range(6)), lambda i, r: seen.append(i))
    assert [r[0] for r in out] == [0, 1, 4, 9, 16, 25]
    assert {r[1] for r in out} == {os.getpid()}
    assert seen == list(range(6))


def test_local_cluster_keeps_input_order_and_binds_loopback_only() -> None:
    seen: list[int] = []
    with Batch(BatchOptions(workers=2)) as batch:
        addresses = batch.addresses
        out = batch.map(_square_after, list(range(12)), lambda i, r: seen.append(i))
    assert [r[0] for r in out] == [n * n for n in range(12)]
    assert os.getpid() not in {r[1] for r in out}  # the tasks ran in worker processes
    assert sorted(seen) == list(range(12))
    assert len(addresses) == 3  # scheduler and two workers
    assert all(a.startswith('tcp://127.0.0.1:') for a in addresses), addresses


def test_bad_worker_count_and_unreachable_scheduler_are_one_line_errors() -> None:
    with pytest.raises(BenchError, match='--workers 0'):
        BatchOptions(workers=0)
    with (
        pytest.raises(BenchError, match=r'tcp://127\.0\.0\.1:9'),
        Batch(BatchOptions(scheduler='tcp://127.0.0.1:9', connect_timeout_s=2.0)),
    ):
        pass
