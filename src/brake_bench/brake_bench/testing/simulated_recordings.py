"""Simulated bench recordings for tests and benchmarks: rosbag2 bags as the recorder writes them.

Microphone audio, operating points and run status, with squeal tones drawn from a seed; written by the one
synthetic-recording writer (brake_bench.testing.recordings.write_bench_bag).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from brake_bench.testing.recordings import OperatingPointRow, StatusRow, write_bench_bag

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
    from squeal_detector.synthetic import Tone, synthesize

    apps = draw_applications(seed, duration_s, applications)
    tones = [
        Tone(a.squeal_hz, a.squeal_spl_db, a.start_s + 0.3 * (a.end_s - a.start_s), a.end_s - 0.1)
        for a in apps
        if a.squeal_hz > 0
    ]
    audio = synthesize(duration_s, sample_rate_hz, tones, noise_spl_db=45.0, seed=seed)

    def app_at(t: float) -> int:
        return min(int(t // (duration_s / applications)), applications - 1)

    def operating_point(t: float) -> OperatingPointRow:
        a = apps[app_at(t)]
        ramp = min(1.0, (t - a.start_s) / 0.5)
        return OperatingPointRow(t, a.pressure_bar * ramp, a.speed_rpm, 40.0 + t)

    def status(t: float) -> StatusRow:
        k = app_at(t)
        return StatusRow(t, False, k, apps[k].pressure_bar, apps[k].speed_rpm)

    write_bench_bag(
        path,
        audio,
        sample_rate_hz=sample_rate_hz,
        chunk_samples=CHUNK_SAMPLES,
        operating_points=[operating_point(t) for t in np.arange(0.0, duration_s, OPERATING_POINT_PERIOD_S)],
        statuses=[status(t) for t in np.arange(0.0, duration_s, STATUS_PERIOD_S)],
        t0_s=t0_s,
        run_id=f'run{seed}',
        matrix=matrix,
        step_count=applications,
    )
    return apps
