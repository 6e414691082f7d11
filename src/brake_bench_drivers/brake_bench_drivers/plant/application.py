"""One brake application on the simulated bench, at event level (fast) or with its DAQ signals."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from brake_bench_drivers.errors import DriverError
from brake_bench_drivers.plant.bench import SimulatedBench


@dataclass(frozen=True)
class ToneSummary:
    """A mode that became audible during the application (the plant's ground truth of a squeal event)."""

    mode_index: int
    label: str
    frequency_hz: float  # frequency at peak level [Hz]
    peak_spl_db: float  # fundamental SPL at the microphone [dB re 20 uPa]
    peak_vibration_ms2: float  # fundamental back-plate acceleration amplitude [m/s^2]
    onset_s: float  # plant time the tone first exceeded the audible threshold [s]
    end_s: float  # plant time it last exceeded it [s]


@dataclass(frozen=True)
class ApplicationResult:
    """Outcome of one brake application: operating point, ground-truth tones and (when rendered) the volts."""

    pressure_bar: float
    speed_rpm: float
    start_s: float  # plant time the pressure was applied [s]
    end_s: float  # plant time the release phase ended [s]
    disc_temperature_c: float  # true disc temperature when the pressure was applied [degC]
    squeal: bool  # any tone exceeded the audible threshold
    tones: tuple[ToneSummary, ...]
    sample_rate_hz: float
    audio_v: np.ndarray | None  # microphone volts from start_s to end_s (render=True)
    vibration_v: np.ndarray | None  # accelerometer volts from start_s to end_s (render=True)


def run_application(
    bench: SimulatedBench,
    pressure_bar: float,
    speed_rpm: float,
    hold_s: float = 5.0,
    *,
    render: bool = False,
    block_s: float = 0.05,
    release_s: float = 1.0,
    max_settle_s: float = 60.0,
) -> ApplicationResult:
    """Run one application like the thesis procedure: reach speed, apply and hold pressure, release.

    Event level (render=False) follows the same dynamics as signal level, so both give the same tones
    for the same seed and history.
    """
    if hold_s <= 0.0 or not np.isfinite(hold_s):
        msg = f'hold_s = {hold_s} must be a positive number of seconds'
        raise DriverError(msg)
    bench.set_setpoints(pressure_bar=0.0, speed_rpm=speed_rpm)
    settle_end = bench.time_s + max_settle_s
    while abs(bench.speed.speed_rpm - speed_rpm) > 0.5 and bench.time_s < settle_end:
        bench.step(block_s, render=False)
    start_s = bench.time_s
    temperature = bench.thermal.temperature_c
    bench.set_setpoints(pressure_bar=pressure_bar)
    audio: list[np.ndarray] = []
    vibration: list[np.ndarray] = []
    found: dict[int, dict[str, float]] = {}
    hold_end = start_s + hold_s
    release_end = hold_end + release_s
    released = False
    while bench.time_s < release_end - 0.5 / bench.sample_rate_hz:
        if not released and bench.time_s >= hold_end - 0.5 / bench.sample_rate_hz:
            bench.set_setpoints(pressure_bar=0.0)
            released = True
        dt = min(block_s, (hold_end if not released else release_end) - bench.time_s)
        block = bench.step(max(dt, 1.0 / bench.sample_rate_hz), render=render)
        if render:
            audio.append(block.audio_v)
            vibration.append(block.vibration_v)
        for tone in block.state.tones:
            if tone.spl_db < bench.config.squeal.audible_spl_db:
                continue
            entry = found.setdefault(tone.mode_index, {'onset': block.state.time_s, 'peak': -np.inf})
            entry['end'] = block.state.time_s
            if tone.spl_db > entry['peak']:
                entry.update(peak=tone.spl_db, frequency=tone.frequency_hz, vibration=tone.vibration_ms2)
    tones = tuple(
        sorted(
            (
                ToneSummary(k, bench.labels[k], e['frequency'], e['peak'], e['vibration'], e['onset'], e['end'])
                for k, e in found.items()
            ),
            key=lambda t: -t.peak_spl_db,
        )
    )
    return ApplicationResult(
        pressure_bar,
        speed_rpm,
        start_s,
        bench.time_s,
        temperature,
        bool(tones),
        tones,
        bench.sample_rate_hz,
        np.concatenate(audio) if render else None,
        np.concatenate(vibration) if render else None,
    )
