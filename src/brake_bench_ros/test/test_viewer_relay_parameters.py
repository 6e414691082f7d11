"""The viewer relay refuses a bad parameter value with one line naming it, exit 2, before it opens anything."""

from __future__ import annotations

import pytest

from brake_bench_ros.testing import run_refusing_node

pytestmark = pytest.mark.dds


@pytest.mark.parametrize(
    ('param', 'line'),
    [
        ('viewer_domain_id:=lan', "bench_viewer_relay: parameter viewer_domain_id = 'lan' must be an integer"),
        (
            'topics:=[/bench/status]',
            'bench_viewer_relay: parameter topics: \'/bench/status\' is not "/topic=pkg/msg/Type"',
        ),
        (
            'viewer_address:=127.0.0.1',
            'bench_viewer_relay: parameter viewer_address: 127.0.0.1 must be the address of the LAN interface'
            ' viewers use',
        ),
    ],
)
def test_a_bad_value_is_one_line_and_exit_2(param: str, line: str) -> None:
    assert run_refusing_node('brake_bench_ros.viewer_relay', [param]) == line
