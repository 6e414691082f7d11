"""Tests of the recorder's topic selection."""

from __future__ import annotations

import pytest

from brake_bench.errors import BenchError
from brake_bench.recording.topics import parse_selection


def test_explicit_prefix_and_exclude() -> None:
    """Explicit entries and prefixes are recorded unless excluded; typed entries need no discovery."""
    sel = parse_selection(
        ['/bench/audio=brake_bench_msgs/msg/SignalChunk', '/diagnostics'],
        prefixes=['/bench/'],
        exclude=['/bench/debug'],
    )
    assert sel.wants('/bench/audio') and sel.wants('/bench/anything') and sel.wants('/diagnostics')
    assert not sel.wants('/bench/debug') and not sel.wants('/rosout')
    found = sel.subscribable(
        [
            ('/diagnostics', ['diagnostic_msgs/msg/DiagnosticArray']),
            ('/bench/pressure', ['sensor_msgs/msg/FluidPressure']),
            ('/bench/debug', ['std_msgs/msg/String']),
            ('/rosout', ['rcl_interfaces/msg/Log']),
        ]
    )
    assert found == {
        '/bench/audio': 'brake_bench_msgs/msg/SignalChunk',
        '/diagnostics': 'diagnostic_msgs/msg/DiagnosticArray',
        '/bench/pressure': 'sensor_msgs/msg/FluidPressure',
    }


@pytest.mark.parametrize(
    ('entries', 'prefixes', 'needle'),
    [
        (['bench/audio'], [], "topics[0]: 'bench/audio' is not a topic name"),
        (['/bench/audio=SignalChunk'], [], "type 'SignalChunk' of /bench/audio"),
        ([], ['bench'], "topic_prefixes[0]: 'bench' must start with /"),
    ],
)
def test_bad_entries_refused(entries: list[str], prefixes: list[str], needle: str) -> None:
    """Malformed entries are refused naming the entry."""
    with pytest.raises(BenchError) as info:
        parse_selection(entries, prefixes)
    assert needle in str(info.value)
