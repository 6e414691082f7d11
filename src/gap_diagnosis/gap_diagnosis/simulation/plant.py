"""Campaigns on the simulated bench plant (brake_bench_drivers.plant): its ground-truth tones, or its audio.

`plant` level: the tones the plant's truth makes, as events; `signal` level: the plant renders the
microphone in volts, calibrated to Pa, and the real squeal detector finds the events. Both give the
tables `brake-bench analyze` writes, so they enter the diagnosis by the measured path.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import yaml

from gap_diagnosis.comparison.matching import DEFAULT_TOLERANCE_REL
from gap_diagnosis.errors import GapError
from gap_diagnosis.inputs import MeasuredCampaign, RecordedStep, build_campaign
from gap_diagnosis.simulation.campaign import MatrixStep
from squeal_detector.offline.tables import EventRecord

if TYPE_CHECKING:
    from brake_bench_drivers.plant.truth import TruthModel


@dataclass(frozen=True)
class SignalPiece:
    """One simulated application's microphone signal in Pa: an independent piece of work for the detector."""

    pa: np.ndarray
    sample_rate_hz: float
    start_s: float


def detect_piece(piece: SignalPiece) -> list[Any]:
    """The squeal detector's events in one application's signal (a module-level task: it runs on batch workers)."""
    from squeal_detector.detector import detect_samples

    return list(
        detect_samples(piece.pa, piece.sample_rate_hz, channel='audio', unit='Pa', start_s=piece.start_s).events
    )


MapStream = Callable[[Callable[[SignalPiece], list[Any]], Iterable[SignalPiece]], list[list[Any]]]


def _in_order(task: Callable[[SignalPiece], list[Any]], items: Iterable[SignalPiece]) -> list[list[Any]]:
    return [task(item) for item in items]


def plant_campaign(
    steps: Sequence[MatrixStep],
    *,
    seed: int = 0,
    truth: TruthModel | None = None,
    level: str = 'plant',
    hold_s: float = 5.0,
    source: str = 'plant',
    map_stream: MapStream | None = None,
) -> MeasuredCampaign:
    """A campaign on the simulated bench plant: ground-truth tones (plant) or detector events (signal).

    Steps run in order on one plant (its disc heats and cools as on the bench); a step's
    disc_temperature_c is not imposed (the plant's thermal model decides). truth: a
    brake_bench_drivers TruthModel (default: the plant's configured truth, config/sim/truth.yaml).
    map_stream(task, pieces): where the detector runs on each application's signal, results in order
    (default: here, one after the other; `brake_bench.batch.Batch.map_stream` runs them on Dask workers).
    """
    from brake_bench_drivers.plant import SimulatedBench, run_application
    from squeal_detector.aweighting import a_weighting_db

    if level not in ('plant', 'signal'):
        msg = f"level = {level!r} is not 'plant' or 'signal'"
        raise ValueError(msg)
    bench = SimulatedBench(seed=seed, truth=truth)
    run_id = f'{source}-{seed}'
    runs: list[RecordedStep] = []
    events: list[EventRecord] = []

    def applications() -> Iterator[SignalPiece]:
        """Run the applications in order; the tones go to events (plant), the signals are yielded (signal)."""
        k = 0
        for step in steps:
            for _ in range(step.repeats):
                r = run_application(bench, step.pressure_bar, step.speed_rpm, hold_s, render=level == 'signal')
                t_meas = bench.read_disc_temperature_c()
                p_meas, v_meas = r.pressure_bar, r.speed_rpm
                runs.append(RecordedStep(source, run_id, k, r.start_s, r.end_s, p_meas, v_meas, t_meas))
                if level == 'plant':
                    for tone in r.tones:
                        dba = float(tone.peak_spl_db + a_weighting_db(tone.frequency_hz))
                        events.append(
                            EventRecord(
                                source,
                                'audio',
                                tone.onset_s,
                                tone.end_s,
                                tone.frequency_hz,
                                dba,
                                1,
                                run_id,
                                k,
                                tone.peak_spl_db,
                                float('nan'),
                                p_meas,
                                v_meas,
                                t_meas,
                            )
                        )
                else:
                    if r.audio_v is None:
                        msg = f'simulated application {k}: rendered without its microphone signal'
                        raise GapError(msg)
                    yield SignalPiece(
                        r.audio_v / bench.config.acoustics.microphone_v_per_pa, r.sample_rate_hz, r.start_s
                    )
                k += 1

    if level == 'plant':
        for _ in applications():  # the tones are the events: no signal to detect
            pass
        return build_campaign(runs, events, DEFAULT_TOLERANCE_REL)
    detected = (map_stream or _in_order)(detect_piece, applications())
    for run, found in zip(runs, detected, strict=True):
        for e in found:
            events.append(
                EventRecord(
                    source,
                    e.channel,
                    e.start_s,
                    e.end_s,
                    e.frequency_hz,
                    e.peak_spl_dba,
                    e.harmonic_order,
                    run_id,
                    run.step_index,
                    e.peak_spl_db,
                    e.prominence_db,
                    run.pressure_bar,
                    run.speed_rpm,
                    run.disc_temperature_c,
                )
            )
    return build_campaign(runs, events, DEFAULT_TOLERANCE_REL)


def cea_truth(effects: Mapping[str, float], truth_path: Path | None = None) -> TruthModel:
    """A plant truth from the CEA engine with these effects, the growth law taken from the truth file."""
    from brake_bench_drivers.plant.truth import CeaTruth, default_truth_path

    data = yaml.safe_load(Path(truth_path or default_truth_path()).read_text()) or {}
    section = data.get('cea_engine') or {}
    return CeaTruth(
        dict(effects),
        mu=float(section.get('mu', 0.4)),
        growth_scale=float(section.get('growth_scale', 1.0)),
        growth_offset_per_s=float(section.get('growth_offset_per_s', 0.0)),
        frequency_limit_hz=float(section.get('frequency_limit_hz', 10000.0)),
    )
