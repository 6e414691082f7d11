"""The bridge node refuses a bad setting or a taken port with one line naming it, exit 2, no traceback."""

from __future__ import annotations

import socket
import subprocess
import sys

import pytest

pytestmark = pytest.mark.dds

BRIDGE = [sys.executable, '-m', 'bench_live.nodes.bridge', '--ros-args', '-p']


def test_a_bad_scale_is_one_line_and_exit_2() -> None:
    done = subprocess.run([*BRIDGE, 'db_min:=120.0'], capture_output=True, text=True, timeout=60, check=False)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines()[-1] == 'bench_live_bridge: db_min (120.0) must be below db_max (100.0)'
    assert 'Traceback' not in done.stderr


def test_a_taken_port_is_named() -> None:
    with socket.socket() as taken:
        taken.bind(('127.0.0.1', 0))
        taken.listen()
        port = taken.getsockname()[1]
        done = subprocess.run([*BRIDGE, f'port:={port}'], capture_output=True, text=True, timeout=60, check=False)
    assert done.returncode == 2
    assert f'bench_live_bridge: host/port: cannot listen on 127.0.0.1:{port}' in done.stderr
    assert 'Traceback' not in done.stderr
