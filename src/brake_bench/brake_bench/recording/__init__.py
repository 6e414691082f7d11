"""Recorder core: split rosbag2 (MCAP) bags from one queue-fed writer thread, topic selection, run/step index."""

from __future__ import annotations

from brake_bench.recording.runlog import INDEX_FILE, RunLog, StepSpan, read_index, write_index
from brake_bench.recording.splitter import RecorderStats, SplitInfo, SplitRecorder
from brake_bench.recording.topics import TopicSelection, parse_selection

__all__ = [
    'INDEX_FILE',
    'RecorderStats',
    'RunLog',
    'SplitInfo',
    'SplitRecorder',
    'StepSpan',
    'TopicSelection',
    'parse_selection',
    'read_index',
    'write_index',
]
