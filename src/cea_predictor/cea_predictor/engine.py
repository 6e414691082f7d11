"""The CEA engine: solve the brake model's complex eigenvalue problem at operating conditions.

`solve(conditions, effects)` is the one entry point of the simulated bench, the tables and the gap diagnosis;
`solve_many` solves a batch with one stacked eigen-decomposition (sweeps, fits).
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from types import MappingProxyType

import numpy as np

from cea_predictor import qep
from cea_predictor.conditions import OperatingConditions
from cea_predictor.effects import EFFECTS, REFERENCE_TEMPERATURE_C, check_effects
from cea_predictor.errors import CeaError
from cea_predictor.model import RPM_TO_RAD_S, TWO_PI, BrakeModel, Scalars

# A mode is reported unstable when its real part exceeds this growth rate [1/s]: an e-folding time above 10 s is
# no squeal, and it keeps round-off of the near-degenerate disc doublets (~1e-6 1/s) out of the unstable list.
UNSTABLE_TOLERANCE_PER_S = 0.1
DISC_EMA_TEMPERATURE_C = 20.0  # free-free EMA temperature when a model file has no disc.ema_temperature_c


@dataclass(frozen=True)
class Mode:
    """One complex eigenvalue lambda = real_part_per_s + i 2 pi frequency_hz of the brake model."""

    frequency_hz: float  # imaginary part / 2 pi [Hz]
    real_part_per_s: float  # real part [1/s]; > 0 grows (unstable)
    damping_ratio: float  # -real / |lambda| [-]; negative when unstable
    label: str  # component with the largest kinetic-energy share, e.g. 'disc 5ND', 'clip'
    disc_participation: float  # share of the mode's kinetic energy in the disc [0..1]

    @property
    def unstable(self) -> bool:
        """Whether the real part exceeds UNSTABLE_TOLERANCE_PER_S."""
        return self.real_part_per_s > UNSTABLE_TOLERANCE_PER_S


@dataclass(frozen=True)
class CeaResult:
    """All modes of one solve, sorted by frequency, with the conditions and effects that produced them."""

    conditions: OperatingConditions
    modes: tuple[Mode, ...]
    effects: Mapping[str, float] = field(default_factory=dict)

    @property
    def unstable(self) -> tuple[Mode, ...]:
        """The modes whose real part exceeds UNSTABLE_TOLERANCE_PER_S, by frequency."""
        return tuple(m for m in self.modes if m.unstable)

    def nearest(self, frequency_hz: float, label_prefix: str = '', unstable_only: bool = False) -> Mode | None:
        """The mode nearest a frequency among those whose label starts with label_prefix (None if there is none)."""
        pool = [m for m in (self.unstable if unstable_only else self.modes) if m.label.startswith(label_prefix)]
        return min(pool, key=lambda m: abs(m.frequency_hz - frequency_hz)) if pool else None

    def squeal_mode(self, near_hz: float = 3514.0, window_hz: float = 250.0) -> Mode | None:
        """The disc-dominated mode within window_hz of near_hz that grows fastest (the thesis's selected mode).

        Friction merges a disc doublet into a pair of one frequency and opposite real parts: the unstable partner
        is the one that squeals, so the largest real part decides, then the distance to near_hz.
        """
        pool = [m for m in self.modes if m.label.startswith('disc') and abs(m.frequency_hz - near_hz) <= window_hz]
        return max(pool, key=lambda m: (m.real_part_per_s, -abs(m.frequency_hz - near_hz))) if pool else None


@lru_cache(maxsize=4)
def default_model() -> BrakeModel:
    """The repository's model (config/brakes/thesis_lcv.yaml), loaded once."""
    return BrakeModel.load()


@lru_cache(maxsize=8)
def model_from_file(path: str) -> BrakeModel:
    """A brake model file (`--model PATH`) loaded once per process."""
    return BrakeModel.load(path)


def scalars(
    model: BrakeModel, c: OperatingConditions, effects: Mapping[str, float], omega_rad_s: float | None = None
) -> Scalars:
    """The per-condition numbers of the model after applying the pad set, the temperature and the active effects.

    omega_rad_s replaces the disc speed's (c.speed_rpm) when given (`matrix_key`: 0 without a gyroscopic term).
    """
    pad = model.params['pad']
    pset = model.params['pad_sets'][c.pad_set]
    t_rel = c.disc_temperature_c - REFERENCE_TEMPERATURE_C
    f_t = max(1.0 + effects.get('pad_modulus_temperature', 0.0) * t_rel, 0.05)
    ez = (
        float(pad['modulus_z_pa'])
        * float(pset['Ez'])
        * f_t
        * (1.0 + effects.get('pad_compressibility', 0.0) * c.pressure_bar)
    )
    share = float(pad['friction_layer_bending_share'])
    bending = math.sqrt((1.0 - share) + share * float(pset['Ex_Ey']) * f_t)
    torsion = math.sqrt((1.0 - share) + share * float(pset['Gxy']) * f_t)
    alpha = float(model.params['disc']['youngs_temperature_coefficient_per_k'])
    t_ema = float(model.params['disc'].get('ema_temperature_c', DISC_EMA_TEMPERATURE_C))  # the file's EMA
    disc = math.sqrt(max(1.0 + alpha * (c.disc_temperature_c - t_ema), 0.1))
    mu = max(c.mu + effects.get('mu_temperature', 0.0) * t_rel, 0.0)
    return Scalars(
        pressure_bar=c.pressure_bar,
        mu=mu,
        omega_rad_s=c.speed_rpm * RPM_TO_RAD_S if omega_rad_s is None else omega_rad_s,
        disc_freq_factor=disc,
        pad_bending_factor=bending,
        pad_torsion_factor=torsion,
        pad_freq_offset=effects.get('pad_scatter', 0.0) / float(pad['modes_hz']['bending']),
        modulus_z_pa=ez,
        clip_stiffness_factor=1.0 + effects.get('clip_preload', 0.0),
        friction_velocity_slope_s_per_m=effects.get('friction_velocity_slope', 0.0),
        damping_ratio_disc=effects.get('material_damping', 0.0),
        slot=c.slot,
        gyroscopic=effects.get('disc_gyroscopic', 0.0),
    )


class _Labeller:
    """Kinetic-energy shares of each DOF label and of the disc, for many eigenvectors at once."""

    def __init__(self, model: BrakeModel) -> None:
        names = sorted(set(model.labels))
        self.names = names
        self.G = np.array([[1.0 if lab == n else 0.0 for lab in model.labels] for n in names])
        self.disc = model.disc_mask.astype(float)

    def label(self, vectors: np.ndarray) -> tuple[list[str], np.ndarray]:
        energy = np.abs(vectors) ** 2
        total = energy.sum(axis=0)
        total[total == 0] = 1.0
        shares = self.G @ energy
        labels = [self.names[i] for i in np.argmax(shares, axis=0)]
        return labels, (self.disc @ energy) / total


_LABELLERS: weakref.WeakKeyDictionary[BrakeModel, _Labeller] = weakref.WeakKeyDictionary()
"""Each model's labeller, built at its first solve and dropped with the model."""


@dataclass(frozen=True)
class Spectrum:
    """All modes of one solve as arrays, sorted by frequency (what `Mode` objects are built from)."""

    frequency_hz: np.ndarray
    real_part_per_s: np.ndarray
    damping_ratio: np.ndarray
    labels: tuple[str, ...]
    disc_participation: np.ndarray

    def modes(self) -> tuple[Mode, ...]:
        """The modes as `Mode` objects."""
        return tuple(
            map(
                Mode,
                self.frequency_hz.tolist(),
                self.real_part_per_s.tolist(),
                self.damping_ratio.tolist(),
                self.labels,
                self.disc_participation.tolist(),
            )
        )

    def unstable(self) -> Spectrum:
        """The modes whose real part exceeds UNSTABLE_TOLERANCE_PER_S (as `CeaResult.unstable`), by frequency."""
        keep = self.real_part_per_s > UNSTABLE_TOLERANCE_PER_S
        return Spectrum(
            self.frequency_hz[keep],
            self.real_part_per_s[keep],
            self.damping_ratio[keep],
            tuple(lb for lb, k in zip(self.labels, keep.tolist(), strict=True) if k),
            self.disc_participation[keep],
        )


def _spectrum(model: BrakeModel, values: np.ndarray, vectors: np.ndarray) -> Spectrum:
    lab = _LABELLERS.get(model)
    if lab is None:
        lab = _LABELLERS[model] = _Labeller(model)
    freq = values.imag / TWO_PI
    keep = (freq > 1.0) & (freq <= model.max_frequency_hz)
    values, vectors, freq = values[keep], vectors[:, keep], freq[keep]
    order = np.argsort(freq, kind='stable')
    values, vectors, freq = values[order], vectors[:, order], freq[order]
    labels, disc = lab.label(vectors)
    real = values.real
    damping = -real / np.abs(values)
    return Spectrum(freq, real, damping, tuple(labels), disc)


def _modes(model: BrakeModel, values: np.ndarray, vectors: np.ndarray) -> tuple[Mode, ...]:
    return _spectrum(model, values, vectors).modes()


def matrices(
    conditions: OperatingConditions, effects: Mapping[str, float] | None = None, model: BrakeModel | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """K and C (mass-normalised, M = I) of the model at the conditions: for inspection and exact checks."""
    model = model or default_model()
    s = scalars(model, conditions, check_effects(effects))
    return model.stiffness(s), model.damping(s)


def _solve_matrices(model: BrakeModel, K: np.ndarray, C: np.ndarray, method: str) -> tuple[np.ndarray, np.ndarray]:
    if method == 'auto':
        method = 'modal' if not np.any(C) else 'exact'
    if method == 'modal':
        return qep.solve_modal(K, C, cluster_factor=100.0)
    if method == 'exact':
        return qep.solve_exact(np.eye(model.ndof), C, K)
    msg = f"method = {method!r} is not 'auto', 'modal' or 'exact'"
    raise CeaError(msg)


def solve(
    conditions: OperatingConditions,
    effects: Mapping[str, float] | None = None,
    model: BrakeModel | None = None,
    method: str = 'auto',
) -> CeaResult:
    """Complex eigenvalue analysis of the brake at one operating point.

    Args:
        conditions: the operating point and pad design.
        effects: effect name -> physical parameter value (see effects.EFFECTS); None/absent = baseline.
        model: the model (default: config/brakes/thesis_lcv.yaml).
        method: 'auto' (default: the eigenproblem of K when there is no damping, which is then exact, else the
            state-space form), 'exact' (always the state-space form) or 'modal' (K's eigenbasis with damping
            coupled within frequency clusters: faster with damping, error second order in the damping coupling).

    Returns:
        The modes up to the model's max_frequency_hz, sorted by frequency.
    """
    if not isinstance(conditions, OperatingConditions):
        msg = f'conditions must be OperatingConditions, got {type(conditions).__name__}'
        raise CeaError(msg)
    model = model or default_model()
    active = check_effects(effects)
    return _solve_cached(conditions, tuple(sorted(active.items())), model, method)


@lru_cache(maxsize=8192)
def _solve_cached(
    conditions: OperatingConditions, active: tuple[tuple[str, float], ...], model: BrakeModel, method: str
) -> CeaResult:
    """solve() behind a cache: results are immutable, repeated points (fits, sweeps) cost a dict lookup."""
    effects = dict(active)
    spectrum = _spectrum_cached(matrix_key(conditions, effects, model), model, method)
    return CeaResult(conditions, spectrum.modes(), MappingProxyType(effects))


def matrix_key(
    conditions: OperatingConditions, effects: Mapping[str, float] | None = None, model: BrakeModel | None = None
) -> Scalars:
    """What the model's matrices depend on at the conditions and effects: equal keys give equal modes.

    The speed enters the matrices only through the gyroscopic term (C = g omega G); without it the key holds
    no speed, so that one solve serves every speed of a campaign.
    """
    model = model or default_model()
    active = check_effects(effects)
    return scalars(model, conditions, active, None if active.get('disc_gyroscopic', 0.0) != 0.0 else 0.0)


@lru_cache(maxsize=8192)
def _spectrum_cached(key: Scalars, model: BrakeModel, method: str) -> Spectrum:
    """The eigen-solve itself, once per matrix key."""
    values, vectors = _solve_matrices(model, model.stiffness(key), model.damping(key), method)
    return _spectrum(model, values, vectors)


def unstable_spectrum(
    conditions: OperatingConditions,
    effects: Mapping[str, float] | None = None,
    model: BrakeModel | None = None,
    method: str = 'auto',
) -> Spectrum:
    """The unstable modes of `solve(conditions, effects, model, method)` as arrays, by frequency (no `Mode` objects).

    The same numbers as `solve(...).unstable`, for callers that solve many points and keep only the unstable
    modes (the gap diagnosis).
    """
    if not isinstance(conditions, OperatingConditions):
        msg = f'conditions must be OperatingConditions, got {type(conditions).__name__}'
        raise CeaError(msg)
    model = model or default_model()
    return _unstable_cached(matrix_key(conditions, effects, model), model, method)


MAX_SHAPES_BY_ITERATION = 12
"""Above this many unstable modes the full state-space eigenvectors are cheaper than one solve per mode."""


@lru_cache(maxsize=8192)
def _unstable_cached(key: Scalars, model: BrakeModel, method: str) -> Spectrum:
    """The unstable modes at a matrix key, the shapes (label, disc participation) of the unstable ones only.

    Without damping (the modal solve) the full solve is as fast. With material damping alone, few modes stay
    unstable, and the state-space eigenvalues (the same numbers with or without eigenvectors) plus one small
    solve per unstable mode (`qep.qep_vectors`) cost half the 2n x 2n eigenvectors. A friction-velocity slope
    (negative damping) or the gyroscopic term leaves most modes unstable: the full solve then.
    """
    K, C = model.stiffness(key), model.damping(key)
    if method == 'auto':
        method = 'modal' if not np.any(C) else 'exact'
    few = key.friction_velocity_slope_s_per_m == 0.0 and key.gyroscopic == 0.0
    if method != 'exact' or not few:
        return _spectrum(model, *_solve_matrices(model, K, C, method)).unstable()
    M = np.eye(model.ndof)
    values = qep.exact_eigenvalues(M, C, K)
    freq = values.imag / TWO_PI
    keep = (freq > 1.0) & (freq <= model.max_frequency_hz)
    values, freq = values[keep], freq[keep]
    order = np.argsort(freq, kind='stable')
    values, freq = values[order], freq[order]
    unstable = values.real > UNSTABLE_TOLERANCE_PER_S
    if int(unstable.sum()) > MAX_SHAPES_BY_ITERATION:
        return _spectrum(model, *_solve_matrices(model, K, C, method)).unstable()
    values, freq = values[unstable], freq[unstable]
    lab = _LABELLERS.get(model)
    if lab is None:
        lab = _LABELLERS[model] = _Labeller(model)
    labels, disc = lab.label(qep.qep_vectors(M, C, K, values))
    real = values.real
    return Spectrum(freq, real, -real / np.abs(values), tuple(labels), disc)


def solve_many(
    conditions: Sequence[OperatingConditions],
    effects: Mapping[str, float] | None = None,
    model: BrakeModel | None = None,
    chunk: int = 256,
) -> list[CeaResult]:
    """Solve many operating points with stacked eigen-decompositions (same results as solve(..., 'auto')).

    Not cached (each call solves); for repeated points use solve(), which keeps the last 8192 results.
    """
    model = model or default_model()
    active = check_effects(effects)
    out: list[CeaResult] = []
    n = model.ndof
    for start in range(0, len(conditions), chunk):
        batch = conditions[start : start + chunk]
        sc = [scalars(model, c, active) for c in batch]
        Ks = np.stack([model.stiffness(s) for s in sc])
        Cs = np.stack([model.damping(s) for s in sc])
        if not np.any(Cs):
            nus, Xs = np.linalg.eig(Ks)
            for c, nu, X in zip(batch, nus, Xs, strict=True):
                values, vectors = qep.modal_from_eig(nu, X, None)
                out.append(CeaResult(c, _modes(model, values, vectors), active))
            continue
        A = np.zeros((len(batch), 2 * n, 2 * n))
        A[:, :n, n:] = np.eye(n)
        A[:, n:, :n] = -Ks
        A[:, n:, n:] = -Cs
        lams, vecs = np.linalg.eig(A)
        for c, lam, vec in zip(batch, lams, vecs, strict=True):
            order = np.argsort(-lam.imag, kind='stable')[:n]
            out.append(CeaResult(c, _modes(model, lam[order], vec[:n, order]), active))
    return out


__all__ = [
    'EFFECTS',
    'UNSTABLE_TOLERANCE_PER_S',
    'CeaResult',
    'Mode',
    'Spectrum',
    'default_model',
    'matrices',
    'matrix_key',
    'solve',
    'solve_many',
    'unstable_spectrum',
]
