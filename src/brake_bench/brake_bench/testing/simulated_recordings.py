"""Simulated bench recordings for tests and benchmarks: rosbag2 bags as the recorder writes them.

Microphone audio, operating points and run status, with squeal tones drawn from a seed.
"""

from __future__ import annotations

import array
from dataclasses import dataclass
from pathlib import Path

import numpy as np

CHUNK_SAMPLES = 1000
OPERATING_POINT_PERIOD_S = 0.05
STATUS_PERIOD_S = 0.25


@dataclass(frozen=True)
class SimulatedApplication:
    """One brake application of a simulated recording: span, operating point and its squeal (0 Hz: silent)."""

    start_s: float
    end_s: float
    pressure_bar: float
    speed_rpm: float
    squeal_hz: float
    squeal_spl_db: float


def draw_applications(seed: int, duration_s: float, count: int) -> list[SimulatedApplication]:
    """Draw `count` applications filling duration_s; about two in three squeal, at 2-8 kHz and 75-90 dB."""
    rng = np.random.default_rng(seed)
    span = duration_s / count
    apps = []
    for k in range(count):
        squeals = rng.uniform() < 0.65
        apps.append(
            SimulatedApplication(
                k * span,
                (k + 1) * span,
                float(rng.uniform(2.0, 5.0)),
                float(rng.choice([30.0, 45.0, 80.0, 120.0])),
                float(rng.uniform(2000.0, 8000.0)) if squeals else 0.0,
                float(rng.uniform(75.0, 90.0)),
            )
        )
    return apps


def write_simulated_recording(
    path: Path,
    seed: int,
    duration_s: float = 9.0,
    applications: int = 3,
    sample_rate_hz: float = 20000.0,
    t0_s: float = 500.0,
    matrix: str = 'sim',
) -> list[SimulatedApplication]:
    """Write a bag at `path` (a folder): /bench/audio in Pa, /bench/operating_point, /bench/status per step."""
    from rclpy.serialization import serialize_message

    from brake_bench.bag import BagWriter
    from brake_bench_msgs.msg import BenchStatus, OperatingPoint, SignalChunk
    from squeal_detector.synthetic import Tone, synthesize

    apps = draw_applications(seed, duration_s, applications)
    tones = [
        Tone(a.squeal_hz, a.squeal_spl_db, a.start_s + 0.3 * (a.end_s - a.start_s), a.end_s - 0.1)
        for a in apps
        if a.squeal_hz > 0
    ]
    audio = synthesize(duration_s, sample_rate_hz, tones, noise_spl_db=45.0, seed=seed)

    def stamp(msg: object, t: float) -> None:
        msg.header.stamp.sec = int(t)  # type: ignore[attr-defined]
        msg.header.stamp.nanosec = round((t - int(t)) * 1e9)  # type: ignore[attr-defined]

    def app_at(t: float) -> int:
        return min(int(t // (duration_s / applications)), applications - 1)

    records: list[tuple[float, str, object]] = []
    for i in range(0, len(audio), CHUNK_SAMPLES):
        t = t0_s + i / sample_rate_hz
        chunk = SignalChunk(
            channel='audio', unit='Pa', sample_rate_hz=sample_rate_hz, first_sample_index=i, full_scale=0.0
        )
        stamp(chunk, t)
        chunk.data = array.array('f', audio[i : i + CHUNK_SAMPLES].astype(np.float32).tobytes())
        records.append((t + CHUNK_SAMPLES / sample_rate_hz, '/bench/audio', chunk))
    for t in np.arange(0.0, duration_s, OPERATING_POINT_PERIOD_S):
        a = apps[app_at(t)]
        ramp = min(1.0, (t - a.start_s) / 0.5)
        op = OperatingPoint(pressure_bar=a.pressure_bar * ramp, speed_rpm=a.speed_rpm, disc_temperature_c=40.0 + t)
        stamp(op, t0_s + t)
        records.append((t0_s + t, '/bench/operating_point', op))
    for t in np.arange(0.0, duration_s, STATUS_PERIOD_S):
        k = app_at(t)
        st = BenchStatus(
            state=BenchStatus.STATE_HOLDING,
            state_name='HOLDING',
            matrix_name=matrix,
            run_id=f'run{seed}',
            step_index=k,
            step_count=applications,
            pressure_setpoint_bar=apps[k].pressure_bar,
            speed_setpoint_rpm=apps[k].speed_rpm,
        )
        stamp(st, t0_s + t)
        records.append((t0_s + t, '/bench/status', st))
    with BagWriter(path) as bag:
        bag.add_topic('/bench/audio', 'brake_bench_msgs/msg/SignalChunk')
        bag.add_topic('/bench/operating_point', 'brake_bench_msgs/msg/OperatingPoint')
        bag.add_topic('/bench/status', 'brake_bench_msgs/msg/BenchStatus')
        for t, topic, msg in sorted(records, key=lambda r: r[0]):
            bag.write(topic, round(t * 1e9), serialize_message(msg))
    return apps
