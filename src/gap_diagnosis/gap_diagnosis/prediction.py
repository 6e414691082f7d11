"""The simulation side of the gap: operating points, predictions, and a cached solver over the CEA engine.

The diagnosis never imports the engine directly: it takes a `SolveFn` (dependency injection), so that
the method can be tested on a tiny analytic model and run on the real engine (`engine_solver`).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from cea_predictor.conditions import OperatingConditions
from gap_diagnosis.comparison.matching import DEFAULT_TOLERANCE_REL
from gap_diagnosis.errors import GapError

if TYPE_CHECKING:
    from cea_predictor.model import BrakeModel


@dataclass(frozen=True)
class UnstableModes:
    """The unstable modes a model predicts at one operating point, sorted by frequency."""

    frequency_hz: np.ndarray
    real_part_per_s: np.ndarray
    labels: tuple[str, ...]
    disc_participation: np.ndarray | None = None  # disc share of each mode's kinetic energy [0..1]

    @property
    def n(self) -> int:
        """Number of unstable modes."""
        return int(self.frequency_hz.size)


@dataclass(frozen=True)
class EffectInfo:
    """An effect model's physical parameter and range, as the diagnosis uses it."""

    name: str
    parameter: str
    unit: str
    low: float
    high: float
    default: float
    description: str = ''
    candidate: bool = True
    kind: str = 'physics'  # physics (a CEA effect), observation or measurement (`chain`)

    def grid(self, n: int) -> np.ndarray:
        """Parameter values to fit over: n values spanning [low, high] (geometric when the range spans decades)."""
        if n < 2:
            msg = f'grid size n={n} must be at least 2'
            raise GapError(msg)
        if self.low > 0 and self.high / self.low > 20:
            return np.geomspace(self.low, self.high, n)
        return np.linspace(self.low, self.high, n)


SolveFn = Callable[[OperatingConditions, Mapping[str, float]], UnstableModes]
"""A model: operating point and effects {name: parameter value} -> unstable modes. Empty effects = baseline."""

SolveMany = Callable[[SolveFn, list[tuple[OperatingConditions, dict[str, float]]]], list[UnstableModes | None]]
"""Solve a list of (point, physics effects) with a model, in order; None where the model refused the point."""


@dataclass(frozen=True)
class _Plan:
    """One request to the cached solver: its cache key, and the engine solve (key, true point, physics) behind it."""

    key: Hashable
    solve_key: Hashable
    point: OperatingConditions
    physics: dict[str, float]
    chain: dict[str, float]


