"""The predictor node refuses a bad parameter value with one line naming it, exit 2, before any sweep."""

from __future__ import annotations

import pytest

from brake_bench_ros.testing import run_refusing_node

pytestmark = pytest.mark.dds


@pytest.mark.parametrize(
    ('param', 'line'),
    [
        ('mu:=2.0', 'cea_predictor: parameter mu = 2.0 is outside [0.0, 1.5] (NaN = the table default)'),
        ('publish_stale:=often', "cea_predictor: parameter publish_stale = 'often' must be true or false"),
    ],
)
def test_a_bad_value_is_one_line_and_exit_2(param: str, line: str) -> None:
    assert run_refusing_node('cea_predictor.nodes.predictor', [param]) == line
