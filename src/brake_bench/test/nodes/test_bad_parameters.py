"""The controller, recorder and player refuse a bad parameter value: one line naming node, parameter and value."""

from __future__ import annotations

import pytest

from brake_bench_ros.testing import run_refusing_node

pytestmark = pytest.mark.dds


@pytest.mark.parametrize(
    ('module', 'params', 'line'),
    [
        (
            'controller',
            ['update_rate_hz:=-5.0'],
            'bench_controller: parameter update_rate_hz = -5.0 must be a positive, finite number',
        ),
        (
            'controller',
            ['stale_pressure_s:=soon'],
            "bench_controller: parameter stale_pressure_s = 'soon' must be a number",
        ),
        ('controller', ['max_steps:=0'], 'bench_controller: parameter max_steps = 0 must be an integer > 0'),
        (
            'controller',
            ['matrix_dirs:=[relative/dir]'],
            "bench_controller: parameter matrix_dirs: 'relative/dir' must be an absolute folder"
            ' ("" = config/matrices)',
        ),
        (
            'recorder',
            ['split_s:=0.0'],
            'bench_recorder: parameter split_s = 0.0 must be a positive, finite number',
        ),
        ('recorder', ['queue_depth:=0'], 'bench_recorder: parameter queue_depth = 0 must be an integer >= 1'),
        (
            'player',
            ['bag:=/tmp/none', 'rate:=0.0'],
            'bench_player: parameter rate must be a finite number > 0 (1.0 = real time), got 0.0',
        ),
        (
            'player',
            ['bag:=/tmp/none', 'publish_clock:=maybe'],
            "bench_player: parameter publish_clock = 'maybe' must be true or false",
        ),
    ],
)
def test_a_bad_value_is_one_line_and_exit_2(module: str, params: list[str], line: str) -> None:
    assert run_refusing_node(f'brake_bench.nodes.{module}', params) == line