@dataclass
class CachedSolver:
    """Memoise a `SolveFn` on operating points rounded to the bench's measurement resolution.

    Rounding (0.1 bar, 1 rpm, 1 degC by default) lies within the sensors' accuracy (IR thermometer
    +-1.5 degC) and the bench's pressure scatter, shifts the modes by a few hertz at most, and lets a
    campaign's repeated steps (and the trials of a validation) share one solve. Below that, a model with a
    `key` (`EngineSolve.key`: what its matrices depend on) is solved once per key: the engine's matrices hold no
    speed without a gyroscopic term, so the runs of a cell at every speed share one solve.
    """

    solve: SolveFn
    pressure_step_bar: float = 0.1
    speed_step_rpm: float = 1.0
    temperature_step_c: float = 1.0
    min_disc_participation: float = 0.0  # modes with less disc share are not predicted squeal (0: all)
    solve_many: SolveMany | None = None  # solves a list of points at once (`prefetch`), e.g. on Dask workers
    calls: int = 0
    _cache: dict[Hashable, UnstableModes] = field(default_factory=dict, repr=False)
    _rounded: dict[OperatingConditions, OperatingConditions] = field(default_factory=dict, repr=False)

    def rounded(self, point: OperatingConditions) -> OperatingConditions:
        """The point at which the cache solves for `point`."""
        hit = self._rounded.get(point)
        if hit is None:
            hit = self._rounded[point] = OperatingConditions(
                pressure_bar=_round(point.pressure_bar, self.pressure_step_bar),
                speed_rpm=_round(point.speed_rpm, self.speed_step_rpm),
                disc_temperature_c=_round(point.disc_temperature_c, self.temperature_step_c),
                mu=point.mu,
                pad_set=point.pad_set,
                slot=point.slot,
            )
        return hit

    def __call__(self, point: OperatingConditions, effects: Mapping[str, float] | None = None) -> UnstableModes:
        """Solve at the rounded point with the given effects (cached).

        Observation and measurement parameters (`chain`) are not the engine's: the point is moved to the true
        one the measurement parameters imply, the engine solved there with the physics effects alone (one
        solve shared by every observation value), and the modes the bench cannot hear dropped.
        """
        from gap_diagnosis.chain import heard  # chain imports this module

        key = self._key(point, effects)
        hit = self._cache.get(key)
        if hit is None:
            plan = self._plan(point, effects, key)
            raw = self._cache.get(plan.solve_key)
            if raw is None:
                self.calls += 1
                raw = self._filtered(self.solve(plan.point, plan.physics))
                self._cache[plan.solve_key] = raw
            hit = heard(raw, plan.chain) if plan.chain else raw
            self._cache[plan.key] = hit
        return hit

    def prefetch(self, points: Sequence[OperatingConditions], models: Iterable[Mapping[str, float]]) -> int:
        """Solve what every point asks of every model and the cache lacks, all at once through `solve_many`.

        A fit asks for every run at every grid value: handed over together, the distinct solves run on the
        batch's workers while this process waits, instead of one by one between its matching. Without
        `solve_many` nothing is done (each call solves as it comes). Returns the number of solves made.
        """
        if self.solve_many is None:
            return 0
        todo: dict[Hashable, tuple[OperatingConditions, dict[str, float]]] = {}
        for effects, point in itertools.product(models, points):
            key = self._key(point, effects)
            if key in self._cache:
                continue
            plan = self._plan(point, effects, key)
            if plan.solve_key not in self._cache:
                todo.setdefault(plan.solve_key, (plan.point, plan.physics))
        if not todo:
            return 0
        solved = self.solve_many(self.solve, list(todo.values()))
        made = 0
        for key, modes in zip(todo, solved, strict=True):
            if modes is not None:  # a point the model refuses raises again when it is asked for, as before
                self._cache[key] = self._filtered(modes)
                made += 1
        self.calls += made
        return made

    def _key(self, point: OperatingConditions, effects: Mapping[str, float] | None) -> Hashable:
        """The cache key of a request: the rounded point and the effects."""
        return (self.rounded(point), tuple(sorted((effects or {}).items())))

    def _plan(self, point: OperatingConditions, effects: Mapping[str, float] | None, key: Hashable) -> _Plan:
        """The engine solve behind a request (its key, true point, physics effects) and the request's chain."""
        from gap_diagnosis.chain import split_effects, true_point  # chain imports this module

        phys, chain = split_effects(effects or {})
        solve_point = true_point(self.rounded(point), chain)
        return _Plan(key, self._solve_key(solve_point, phys), solve_point, phys, chain)

    def _solve_key(self, point: OperatingConditions, effects: dict[str, float]) -> Hashable:
        """The raw solve's cache key: the model's own (`EngineSolve.key`) when it has one, else point and effects."""
        key = getattr(self.solve, 'key', None)
        if key is None:
            return (point, tuple(sorted(effects.items())))
        return ('key', key(point, effects))

    def _filtered(self, hit: UnstableModes) -> UnstableModes:
        if self.min_disc_participation > 0 and hit.disc_participation is not None:
            keep = hit.disc_participation >= self.min_disc_participation
            hit = UnstableModes(
                hit.frequency_hz[keep],
                hit.real_part_per_s[keep],
                tuple(lb for lb, k in zip(hit.labels, keep, strict=True) if k),
                hit.disc_participation[keep],
            )
        return hit

    def __len__(self) -> int:
        return len(self._cache)

    def __bool__(self) -> bool:
        """A solver with an empty cache is still a solver (`solver or CachedSolver(...)` keeps the one given)."""
        return True


J2521_BAND_HZ = (1250.0, 16000.0)
"""SAE J2521's squeal band [Hz]: the detector reports no squeal outside it (squeal_detector's default)."""


def checked_band(band_hz: tuple[float, float]) -> tuple[float, float]:
    """(low, high) as floats; a GapError naming band_hz unless 0 <= low < high, both finite."""
    lo, hi = (float(x) for x in band_hz)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
        msg = f'band_hz = {band_hz!r} must be (low, high) in Hz with 0 <= low < high'
        raise GapError(msg)
    return lo, hi


