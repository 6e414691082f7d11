"""Small bench recordings written for tests: real rosbag2 (MCAP) bags of SignalChunk, OperatingPoint, BenchStatus.

`write_bench_bag` is the one writer of synthetic recordings: audio in chunks, operating points and controller
status, each message stamped and written at its time as the recorder stores them. `write_campaign_bag` (a run of
given applications) and `simulated_recordings.write_simulated_recording` (applications drawn from a seed) only
make the signals.
"""

from __future__ import annotations

import array
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Application:
    """One brake application of a synthetic campaign: span [s from t0], setpoints, and its squeals."""

    start_s: float
    end_s: float
    pressure_bar: float
    speed_rpm: float
    tones: Sequence[tuple[float, float, float, float]] = ()
    """(frequency [Hz], level [dB SPL], start [s], end [s]) of each squeal."""


@dataclass(frozen=True)
class StatusRow:
    """One /bench/status of a synthetic run: when [s from t0], the state and the step's setpoints."""

    t_s: float
    done: bool
    step_index: int
    pressure_setpoint_bar: float
    speed_setpoint_rpm: float


@dataclass(frozen=True)
class OperatingPointRow:
    """One /bench/operating_point of a synthetic run: when [s from t0] and the measured point."""

    t_s: float
    pressure_bar: float
    speed_rpm: float
    disc_temperature_c: float


def stamp(msg: Any, t: float) -> None:
    """Set a message's header stamp to t [s] (any ROS message with a header; rosidl messages carry no types)."""
    msg.header.stamp.sec = int(t)
    msg.header.stamp.nanosec = round((t - int(t)) * 1e9)


def write_bench_bag(
    path: Path,
    audio: np.ndarray,
    *,
    sample_rate_hz: float,
    chunk_samples: int,
    operating_points: Iterable[OperatingPointRow],
    statuses: Iterable[StatusRow],
    t0_s: float,
    run_id: str,
    matrix: str,
    step_count: int,
    first_sample_index: int = 0,
    extra_topics: Sequence[str] = (),
) -> None:
    """Write a bag at `path` (a folder): /bench/audio [Pa] in chunks, /bench/operating_point, /bench/status.

    Each chunk is written when its last sample is in; extra_topics get one std_msgs/String each at t0.
    """
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String

    from brake_bench.bag import BagWriter
    from brake_bench_msgs.msg import BenchStatus, OperatingPoint, SignalChunk

    fs = sample_rate_hz
    records: list[tuple[float, str, object]] = [(t0_s, topic, String(data='extra')) for topic in extra_topics]
    for i in range(0, len(audio), chunk_samples):
        t = t0_s + i / fs
        chunk = SignalChunk(
            channel='audio', unit='Pa', sample_rate_hz=fs, first_sample_index=first_sample_index + i, full_scale=0.0
        )
        stamp(chunk, t)
        chunk.data = array.array('f', audio[i : i + chunk_samples].astype(np.float32).tobytes())
        records.append((t + chunk_samples / fs, '/bench/audio', chunk))
    for row in operating_points:
        op = OperatingPoint(
            pressure_bar=row.pressure_bar, speed_rpm=row.speed_rpm, disc_temperature_c=row.disc_temperature_c
        )
        stamp(op, t0_s + row.t_s)
        records.append((t0_s + row.t_s, '/bench/operating_point', op))
    for s in statuses:
        st = BenchStatus(
            state=BenchStatus.STATE_DONE if s.done else BenchStatus.STATE_HOLDING,
            state_name='DONE' if s.done else 'HOLDING',
            matrix_name=matrix,
            run_id=run_id,
            step_index=s.step_index,
            step_count=step_count,
            pressure_setpoint_bar=s.pressure_setpoint_bar,
            speed_setpoint_rpm=s.speed_setpoint_rpm,
        )
        stamp(st, t0_s + s.t_s)
        records.append((t0_s + s.t_s, '/bench/status', st))
    with BagWriter(path) as bag:
        bag.add_topic('/bench/audio', 'brake_bench_msgs/msg/SignalChunk')
        bag.add_topic('/bench/operating_point', 'brake_bench_msgs/msg/OperatingPoint')
        bag.add_topic('/bench/status', 'brake_bench_msgs/msg/BenchStatus')
        for topic in extra_topics:
            bag.add_topic(topic, 'std_msgs/msg/String')
        for t, topic, msg in sorted(records, key=lambda r: r[0]):
            bag.write(topic, round(t * 1e9), serialize_message(msg))


def write_campaign_bag(
    path: Path,
    applications: Sequence[Application],
    *,
    sample_rate_hz: float = 20000.0,
    t0_s: float = 500.0,
    run_id: str = 'r1',
    first_sample_index: int = 0,
    ramp_s: float = 0.5,
    extra_topics: Sequence[str] = (),
) -> None:
    """A bag of one run: audio [Pa] in 50-ms chunks, operating points at 20 Hz, controller status at 4 Hz.

    The pressure ramps up and down over ramp_s at each application's ends; extra_topics get one
    std_msgs/String each (topics the analysis does not read).
    """
    from squeal_detector.synthetic import Tone, synthesize

    fs = sample_rate_hz
    duration = applications[-1].end_s + 0.5
    tones = [Tone(f, spl, a, b) for app in applications for f, spl, a, b in app.tones]
    audio = synthesize(duration, fs, tones, noise_spl_db=45.0)

    def step_at(t: float) -> int:
        return next((k for k, a in enumerate(applications) if t < a.end_s), len(applications) - 1)

    def pressure(t: float) -> float:
        a = applications[step_at(t)]
        up = min(1.0, max(0.0, (t - a.start_s) / ramp_s))
        down = min(1.0, max(0.0, (a.end_s - t) / ramp_s))
        return a.pressure_bar * min(up, down)

    operating_points = [
        OperatingPointRow(t, pressure(t), applications[step_at(t)].speed_rpm, 35.0 + 0.1 * t)
        for t in np.arange(0.0, duration, 0.05)
    ]
    statuses = [
        StatusRow(
            t,
            bool(t >= applications[-1].end_s),
            step_at(t),
            applications[step_at(t)].pressure_bar,
            applications[step_at(t)].speed_rpm,
        )
        for t in np.arange(0.0, duration, 0.25)
    ]
    write_bench_bag(
        path,
        audio,
        sample_rate_hz=fs,
        chunk_samples=round(0.05 * fs),
        operating_points=operating_points,
        statuses=statuses,
        t0_s=t0_s,
        run_id=run_id,
        matrix='synthetic',
        step_count=len(applications),
        first_sample_index=first_sample_index,
        extra_topics=extra_topics,
    )
