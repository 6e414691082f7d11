"""The detector node refuses a bad parameter value (its own or a detector setting): one line, exit 2."""

from __future__ import annotations

import pytest

from brake_bench_ros.testing import run_refusing_node

pytestmark = pytest.mark.dds


@pytest.mark.parametrize(
    ('param', 'line'),
    [
        ('idle_end_s:=0.0', 'squeal_detector: parameter idle_end_s = 0.0 must be a positive, finite number'),
        (
            'audio_topic:=bench/audio',
            "squeal_detector: parameter audio_topic = 'bench/audio' must be a topic name starting with /",
        ),
        ('publish_peaks:=3', 'squeal_detector: parameter publish_peaks = 3 must be true or false'),
    ],
)
def test_a_bad_value_is_one_line_and_exit_2(param: str, line: str) -> None:
    assert run_refusing_node('squeal_detector.nodes.detector', [param]) == line
