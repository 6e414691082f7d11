"""One bench recording (rosbag2) through the squeal detector: its chunks joined, split by brake application.

The task of `brake-bench analyze` and `export` for a bag. Everything it runs is imported at the top, so that a
batch worker forked from the process that imported this module starts with it (`batch.cluster`).
"""

from __future__ import annotations

import dataclasses
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from brake_bench.bag import Damage, RecordingReader
from brake_bench.errors import BenchError
from brake_bench.recording.runlog import RunLog, analysis_steps, indexed_spans
from squeal_detector.detector import Chunk
from squeal_detector.offline.analysis import DataDamage, RecordingAnalysis, RecordingAnalyzer
from squeal_detector.offline.audiofile import MAX_PLAUSIBLE_PA, MAX_SPL_DB
from squeal_detector.operating_point import OperatingPoint
from squeal_detector.settings import DetectorSettings

SIGNAL_CHUNK = 'brake_bench_msgs/msg/SignalChunk'
OPERATING_POINT = 'brake_bench_msgs/msg/OperatingPoint'
BENCH_STATUS = 'brake_bench_msgs/msg/BenchStatus'
FLUID_PRESSURE = 'sensor_msgs/msg/FluidPressure'
STOP_NUMBER = 'std_msgs/msg/UInt32'
STOP_NUMBER_TOPIC = '/bench/stop_number'


def _stamp_s(stamp: Any) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


class ChunkMerger:
    """Joins consecutive chunks of a channel into blocks of about a second before analysis (much faster).

    Only chunks that continue the previous one exactly (next sample index, same rate, unit and full scale, and a
    stamp within 1 us of the one the sample count predicts) are joined, so frame times and results are those of
    the chunk-by-chunk analysis the live node does; anything else is analysed as it is.
    """

    def __init__(self, sink: Callable[[Chunk], None], block_s: float = 1.0) -> None:
        self.sink = sink
        self.block_s = block_s
        self._parts: dict[str, list[Chunk]] = {}

    def add(self, chunk: Chunk) -> None:
        """Take one chunk; blocks are passed on when full or when the stream does not continue."""
        parts = self._parts.get(chunk.channel)
        if parts:
            last = parts[-1]
            first = parts[0]
            n = len(last.data)
            continues = (
                chunk.first_sample_index == last.first_sample_index + n
                and chunk.sample_rate_hz == first.sample_rate_hz
                and chunk.unit == first.unit
                and chunk.full_scale == first.full_scale
                and abs(
                    chunk.stamp_s
                    - (first.stamp_s + (chunk.first_sample_index - first.first_sample_index) / first.sample_rate_hz)
                )
                <= 1e-6
            )
            if not continues:
                self._flush(chunk.channel)
        self._parts.setdefault(chunk.channel, []).append(chunk)
        parts = self._parts[chunk.channel]
        if sum(len(c.data) for c in parts) >= self.block_s * chunk.sample_rate_hz:
            self._flush(chunk.channel)

    def _flush(self, channel: str) -> None:
        parts = self._parts.pop(channel, [])
        if len(parts) == 1:
            self.sink(parts[0])
        elif parts:
            self.sink(dataclasses.replace(parts[0], data=np.concatenate([c.data for c in parts])))

    def flush(self) -> None:
        """Pass on everything held."""
        for channel in list(self._parts):
            self._flush(channel)