def split_band(pred: UnstableModes, band_hz: tuple[float, float]) -> tuple[UnstableModes, UnstableModes]:
    """The unstable modes inside the detector's band (what it can report) and those outside it."""
    inside = (pred.frequency_hz >= band_hz[0]) & (pred.frequency_hz <= band_hz[1])
    return _keep(pred, inside), _keep(pred, ~inside)


def group_resolved(pred: UnstableModes, tolerance_rel: float) -> UnstableModes:
    """Modes closer than the detector resolves merged as measured tones are (`inputs.merge_tones`).

    Sorted by frequency, a mode within `tolerance_rel`/2 of the previous one joins its group; a group is one
    predicted tone at the median frequency, with the label, growth rate and disc participation of its most
    unstable mode (the one whose limit cycle the microphone hears). Without it a perfect model of the clip
    triplet (4322 / 4357 / 4362 Hz, heard as one tone) counts two false alarms per run.
    """
    if pred.n < 2:
        return pred
    f = pred.frequency_hz
    step = np.diff(f)
    apart = step > 0.5 * tolerance_rel * f[1:]
    if apart.all():
        return pred
    ascending = bool((step >= 0).all())  # the engine's order: a group's median is its middle
    bounds = [0, *(np.flatnonzero(apart) + 1).tolist(), pred.n]
    freq, sigma, labels, disc = [], [], [], []
    for a, b in itertools.pairwise(bounds):
        top = a + int(np.argmax(pred.real_part_per_s[a:b])) if b - a > 1 else a
        freq.append(_middle(f, a, b) if ascending else float(np.median(f[a:b])))
        sigma.append(float(pred.real_part_per_s[top]))
        labels.append(pred.labels[top])
        if pred.disc_participation is not None:
            disc.append(float(pred.disc_participation[top]))
    return UnstableModes(
        np.array(freq), np.array(sigma), tuple(labels), None if pred.disc_participation is None else np.array(disc)
    )


def _middle(ascending: np.ndarray, a: int, b: int) -> float:
    """np.median of the sorted slice [a, b), bit for bit: its middle value, or the mean of its two middle ones."""
    m = a + (b - a) // 2
    return float(ascending[m]) if (b - a) % 2 else float((ascending[m - 1] + ascending[m]) / 2.0)


def _keep(pred: UnstableModes, keep: np.ndarray) -> UnstableModes:
    if keep.all():
        return pred
    return UnstableModes(
        pred.frequency_hz[keep],
        pred.real_part_per_s[keep],
        tuple(lb for lb, k in zip(pred.labels, keep, strict=True) if k),
        None if pred.disc_participation is None else pred.disc_participation[keep],
    )


@dataclass
class InBand:
    """A cached solver seen through the detector's band: only modes it could report are predicted squeal.

    A mode below SAE J2521's 1.25 kHz (the engine's 881 Hz clip mode) can never be heard by the squeal
    detector, so counting it as a false alarm charges the model for what the bench cannot measure; those
    modes are kept apart (`outside`) and reported separately. Inside the band, modes closer than the
    detector resolves (`tolerance_rel`/2, as measured tones are merged) are one predicted tone
    (`group_resolved`).
    """

    solver: CachedSolver
    band_hz: tuple[float, float] = J2521_BAND_HZ
    tolerance_rel: float = DEFAULT_TOLERANCE_REL
    _cache: dict[tuple, tuple[UnstableModes, UnstableModes]] = field(default_factory=dict, repr=False)
    _calls_before: int = field(default=0, repr=False)

    def __post_init__(self) -> None:
        self.band_hz = checked_band(self.band_hz)
        self._calls_before = self.solver.calls

    @property
    def calls(self) -> int:
        """Solves of the wrapped solver since this view was made: one diagnosis's, not a shared cache's earlier ones."""
        return self.solver.calls - self._calls_before

    def _split(
        self, point: OperatingConditions, effects: Mapping[str, float] | None
    ) -> tuple[UnstableModes, UnstableModes]:
        key = (self.solver.rounded(point), tuple(sorted((effects or {}).items())))
        hit = self._cache.get(key)
        if hit is None:
            inside, outside = split_band(self.solver(point, effects), self.band_hz)
            hit = (group_resolved(inside, self.tolerance_rel), outside)
            self._cache[key] = hit
        return hit

    def __call__(self, point: OperatingConditions, effects: Mapping[str, float] | None = None) -> UnstableModes:
        """The unstable modes inside the band."""
        return self._split(point, effects)[0]

    def outside(self, point: OperatingConditions, effects: Mapping[str, float] | None = None) -> UnstableModes:
        """The unstable modes outside the band (never heard by the detector, reported apart)."""
        return self._split(point, effects)[1]

    def prefetch(self, points: Sequence[OperatingConditions], models: Iterable[Mapping[str, float]]) -> int:
        """The wrapped solver's `CachedSolver.prefetch`: the missing solves of every model at every point at once."""
        return self.solver.prefetch(points, models)


