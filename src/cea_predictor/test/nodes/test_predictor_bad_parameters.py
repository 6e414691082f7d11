"""The predictor node refuses a bad parameter value with one line naming it, exit 2, before any sweep."""

from __future__ import annotations

import subprocess
import sys

import pytest

pytestmark = pytest.mark.dds


@pytest.mark.parametrize(
    ('param', 'line'),
    [
        ('mu:=2.0', 'cea_predictor: parameter mu = 2.0 is outside [0.0, 1.5] (NaN = the table default)'),
        ('publish_stale:=often', "cea_predictor: parameter publish_stale = 'often' must be true or false"),
    ],
)
def test_a_bad_value_is_one_line_and_exit_2(param: str, line: str) -> None:
    done = subprocess.run(
        [sys.executable, '-m', 'cea_predictor.nodes.predictor', '--ros-args', '-p', param],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip().splitlines()[-1] == line
    assert 'Traceback' not in done.stderr
