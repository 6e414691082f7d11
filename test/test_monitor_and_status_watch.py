"""`brake-bench monitor --once` and `brake-bench status --watch` on a running simulated bench, as processes."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from brake_bench.testing.bench import simulated_bench
from brake_bench_ros.testing import wait_until

pytestmark = pytest.mark.dds

NODES = ('bench_drivers', 'cea_predictor', 'bench_controller')
CLI = [sys.executable, '-m', 'brake_bench.cli']


def test_monitor_and_status_watch_follow_a_run(ros, repo_root: Path, tmp_path: Path) -> None:
    config = repo_root / 'config' / 'bench.yaml'
    with simulated_bench(ros, tmp_path / 'bench', NODES, rate=2.0, config=config) as (_graph, session):
        watcher = subprocess.Popen(
            [*CLI, 'status', '--watch'], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=dict(os.environ)
        )
        lines: list[str] = []
        reader = threading.Thread(target=lambda: lines.extend(iter(watcher.stdout.readline, '')), daemon=True)
        reader.start()

        def watching() -> bool:
            assert watcher.poll() is None, watcher.stderr.read()
            return bool(lines)  # the latched idle status: the watcher is subscribed before the run starts

        wait_until(watching, 60.0, 'status --watch to print the idle bench')
        session.start('demo', 'watched')

        def at_step_2() -> bool:
            assert watcher.poll() is None, watcher.stderr.read()
            return any('run watched' in line and 'step 2/4' in line for line in list(lines))

        wait_until(at_step_2, 120.0, f'status --watch to show step 2/4 (last lines {lines[-5:]})')
        monitor = subprocess.run(
            [
                *CLI,
                'monitor',
                '--once',
                '--wait-s',
                '60',
                '--expect',
                '/bench/cea/prediction',
                '--expect',
                '/bench/operating_point',
            ],
            capture_output=True,
            text=True,
            timeout=120,
            env={**os.environ, 'COLUMNS': '140'},
            check=False,
        )
        watcher.send_signal(signal.SIGINT)
        _, err = watcher.communicate(timeout=30)
        reader.join(timeout=5)
        session.stop('monitor test done')

    assert watcher.returncode == 0, err
    watched = [line for line in lines if 'run watched' in line]
    assert watched[0].split()[0] in ('IDLE', 'SETTLING_SPEED', 'APPLYING'), watched
    assert len(watched) == len(set(watched))  # a line only when something changed
    assert any(line.startswith('HOLDING  run watched  matrix demo  step 1/4') for line in watched), watched
    assert monitor.returncode == 0, monitor.stderr
    out = monitor.stdout
    # started at step 2/4; a loaded machine may take a few bench seconds to start it: any later step will do
    assert re.search(r'run watched  matrix demo  step [234]/4', out), out
    assert 'Operating point' in out and 'pressure' in out and 'bar' in out, out
    # The CEA section: the predictor runs in this graph and --expect waits for it, so its prediction is shown.
    assert 'CEA at' in out, out
    # Diagnostics listed by status name: the drivers' three nodes publish their arrays apart, any may come first.
    assert 'waiting for /diagnostics' not in out, out
    assert any(name in out for name in ('can_driver: ', 'daq_driver: ', 'bench_drivers')), out
    assert 'waiting for /bench/squeal/peaks' in out, out  # no detector in this graph: said, not faked
