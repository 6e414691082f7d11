"""A simulated campaign at one of three levels, from a test matrix and a truth: what `sim campaign` writes.

`event`: the event-level simulator over the CEA engine (fastest); `plant`: the simulated bench plant's
ground-truth tones; `signal`: the plant's audio through the real squeal detector. The truth is the named
effects, or a truth file (config/sim/truth.yaml) whose cea_engine section overrides them at event level.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

from gap_diagnosis.errors import GapError
from gap_diagnosis.inputs import MeasuredCampaign
from gap_diagnosis.simulation.campaign import BenchModel, MatrixStep, simulate_campaign, truth_from_file

if TYPE_CHECKING:
    from gap_diagnosis.simulation.plant import MapStream

LEVELS = ('event', 'plant', 'signal')


@dataclass
class SimulatedCampaign:
    """A simulated campaign and the truth that made it (for scoring only: the diagnosis never sees it)."""

    campaign: MeasuredCampaign
    truth_effects: dict[str, float]
    mu: float


def with_repeats(steps: Sequence[MatrixStep], repeats: int | None) -> list[MatrixStep]:
    """The matrix's steps, each repeated `repeats` times instead of its own count (None: as written)."""
    return list(steps) if repeats is None else [replace(s, repeats=repeats) for s in steps]


def simulate_at_level(
    steps: Sequence[MatrixStep],
    level: str,
    effects: Mapping[str, float],
    *,
    truth_file: Path | None = None,
    seed: int = 0,
    hold_s: float = 5.0,
    model: Path | None = None,
    map_stream: MapStream | None = None,
) -> SimulatedCampaign:
    """Simulate the matrix at `level` with the truth effects (or the truth file's); a BenchError names bad input.

    `model`: the brake model file of the event-level engine (default: the thesis brake). `map_stream`: where the
    signal level's detector runs on each application (see `plant_campaign`; default: here, in order).
    """
    from gap_diagnosis.prediction import engine_solver

    if level not in LEVELS:
        msg = f'level = {level!r} is not one of {LEVELS}'
        raise GapError(msg)
    truth = dict(effects)
    if level == 'event':
        solve, infos = engine_solver(model)
        bench, mu = BenchModel(), 0.4
        if truth_file is not None:
            truth, bench, mu = truth_from_file(truth_file, bench)
        return SimulatedCampaign(simulate_campaign(steps, truth, solve, infos, bench, seed=seed, mu=mu), truth, mu)
    from gap_diagnosis.simulation.plant import cea_truth, plant_campaign

    if truth:
        from cea_predictor.effects import check_effects

        check_effects(truth)
    plant_truth = cea_truth(truth, truth_file) if truth else None
    if plant_truth is None and truth_file is not None:
        from brake_bench_drivers.plant.truth import load_truth

        plant_truth = load_truth(truth_file)
    campaign = plant_campaign(steps, seed=seed, truth=plant_truth, level=level, hold_s=hold_s, map_stream=map_stream)
    return SimulatedCampaign(campaign, truth, 0.4)
