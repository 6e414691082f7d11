"""run_node's start-up error handling, in a process of its own as a node runs (rclpy init and signal handlers)."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.dds

_SCRIPT = textwrap.dedent("""
    import sys

    from bench_config.errors import BenchError, BenchFailedError
    from brake_bench_ros import run_node


    class BadConfig(BenchError):
        pass


    def factory():
        raise {error}('sample_rate_hz = -1 is outside [1000, 51200] Hz')


    sys.exit(run_node(factory, [sys.argv[0]], name='fake_node'))
""")


def _run(error: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, '-c', _SCRIPT.format(error=error)],
        capture_output=True,
        text=True,
        timeout=60,
        env=dict(os.environ),
        check=False,
    )


def test_config_error_exits_2_with_one_line_naming_the_field() -> None:
    proc = _run('BadConfig')
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip() == 'fake_node: sample_rate_hz = -1 is outside [1000, 51200] Hz'


def test_bench_failure_exits_1_with_one_line() -> None:
    proc = _run('BenchFailedError')
    assert proc.returncode == 1, proc.stderr
    assert proc.stderr.strip() == 'fake_node: sample_rate_hz = -1 is outside [1000, 51200] Hz'


def test_other_errors_are_not_taken_for_configuration() -> None:
    proc = _run('RuntimeError')
    assert proc.returncode == 1, proc.stderr
    assert 'Traceback' in proc.stderr
    assert 'RuntimeError: sample_rate_hz = -1' in proc.stderr
