"""`brake-bench run / stop / status` drive a running graph (simulated bench) from other processes over DDS."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from brake_bench.testing.bench import simulated_bench
from brake_bench_ros.testing import wait_until

pytestmark = pytest.mark.dds

NODES = ('bench_drivers', 'bench_controller')
CLI = [sys.executable, '-m', 'brake_bench.cli']


def _cli(*args: str, timeout: float = 300.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*CLI, *args], capture_output=True, text=True, timeout=timeout, env=dict(os.environ), check=False
    )


def test_run_follows_a_matrix_to_done_and_status_reports_it(ros, repo_root: Path, tmp_path: Path) -> None:
    """A refused matrix exits 2 naming it; the demo matrix runs to DONE (exit 0); status then says DONE."""
    with simulated_bench(ros, tmp_path / 'bench', NODES, rate=4.0, config=repo_root / 'config' / 'bench.yaml'):
        refused = _cli('run', 'no_such_matrix', '--wait-s', '20')
        assert refused.returncode == 2, refused.stderr
        assert "refused to start matrix 'no_such_matrix'" in refused.stderr
        done = _cli('run', 'demo', '--run-id', 'cli_run')
        assert done.returncode == 0, done.stdout + done.stderr
        assert 'run cli_run: DONE' in done.stdout
        assert '[100.0 %] step 4/4' in done.stdout
        status = _cli('status')
        assert status.returncode == 0, status.stderr
        assert status.stdout.startswith('DONE  run cli_run  matrix demo  step 4/4  100.0 %')


def test_stop_ends_a_run_in_progress(ros, repo_root: Path, tmp_path: Path) -> None:
    """`brake-bench stop` while `run` follows a matrix: the run ends STOPPED with the reason, run exits 1."""
    with simulated_bench(ros, tmp_path / 'bench', NODES, rate=1.0, config=repo_root / 'config' / 'bench.yaml') as (
        _graph,
        session,
    ):
        follower = subprocess.Popen(
            [*CLI, 'run', 'demo', '--run-id', 'to_stop'],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=dict(os.environ),
        )
        wait_until(
            lambda: any(s.run_id == 'to_stop' and s.state_name == 'HOLDING' for s in list(session.statuses)),
            60.0,
            'the run to reach HOLDING',
        )
        stopped = _cli('stop', '--reason', 'test stop')
        assert stopped.returncode == 0, stopped.stderr
        out, err = follower.communicate(timeout=60.0)
        assert follower.returncode == 1, out + err
        assert 'run to_stop: STOPPED' in out
        assert 'test stop' in out