def _round(value: float, step: float) -> float:
    if not math.isfinite(value):
        msg = f'operating point value {value!r} is not finite'
        raise GapError(msg)
    return round(round(value / step) * step, 6)


class EngineSolve:
    """The built-in CEA engine (`cea_predictor.engine.solve`) as a picklable `SolveFn`, on one brake model file."""

    def __init__(self, model_path: str | None = None) -> None:
        self.model_path = model_path  # a path string keeps the solver picklable for worker processes

    def __call__(self, point: OperatingConditions, effects: Mapping[str, float]) -> UnstableModes:
        """Solve at the point with the effects; the unstable modes as UnstableModes."""
        from cea_predictor.engine import unstable_spectrum

        modes = unstable_spectrum(point, dict(effects) if effects else None, model=self._model())
        return UnstableModes(
            frequency_hz=modes.frequency_hz,
            real_part_per_s=modes.real_part_per_s,
            labels=modes.labels,
            disc_participation=modes.disc_participation,
        )

    def key(self, point: OperatingConditions, effects: Mapping[str, float]) -> Hashable:
        """What the engine's answer depends on (`cea_predictor.engine.matrix_key`): equal keys, equal modes.

        The speed drops out of the key without a gyroscopic term, so one solve serves every speed.
        """
        from cea_predictor.engine import matrix_key

        return matrix_key(point, dict(effects) if effects else None, model=self._model())

    def _model(self) -> BrakeModel | None:
        from cea_predictor.engine import model_from_file

        return model_from_file(self.model_path) if self.model_path else None


class TableSolve:
    """A CEA table (`cea sweep`, or imported: Abaqus today, the same format from any source) as a `SolveFn`.

    A table has no effect models: it answers the baseline only, and refuses points outside its grid (the run is then
    left out of the diagnosis, named with that reason).
    """

    def __init__(self, path: str | Path) -> None:
        from cea_predictor.table import CeaTable

        self.path = str(path)
        self.table = CeaTable.load(Path(path))

    def __call__(self, point: OperatingConditions, effects: Mapping[str, float]) -> UnstableModes:
        """The table's unstable modes at the point (effects refused: a table cannot apply them)."""
        from cea_predictor.errors import CeaError

        if effects:
            msg = f'CEA table {self.path} has no effect models: cannot apply {sorted(effects)}'
            raise GapError(msg)
        pred = self.table.lookup(point.pressure_bar, point.speed_rpm, point.disc_temperature_c, point.mu)
        if pred.outside_grid:
            msg = (
                f'outside the grid of CEA table {self.path} ({point.pressure_bar:g} bar, {point.speed_rpm:g} rpm, '
                f'{point.disc_temperature_c:g} degC, mu {point.mu:g})'
            )
            raise CeaError(msg)
        modes = sorted(pred.unstable, key=lambda m: m.frequency_hz)
        return UnstableModes(
            frequency_hz=np.array([m.frequency_hz for m in modes], dtype=float),
            real_part_per_s=np.array([m.real_part_per_s for m in modes], dtype=float),
            labels=tuple(str(m.label) for m in modes),
            disc_participation=np.array([m.disc_participation for m in modes], dtype=float),
        )


def engine_effects() -> dict[str, EffectInfo]:
    """The engine's effect registry (`cea_predictor.effects.EFFECTS`) as EffectInfo."""
    from cea_predictor.effects import EFFECTS

    return {
        name: EffectInfo(
            name=spec.name,
            parameter=spec.parameter,
            unit=spec.unit,
            low=float(spec.low),
            high=float(spec.high),
            default=float(spec.default),
            description=spec.description,
            candidate=bool(spec.candidate),
        )
        for name, spec in EFFECTS.items()
    }


def engine_solver(model_path: str | Path | None = None) -> tuple[SolveFn, dict[str, EffectInfo]]:
    """The built-in CEA engine on a brake model file (default: the thesis brake) as a `SolveFn`, with its effects."""
    return EngineSolve(str(model_path) if model_path is not None else None), engine_effects()
