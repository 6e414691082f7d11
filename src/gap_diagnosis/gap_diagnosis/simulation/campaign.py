"""Event-level simulation of a test campaign: what the bench's analysis tables would hold.

Truth = the model with the injected effects at their strengths, asked at each brake application's
true operating point (setpoint plus actuator scatter; disc temperature from a heating/cooling model).
Each unstable truth mode is heard with a probability rising with its growth rate, at a level tied to
the growth rate, its frequency blurred by drift and STFT resolution; strong tones bring a harmonic;
now and then a spurious tone is detected; tones outside the detector band (SAE J2521) are not reported.
Pad production scatter (when the model has a `pad_scatter` effect) is drawn anew for each pad set, about
the injected pad offset (0 when pad_scatter is not injected). Sensors report the operating point with
their noise.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bench_config.errors import BenchError
from bench_config.files import read_text
from cea_predictor.conditions import OperatingConditions
from gap_diagnosis.comparison.matching import DEFAULT_TOLERANCE_REL
from gap_diagnosis.errors import GapError
from gap_diagnosis.inputs import MeasuredCampaign, RecordedStep, build_campaign
from gap_diagnosis.prediction import J2521_BAND_HZ, EffectInfo, SolveFn
from squeal_detector.offline.tables import EventRecord

PAD_SCATTER = 'pad_scatter'


@dataclass(frozen=True)
class MatrixStep:
    """One brake application of a test matrix (temperature None: as the thermal model leaves the disc)."""

    pressure_bar: float
    speed_rpm: float
    disc_temperature_c: float | None = None
    repeats: int = 1
    label: str = ''


@dataclass(frozen=True)
class BenchModel:
    """Scatter, noise and detection of the simulated bench at event level (units in the names)."""

    pressure_sd_bar: float = 0.05  # held pressure about its setpoint
    speed_sd_rpm: float = 0.5
    temperature_conditioning_sd_c: float = 2.0  # how closely the disc is brought to a matrix temperature
    temperature_sensor_sd_c: float = 1.5  # IR thermometer accuracy (thesis 5.2.1)
    room_c: float = 22.0
    heating_c_per_bar_rpm_s: float = 0.0011  # disc temperature rise per (bar x rpm x s) of braking
    cooling_time_constant_s: float = 300.0
    pause_s: float = 30.0  # between brake applications
    cool_below_c: float = 60.0  # Fig. 5.1: wait below this before the next application
    hold_s: float = 10.0
    frequency_sd_hz: float = 8.0  # tone drift within a step and STFT bin (20 kHz, 4096 pts: 4.9 Hz)
    growth_scale: float = 1.0  # growth = growth_scale * real part - growth_offset_per_s (plant's law)
    growth_offset_per_s: float = 0.0
    growth_ref_per_s: float = 5.0  # a mode growing at this rate is heard with probability 1 - 1/e
    level_ref_dba: float = 85.0  # level of a tone growing at growth_ref_per_s
    level_db_per_decade: float = 12.0  # limit-cycle level rises with growth rate
    level_sd_db: float = 2.0
    radiation_by_disc_participation: bool = False  # level + 20 log10(dp / reference_dp): the disc radiates
    reference_disc_participation: float = 0.7
    detection_floor_dba: float = 65.0  # tones quieter than this are not detected
    level_range_dba: tuple[float, float] = (62.0, 115.0)
    harmonic_above_dba: float = 88.0  # tones louder than this show their 2nd harmonic
    harmonic_max_hz: float = 10000.0  # analysis band
    squeal_band_hz: tuple[float, float] = J2521_BAND_HZ  # the detector reports no squeal outside (SAE J2521)
    spurious_per_run: float = 0.02  # rate of a detected tone nothing physical made
    runs_per_pad_set: int = 25  # a new pad set (new production scatter draw) after so many runs
    pad_scatter_sd_fraction: float = 0.25  # pad scatter draw: sd as a fraction of the effect's half range
    recorded_pressure_offset_bar: float = 0.0  # measurement chain: recorded - true pressure
    recorded_temperature_offset_c: float = 0.0  # recorded - true disc temperature
    recorded_speed_gain: float = 1.0  # recorded / true speed


def truth_from_file(path: Path, bench: BenchModel) -> tuple[dict[str, float], BenchModel, float]:
    """The simulated bench's truth (config/sim/truth.yaml, its cea_engine section) as event-level settings.

    Returns the truth effects, the bench model with the plant's growth law, radiation by disc participation
    (unless `radiation_by_disc_participation: false`; `reference_disc_participation` sets how much disc a mode
    needs to radiate at its growth law's level) and the measurement chain's errors (`recorded_pressure_offset_bar`,
    `recorded_temperature_offset_c`, `recorded_speed_gain`: recorded against true), and the friction coefficient.
    """
    import dataclasses

    import yaml

    try:
        data = yaml.safe_load(read_text(Path(path), 'truth file'))
    except (BenchError, yaml.YAMLError) as exc:
        msg = f'cannot read truth file {str(path)!r}: {exc}'
        raise GapError(msg) from exc
    section = data.get('cea_engine') if isinstance(data, dict) else None
    if not isinstance(section, dict):
        msg = f'truth file {str(path)!r} has no cea_engine section'
        raise GapError(msg)
    effects = {str(k): float(v) for k, v in (section.get('effects') or {}).items()}
    bench = dataclasses.replace(
        bench,
        growth_scale=float(section.get('growth_scale', 1.0)),
        growth_offset_per_s=float(section.get('growth_offset_per_s', 0.0)),
        radiation_by_disc_participation=bool(section.get('radiation_by_disc_participation', True)),
        reference_disc_participation=float(section.get('reference_disc_participation', 0.7)),
        recorded_pressure_offset_bar=float(section.get('recorded_pressure_offset_bar', 0.0)),
        recorded_temperature_offset_c=float(section.get('recorded_temperature_offset_c', 0.0)),
        recorded_speed_gain=float(section.get('recorded_speed_gain', 1.0)),
    )
    return effects, bench, float(section.get('mu', 0.4))


def load_matrix(path: Path) -> list[MatrixStep]:
    """A test matrix file (config/matrices format) as event-level steps: each cell once, with its repeats.

    Checked and expanded by the bench's one matrix parser (`bench_config.matrix.parse_matrix`: the same fields,
    grids, repeats and bounds as the bench controller runs); the name defaults to the file's stem, and ramp
    steps are not event-level data.
    """
    import yaml

    from bench_config.matrix import parse_matrix

    path = Path(path)
    try:
        data = yaml.safe_load(read_text(path, 'matrix file'))
    except (BenchError, yaml.YAMLError) as exc:
        msg = f'cannot read matrix {str(path)!r}: {exc}'
        raise GapError(msg) from exc
    if not isinstance(data, dict):
        msg = f'matrix {str(path)!r} is not a mapping'
        raise GapError(msg)
    try:
        matrix = parse_matrix({'name': path.stem, **data}, source=str(path))
    except BenchError as exc:
        raise GapError(str(exc)) from exc
    steps: list[MatrixStep] = []
    for s in matrix.steps:
        if s.ramp is not None:
            msg = f'matrix file {path}: {s.field("ramp")} is a pressure ramp; event-level campaigns need held steps'
            raise GapError(msg)
        if s.repeat > 0 and steps:
            steps[-1] = dataclasses.replace(steps[-1], repeats=steps[-1].repeats + 1)
        else:
            steps.append(MatrixStep(s.pressure_bar, s.speed_rpm, s.disc_temperature_c, 1, s.label))
    return steps


def grid_steps(
    pressures_bar: Sequence[float],
    speeds_rpm: Sequence[float],
    temperatures_c: Sequence[float | None] = (None,),
    repeats: int = 1,
) -> list[MatrixStep]:
    """A full-factorial matrix, temperature outermost, speed decreasing within each pressure."""
    return [
        MatrixStep(float(p), float(v), t, repeats)
        for t in temperatures_c
        for p in pressures_bar
        for v in sorted(speeds_rpm, reverse=True)
    ]


def _draw_pad_scatter(info: EffectInfo, centre: float, bench: BenchModel, rng: np.random.Generator) -> float:
    sd = bench.pad_scatter_sd_fraction * 0.5 * (info.high - info.low)
    return float(np.clip(rng.normal(centre, sd), info.low, info.high))


def simulate_campaign(
    steps: Sequence[MatrixStep],
    truth: Mapping[str, float],
    solve: SolveFn,
    effects: Mapping[str, EffectInfo],
    bench: BenchModel | None = None,
    seed: int = 0,
    source: str = 'sim',
    mu: float = 0.4,
) -> MeasuredCampaign:
    """Simulate the events and runs tables of a campaign whose truth is the model plus `truth` effects."""
    bench = bench or BenchModel()
    unknown = [n for n in truth if n not in effects]
    if unknown:
        msg = f'injected effect(s) {unknown} unknown; known: {sorted(effects)}'
        raise GapError(msg)
    for name, value in truth.items():
        info = effects[name]
        if not info.low <= value <= info.high:
            msg = f'effect {name} = {value} {info.unit} is outside its range [{info.low}, {info.high}]'
            raise GapError(msg)
    rng = np.random.default_rng(seed)
    scatter_info = effects.get(PAD_SCATTER)
    scatter = scatter_info is not None
    scatter_centre = truth.get(PAD_SCATTER, scatter_info.default if scatter_info is not None else 0.0)
    runs: list[RecordedStep] = []
    events: list[EventRecord] = []
    t_disc = bench.room_c + 10.0
    clock = 0.0
    k = 0
    pad_value = 0.0
    run_id = f'{source}-{seed}'
    for step in steps:
        for _ in range(step.repeats):
            if scatter_info is not None and k % bench.runs_per_pad_set == 0:
                pad_value = _draw_pad_scatter(scatter_info, scatter_centre, bench, rng)
            # disc temperature at the start: conditioned to the matrix value, else cooled from the last run
            if step.disc_temperature_c is not None:
                t_disc = step.disc_temperature_c + rng.normal(0, bench.temperature_conditioning_sd_c)
            elif t_disc > bench.cool_below_c:
                wait = bench.cooling_time_constant_s * math.log(
                    (t_disc - bench.room_c) / (bench.cool_below_c - bench.room_c)
                )
                clock += wait
                t_disc = bench.cool_below_c
            p_true = max(0.3, step.pressure_bar + rng.normal(0, bench.pressure_sd_bar))
            v_true = max(1.0, step.speed_rpm + rng.normal(0, bench.speed_sd_rpm))
            rise = bench.heating_c_per_bar_rpm_s * p_true * v_true * bench.hold_s
            t_mean = t_disc + rise / 2
            eff = dict(truth)
            if scatter:
                eff[PAD_SCATTER] = pad_value
            pred = solve(
                OperatingConditions(pressure_bar=p_true, speed_rpm=v_true, disc_temperature_c=t_mean, mu=mu), eff
            )
            start, end = clock, clock + bench.hold_s
            p_meas = p_true + rng.normal(0, 0.01) + bench.recorded_pressure_offset_bar
            v_meas = bench.recorded_speed_gain * (v_true + rng.normal(0, 0.1))
            t_meas = t_mean + rng.normal(0, bench.temperature_sensor_sd_c) + bench.recorded_temperature_offset_c
            step_events = _events(pred.frequency_hz, pred.real_part_per_s, pred.disc_participation, bench, rng)
            if rng.random() < bench.spurious_per_run:
                f_spur = float(rng.uniform(1000, 9000))
                step_events.append((f_spur, float(rng.uniform(65, 75)), 1, f_spur))
            lo, hi = bench.squeal_band_hz
            for f, lv, order, fundamental in step_events:
                t0 = start + float(rng.uniform(0, 0.5 * bench.hold_s))
                t1 = min(end, t0 + float(rng.uniform(0.5, 0.5 * bench.hold_s)))
                if not lo <= fundamental <= hi:
                    continue  # the detector reports no squeal outside its band (draws kept: same seeds)
                events.append(
                    EventRecord(
                        source, 'audio', t0, t1, f, lv, order, run_id, k, lv + 3.0, lv - 55.0, p_meas, v_meas, t_meas
                    )
                )
            runs.append(
                RecordedStep(source, run_id, k, start, end, round(p_meas, 3), round(v_meas, 2), round(t_meas, 2), mu)
            )
            t_disc += rise
            clock = end + bench.pause_s
            t_disc = bench.room_c + (t_disc - bench.room_c) * math.exp(-bench.pause_s / bench.cooling_time_constant_s)
            k += 1
    campaign = build_campaign(runs, events, DEFAULT_TOLERANCE_REL)
    campaign.band_hz = bench.squeal_band_hz
    return campaign


def detection_probability(real_part_per_s: np.ndarray, bench: BenchModel) -> np.ndarray:
    """Probability that an unstable mode growing at this rate is detected as a squeal tone."""
    sigma = np.maximum(np.asarray(real_part_per_s, dtype=float), 0.0)
    return 1.0 - np.exp(-sigma / bench.growth_ref_per_s)


def tone_level_dba(real_part_per_s: np.ndarray, bench: BenchModel) -> np.ndarray:
    """Limit-cycle level of a tone from its growth rate (before scatter)."""
    sigma = np.maximum(np.asarray(real_part_per_s, dtype=float), 1e-6)
    return bench.level_ref_dba + bench.level_db_per_decade * np.log10(sigma / bench.growth_ref_per_s)


def _events(
    freq: np.ndarray, sigma: np.ndarray, disc: np.ndarray | None, bench: BenchModel, rng: np.random.Generator
) -> list[tuple[float, float, int, float]]:
    """Heard tones (frequency, level, harmonic order, frequency of its fundamental)."""
    out: list[tuple[float, float, int, float]] = []
    if freq.size == 0:
        return out
    sigma = bench.growth_scale * np.asarray(sigma, dtype=float) - bench.growth_offset_per_s
    heard = rng.random(freq.size) < detection_probability(sigma, bench)
    levels = tone_level_dba(sigma, bench) + rng.normal(0, bench.level_sd_db, freq.size)
    if bench.radiation_by_disc_participation and disc is not None:
        levels = levels + 20.0 * np.log10(np.maximum(disc, 1e-3) / bench.reference_disc_participation)
    heard &= levels >= bench.detection_floor_dba
    levels = np.clip(levels, *bench.level_range_dba)
    drift = rng.normal(0, bench.frequency_sd_hz, freq.size)
    for f, lv, h, d in zip(freq, levels, heard, drift, strict=True):
        if not h:
            continue
        f_heard = float(f + d)
        out.append((f_heard, float(lv), 1, f_heard))
        if lv > bench.harmonic_above_dba and 2 * f_heard < bench.harmonic_max_hz:
            out.append((2 * f_heard, float(lv - 12.0), 2, f_heard))
    return out
