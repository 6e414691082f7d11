"""`brake-bench up`: starts each configured node as its own process, stops all on SIGTERM, names a node that dies."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from brake_bench_ros.testing import RosProbe

NODES_DIR = Path(__file__).parent / 'nodes'


def _config(tmp_path: Path, text: str) -> Path:
    path = tmp_path / 'bench.yaml'
    path.write_text(text)
    return path


def _up(config: Path, tmp_path: Path, *extra: str) -> subprocess.Popen[str]:
    env = dict(os.environ, PYTHONPATH=f'{NODES_DIR}{os.pathsep}{os.environ.get("PYTHONPATH", "")}')
    return subprocess.Popen(
        [
            sys.executable,
            '-m',
            'brake_bench.cli',
            'up',
            '--config',
            str(config),
            '--log-dir',
            str(tmp_path / 'logs'),
            *extra,
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )


# Node names of this session's own (pid), so that nodes left over by another session cannot satisfy a wait.
A, B = f'idle_a_{os.getpid()}', f'idle_b_{os.getpid()}'
TWO_NODES = f"""
brake_bench_up:
  ros__parameters:
    nodes: ["{A}=idle_node", "{B}=idle_node"]
    startup_timeout_s: 30.0
    shutdown_timeout_s: 5.0
{B}:
  ros__parameters:
    die_after_s: {{die}}
"""


def test_graph_comes_up_and_sigterm_stops_every_node(tmp_path: Path, ros: RosProbe) -> None:
    proc = _up(_config(tmp_path, TWO_NODES.format(die=0.0)), tmp_path)
    try:
        ros.wait_for_node(A, timeout=30)
        ros.wait_for_node(B, timeout=30)
    finally:
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    assert 'SIGTERM received' in out
    assert f'{A}: 0' in out
    assert f'{B}: 0' in out
    assert (tmp_path / 'logs' / f'{A}.log').exists()


def test_a_node_that_dies_stops_the_graph_and_is_named(tmp_path: Path) -> None:
    proc = _up(_config(tmp_path, TWO_NODES.format(die=1.5)), tmp_path)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 1
    assert f"node '{B}' (idle_node) exited with code 3" in err
    assert f'{A}: 0' in out


@pytest.mark.parametrize(
    ('text', 'expected'),
    [
        ('brake_bench_up: [1, 2', 'not valid YAML'),
        ('other_node:\n  ros__parameters: {}\n', "key 'brake_bench_up' missing"),
        ('brake_bench_up:\n  ros__parameters:\n    nodes: []\n', 'key brake_bench_up.ros__parameters.nodes: expected'),
        (
            'brake_bench_up:\n  ros__parameters:\n    nodes: ["no_module_here"]\n',
            'nodes[0]: expected "node_name=python.module"',
        ),
        ('brake_bench_up:\n  ros__parameters:\n    nodes: ["a=no_such_pkg.mod"]\n', 'no_such_pkg.mod'),
        (
            'brake_bench_up:\n  ros__parameters:\n    nodes: ["a=idle_node"]\n    startup_timeout_s: -1\n',
            'startup_timeout_s: expected a positive number of seconds, got -1',
        ),
    ],
)
def test_malformed_config_names_file_and_key_and_starts_nothing(tmp_path: Path, text: str, expected: str) -> None:
    config = _config(tmp_path, text)
    proc = _up(config, tmp_path)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 2
    assert str(config) in err
    assert expected in err
    assert 'starting' not in out
    assert not (tmp_path / 'logs').exists()


def test_missing_config_is_named(tmp_path: Path) -> None:
    proc = _up(tmp_path / 'nope.yaml', tmp_path)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 2
    assert 'nope.yaml: config file not found' in err


def test_help_describes_commands() -> None:
    out = subprocess.run(
        [sys.executable, '-m', 'brake_bench.cli', '--help'], capture_output=True, text=True, check=True
    ).stdout
    assert 'up' in out
    out = subprocess.run(
        [sys.executable, '-m', 'brake_bench.cli', 'up', '--help'], capture_output=True, text=True, check=True
    ).stdout
    assert '--config' in out
    assert 'Ctrl-C' in out