def analyze_bag(
    path: Path, settings: DetectorSettings, progress: Callable[[float], None] | None = None, quiet: bool = False
) -> RecordingAnalysis:
    """Analyse one bench recording split by split: every intact SignalChunk through the detector, split by step.

    A damaged split or chunk is named on stderr (one line each) and in the analysis (its span a gap); the steps
    it overlaps say so (runs.csv data_lost_s), so a lost split never reads as a silent brake application.
    """

    def named(damage: Damage) -> None:
        if not quiet:
            print(f'  {path.name}/{damage.line()}', file=sys.stderr, flush=True)

    reader = RecordingReader(path, on_damage=named)
    topics = reader.topics
    if SIGNAL_CHUNK not in topics.values():
        msg = f'{path}: no SignalChunk topic recorded in its readable splits (topics: {sorted(topics)})'
        raise BenchError(msg)
    wanted = (SIGNAL_CHUNK, OPERATING_POINT, BENCH_STATUS, FLUID_PRESSURE)
    selected = sorted(t for t, m in topics.items() if m in wanted or (t, m) == (STOP_NUMBER_TOPIC, STOP_NUMBER))
    start_ns, end_ns = reader.start_ns, reader.end_ns
    analyzer = RecordingAnalyzer(path.name, str(path), settings)
    analyzer.metadata['topics'] = ', '.join(sorted(topics))  # every recorded topic, once
    analyzer.metadata['analysed_topics'] = ', '.join(selected)
    runlog = RunLog()
    merger = ChunkMerger(analyzer.chunk)
    for i, raw in enumerate(reader.messages(selected)):
        msgtype = raw.msgtype
        timestamp_ns = raw.timestamp_ns
        try:
            msg = reader.deserialize(raw)
        except Exception as exc:  # CRC-less chunks can still hold a message that does not decode
            what = f'a {raw.topic} message does not decode ({exc}); dropped'
            reader.note_damage(Damage(path.name, what, raw.timestamp_ns, raw.timestamp_ns, 1))
            continue
        if msgtype == SIGNAL_CHUNK:
            data = np.asarray(msg.data)
            peak = float(np.max(np.abs(data), initial=0.0, where=np.isfinite(data)))
            if msg.unit == 'Pa' and peak > MAX_PLAUSIBLE_PA:
                what = (
                    f'a {raw.topic} chunk holds {peak:.3g} Pa, above {MAX_SPL_DB:g} dB SPL (the loudest sound air '
                    'carries): garbage, dropped'
                )
                reader.note_damage(Damage(path.name, what, raw.timestamp_ns, raw.timestamp_ns, 1))
                continue
            merger.add(
                Chunk(
                    msg.channel,
                    msg.unit,
                    float(msg.sample_rate_hz),
                    int(msg.first_sample_index),
                    _stamp_s(msg.header.stamp),
                    data,
                    float(msg.full_scale),
                )
            )
        elif msgtype == OPERATING_POINT:
            analyzer.operating_point(
                _stamp_s(msg.header.stamp),
                OperatingPoint(msg.pressure_bar, msg.speed_rpm, msg.disc_temperature_c, bool(msg.stale)),
            )
        elif msgtype == FLUID_PRESSURE:
            analyzer.pressure_sample(_stamp_s(msg.header.stamp), msg.fluid_pressure / 1e5)
        elif raw.topic == STOP_NUMBER_TOPIC and msgtype == STOP_NUMBER:
            analyzer.stop_number(timestamp_ns * 1e-9, float(msg.data))
        elif msgtype == BENCH_STATUS:
            runlog.update_from_status(msg, timestamp_ns)
        if progress is not None and i % 200 == 0 and end_ns > start_ns:
            progress((timestamp_ns - start_ns) / (end_ns - start_ns))
    merger.flush()
    spans = runlog.steps
    if path.is_dir() and (not spans or any(d.lost for d in reader.damage)):
        # The recorder's index knows every step even where the recorded /bench/status was lost.
        spans = indexed_spans(path) or spans
    analyzer.damage = [
        DataDamage(
            d.line(),
            d.start_ns * 1e-9 if d.start_ns is not None else math.nan,
            d.end_ns * 1e-9 if d.end_ns is not None else math.nan,
            d.messages_lost,
            d.lost,
        )
        for d in reader.damage
    ]
    analyzer.metadata['chunks_dropped'] = str(reader.chunks_dropped)
    if reader.chunks_unchecked:
        analyzer.metadata['chunks_without_crc'] = str(reader.chunks_unchecked)
    steps = analysis_steps(spans)
    return analyzer.finish(steps)


def is_bag(path: Path) -> bool:
    """Whether the input is read as a rosbag2 recording (a folder of splits, or one .mcap/.db3 file)."""
    return path.is_dir() or path.suffix in {'.mcap', '.db3'}
