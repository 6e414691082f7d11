"""A bench recording (rosbag2) written as ASAM MDF4 for asammdf, Vector and Dewesoft tools.

Every SignalChunk channel becomes an MDF4 channel group in its unit at its own rate, with the operating point,
the line pressure, the dyno's stop number and the controller's steps; the layout is squeal_detector's
(`squeal_detector.offline.mdf4file`), which `brake-bench analyze` reads back.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from brake_bench.bag import read_messages
from brake_bench.errors import BenchError
from brake_bench.recording.runlog import RunLog, analysis_steps, indexed_spans

SIGNAL_CHUNK = 'brake_bench_msgs/msg/SignalChunk'
KIND_OF_TOPIC = {
    '/bench/audio': 'microphone',
    '/bench/vibration': 'accelerometer',
    '/bench/force': 'force',
}
"""Channel kind by topic (docs/drivers.md: one SignalChunk topic per kind); others are 'other'."""


def _stamp_s(stamp: Any) -> float:  # a builtin_interfaces Time (rosidl messages carry no types)
    return stamp.sec + stamp.nanosec * 1e-9


def export_mdf4(recording: Path, out: Path) -> Path:
    """Write the recording as an MDF4 file at out (overwritten); BenchError names what is missing."""
    from squeal_detector.offline.mdf4file import Mdf4Recording, channels_from_chunks, write_mdf4

    chunks = []
    kinds: dict[str, str] = {}
    ops: list[tuple[float, float, float, float]] = []
    line: list[tuple[float, float]] = []
    stops: list[tuple[float, float]] = []
    runlog = RunLog()
    for m in read_messages(recording):
        msg = m.msg
        if m.msgtype == SIGNAL_CHUNK:
            data = np.asarray(msg.data, dtype=np.float32)
            chunks.append(
                (
                    msg.channel,
                    msg.unit,
                    float(msg.sample_rate_hz),
                    float(msg.full_scale),
                    int(msg.first_sample_index),
                    _stamp_s(msg.header.stamp),
                    data,
                )
            )
            kinds.setdefault(msg.channel, KIND_OF_TOPIC.get(m.topic, 'other'))
        elif m.msgtype == 'brake_bench_msgs/msg/OperatingPoint':
            ops.append((_stamp_s(msg.header.stamp), msg.pressure_bar, msg.speed_rpm, msg.disc_temperature_c))
        elif m.msgtype == 'sensor_msgs/msg/FluidPressure':
            line.append((_stamp_s(msg.header.stamp), msg.fluid_pressure / 1e5))
        elif m.topic == '/bench/stop_number' and m.msgtype == 'std_msgs/msg/UInt32':
            stops.append((m.timestamp_ns * 1e-9, float(msg.data)))
        elif m.msgtype == 'brake_bench_msgs/msg/BenchStatus':
            runlog.update_from_status(msg, m.timestamp_ns)
    if not chunks:
        msg = f'{recording}: no SignalChunk recorded: nothing to export to MDF4'
        raise BenchError(msg)
    spans = runlog.steps
    if not spans and recording.is_dir():
        spans = indexed_spans(recording)
    steps = analysis_steps(spans)

    def arrays(rows: Sequence[tuple[float, ...]], width: int) -> tuple[np.ndarray, ...]:
        a = np.asarray(rows, dtype=np.float64).reshape(-1, width)
        return tuple(a[:, k] for k in range(width))

    def pairs(rows: Sequence[tuple[float, ...]]) -> tuple[np.ndarray, np.ndarray]:
        times, values = arrays(rows, 2)
        return times, values

    return write_mdf4(
        out,
        Mdf4Recording(
            source=recording.name,
            channels=channels_from_chunks(chunks, kinds),
            operating_points=arrays(ops, 4) if ops else (),
            line_pressure=pairs(line) if line else None,
            stop_numbers=pairs(stops) if stops else None,
            steps=steps,
        ),
    )
