"""`brake-bench run` messages: no graph on the domain is said as such; progress lines count steps one way."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from brake_bench.campaign.session import step_message


@pytest.mark.dds
def test_run_without_a_graph_names_brake_bench_up_and_the_domain() -> None:
    """No controller on this session's domain: exit 1, one line naming the service, the domain and `up`."""
    done = subprocess.run(
        [sys.executable, '-m', 'brake_bench.cli', 'run', 'demo', '--wait-s', '1'],
        capture_output=True,
        text=True,
        timeout=120,
        env=dict(os.environ),
        check=False,
    )
    assert done.returncode == 1, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1
    assert '/bench/start_run' in lines[0]
    assert f'ROS domain {os.environ["ROS_DOMAIN_ID"]}' in lines[0]
    assert '`brake-bench up`' in lines[0]


def test_progress_lines_drop_the_controllers_0_based_step_number() -> None:
    """'step 1: 45 rpm ...' (the controller's index) loses its number; other messages stay."""
    assert step_message('step 1: 45 rpm, 3.8 bar for 4 s') == '45 rpm, 3.8 bar for 4 s'
    assert step_message("matrix 'demo' done: 4 steps") == "matrix 'demo' done: 4 steps"
