"""The batch layer: results in input order in process and on a LocalCluster that listens on loopback only."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from brake_bench.batch import Batch, BatchOptions
from brake_bench.errors import BenchError


def _square_after(n: int) -> tuple[int, int]:
    """Return n squared with the worker's process id; slower for small n so tasks end out of order."""
    total = 0
    for i in range((20 - n) * 20000):
        total += i
    return n * n, os.getpid()


_STATE_OF_THE_PARENT: list[str] = []


def _parent_state(_item: int) -> list[str]:
    return list(_STATE_OF_THE_PARENT)


def test_local_workers_start_with_what_this_process_holds() -> None:
    """Forked, a worker has this process's modules and their state: it needs not import the analysis stack again."""
    _STATE_OF_THE_PARENT.append('set before the cluster started')
    try:
        with Batch(BatchOptions(workers=2)) as batch:
            out = batch.map(_parent_state, [0, 1, 2, 3])
    finally:
        _STATE_OF_THE_PARENT.clear()
    assert out == [['set before the cluster started']] * 4


def test_the_analysis_batch_imports_no_ros_library() -> None:
    """The process that forks the analysis workers holds no rclpy (so no DDS state is forked)."""
    code = (
        'import sys, brake_bench.batch.analysis, brake_bench.commands.analyze, brake_bench.bringup; '
        "print(sorted(m for m in sys.modules if m.split('.')[0] in {'rclpy', 'rmw', 'rosidl_runtime_py'}))"
    )
    done = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == '[]', done.stdout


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
