"""`brake-bench run / stop / status` drive a running graph (simulated bench) from other processes over DDS."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

from brake_bench.bringup import Graph, load_bringup
from brake_bench.campaign.session import BenchSession, prepare_params

pytestmark = pytest.mark.dds

NODES = ('bench_drivers', 'bench_controller')
CLI = [sys.executable, '-m', 'brake_bench.cli']


def _cli(*args: str, timeout: float = 300.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*CLI, *args], capture_output=True, text=True, timeout=timeout, env=dict(os.environ),
                          check=False)


@contextmanager
def _bench(ros, repo_root: Path, tmp_path: Path, rate: float) -> Iterator[BenchSession]:
    """Simulated drivers and the controller as processes, sim time at `rate`; node logs shown on failure."""
    params, _ = prepare_params(repo_root / 'config' / 'bench.yaml', tmp_path / 'bench', rate=rate, seed=0)
    graph = Graph(load_bringup(params, only=list(NODES)), tmp_path / 'logs',
                  extra_ros_args=['-p', 'use_sim_time:=true'])
    session = BenchSession(ros.node)
    try:
        graph.start()
        assert not graph.wait_ready(session.nodes_up, 60.0)
        yield session
    except BaseException:
        for proc in graph.processes:
            print(f'----- {proc.spec.name} (exit {proc.returncode}) -----\n{proc.log_text()[-3000:]}')
        raise
    finally:
        session.close()
        graph.stop()


def test_run_follows_a_matrix_to_done_and_status_reports_it(ros, repo_root: Path, tmp_path: Path) -> None:
    """A refused matrix exits 2 naming it; the demo matrix runs to DONE (exit 0); status then says DONE."""
    with _bench(ros, repo_root, tmp_path, rate=4.0):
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
    with _bench(ros, repo_root, tmp_path, rate=1.0) as session:
        follower = subprocess.Popen([*CLI, 'run', 'demo', '--run-id', 'to_stop'], stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True, env=dict(os.environ))
        deadline = time.monotonic() + 60.0
        while not any(s.run_id == 'to_stop' and s.state_name == 'HOLDING' for s in list(session.statuses)):
            assert time.monotonic() < deadline, 'the run never reached HOLDING'
            time.sleep(0.1)
        stopped = _cli('stop', '--reason', 'test stop')
        assert stopped.returncode == 0, stopped.stderr
        out, err = follower.communicate(timeout=60.0)
        assert follower.returncode == 1, out + err
        assert 'run to_stop: STOPPED' in out
        assert 'test stop' in out
