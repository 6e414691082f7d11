"""Small bench recordings written for tests: real rosbag2 (MCAP) bags of SignalChunk, OperatingPoint, BenchStatus."""

from __future__ import annotations

import array
from collections.abc import Sequence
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


def _stamp(msg: Any, t: float) -> None:
    msg.header.stamp.sec = int(t)
    msg.header.stamp.nanosec = round((t - int(t)) * 1e9)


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
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String

    from brake_bench.bag import BagWriter
    from brake_bench_msgs.msg import BenchStatus, OperatingPoint, SignalChunk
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

    with BagWriter(path) as bag:
        bag.add_topic('/bench/audio', 'brake_bench_msgs/msg/SignalChunk')
        bag.add_topic('/bench/operating_point', 'brake_bench_msgs/msg/OperatingPoint')
        bag.add_topic('/bench/status', 'brake_bench_msgs/msg/BenchStatus')
        records = []
        for topic in extra_topics:
            bag.add_topic(topic, 'std_msgs/msg/String')
            records.append((t0_s, topic, String(data='extra')))
        n = round(0.05 * fs)
        for i in range(0, len(audio), n):
            t = t0_s + i / fs
            msg = SignalChunk(
                channel='audio', unit='Pa', sample_rate_hz=fs, first_sample_index=first_sample_index + i, full_scale=0.0
            )
            _stamp(msg, t)
            msg.data = array.array('f', audio[i : i + n].astype(np.float32).tobytes())
            records.append((t + n / fs, '/bench/audio', msg))
        for t in np.arange(0.0, duration, 0.05):
            a = applications[step_at(t)]
            op = OperatingPoint(pressure_bar=pressure(t), speed_rpm=a.speed_rpm, disc_temperature_c=35.0 + 0.1 * t)
            _stamp(op, t0_s + t)
            records.append((t0_s + t, '/bench/operating_point', op))
        for t in np.arange(0.0, duration, 0.25):
            k = step_at(t)
            done = t >= applications[-1].end_s
            st = BenchStatus(
                state=BenchStatus.STATE_DONE if done else BenchStatus.STATE_HOLDING,
                state_name='DONE' if done else 'HOLDING',
                matrix_name='synthetic',
                run_id=run_id,
                step_index=k,
                step_count=len(applications),
                pressure_setpoint_bar=applications[k].pressure_bar,
                speed_setpoint_rpm=applications[k].speed_rpm,
            )
            _stamp(st, t0_s + t)
            records.append((t0_s + t, '/bench/status', st))
        for t, topic, msg in sorted(records, key=lambda r: r[0]):
            bag.write(topic, round(t * 1e9), serialize_message(msg))
