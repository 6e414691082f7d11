"""Modal parameters from FRFs: sdypy-ema's LSCF poles, a stabilisation diagram, automatic pole selection, shapes.

A pole is stable when the previous model order has one within `StabilitySettings.frequency_tol` in frequency and
`damping_tol` (relative) in damping; stable poles are grouped across orders and a group seen at enough orders is
a physical mode. Its pole from the highest order is kept; sdypy-ema's LSFD then gives the residues (shapes).
"""

from __future__ import annotations

import contextlib
import io
import math
import warnings
from dataclasses import dataclass

import numpy as np

from modal_analysis.errors import EmaError
from modal_analysis.records import Array, ComplexArray, FrfSet


@dataclass(frozen=True)
class StabilitySettings:
    """Band, model orders and the stability and selection criteria."""

    lower_hz: float = 200.0
    upper_hz: float = 9000.0
    max_order: int = 60
    frequency_tol: float = 0.005  # relative frequency change allowed between orders
    damping_tol: float = 0.1  # relative damping change allowed between orders
    max_damping: float = 0.1  # poles damped more than this are not modes of a lightly damped structure
    group_gap: float = 0.002  # stable poles closer than this (relative) belong to one group
    min_share: float = 0.3  # share of the model orders at which a group must be stable


@dataclass(frozen=True)
class IdentifiedMode:
    """One identified mode: frequency, damping ratio (window decay removed), complexity, shape at the points."""

    frequency_hz: float
    damping_ratio: float  # [-]
    complexity: float  # 1 - MPC: 0 for a real (normal) mode, up to 1 [-]
    shape: ComplexArray  # (points,) residues, unit largest magnitude, phase of the largest made 0
    stable_orders: int  # model orders at which the mode was stable


@dataclass(frozen=True)
class StabilisationPoint:
    """One pole of the stabilisation diagram."""

    order: int
    frequency_hz: float
    damping_ratio: float
    stable: bool


@dataclass(frozen=True)
class ModalResult:
    """The modes found in one FRF set and the stabilisation diagram they were picked from."""

    modes: tuple[IdentifiedMode, ...]
    points: tuple[str, ...]
    driving_point: str
    diagram: tuple[StabilisationPoint, ...]
    settings: StabilitySettings


def _pole_table(poles: ComplexArray, s: StabilitySettings) -> tuple[Array, Array, np.ndarray]:
    """Frequencies, damping ratios and indices of the physical-looking poles of one order."""
    poles = np.asarray(poles)
    fn = np.abs(poles) / (2.0 * np.pi)
    zeta = -poles.real / np.maximum(np.abs(poles), 1e-30)
    ok = (poles.imag > 0) & (zeta > 0) & (zeta < s.max_damping) & (fn >= s.lower_hz) & (fn <= s.upper_hz)
    idx = np.flatnonzero(ok)
    return fn[idx], zeta[idx], idx


def complexity(shape: ComplexArray) -> float:
    """1 - modal phase collinearity: 0 when every point moves in or out of phase."""
    v = np.asarray(shape)
    denom = float(np.sum(np.abs(v) ** 2))
    return float(1.0 - abs(np.sum(v**2)) / denom) if denom > 0 else 0.0


def normalise(shape: ComplexArray) -> ComplexArray:
    """Unit largest magnitude, that point's phase made 0."""
    v = np.asarray(shape, dtype=complex)
    k = int(np.argmax(np.abs(v)))
    return v / v[k] if abs(v[k]) > 0 else v


def identify(frfs: FrfSet, s: StabilitySettings | None = None) -> ModalResult:
    """LSCF poles at orders up to max_order, automatic selection, LSFD residues as mode shapes."""
    from sdypy import EMA

    s = s or StabilitySettings()
    f = frfs.frequency_hz
    if f.size < 2 or s.upper_hz <= s.lower_hz:
        msg = f'{frfs.source}: band {s.lower_hz:g}-{s.upper_hz:g} Hz is empty'
        raise EmaError(msg)
    upper = min(s.upper_hz, float(f[-1]))
    lower = max(s.lower_hz, float(f[1]))
    s = StabilitySettings(**{**s.__dict__, 'lower_hz': lower, 'upper_hz': upper})
    with contextlib.redirect_stderr(io.StringIO()), warnings.catch_warnings():
        warnings.simplefilter('ignore', UserWarning)  # sdypy-ema notes the band edge it clamps to a bin
        model = EMA.Model(
            frf=frfs.frf, freq=f, lower=lower, upper=upper, pol_order_high=s.max_order, frf_form='accelerance'
        )
        model.get_poles(show_progress=False)
    orders = model.all_poles
    tables = [_pole_table(p, s) for p in orders]
    diagram: list[StabilisationPoint] = []
    stable_poles: list[tuple[float, float, int, int]] = []  # (fn, zeta, order index, pole index)
    for k, (fn, zeta, idx) in enumerate(tables):
        prev_f, prev_z, _ = tables[k - 1] if k else (np.empty(0), np.empty(0), None)
        for j in range(fn.size):
            stable = False
            if prev_f.size:
                near = np.argmin(np.abs(prev_f - fn[j]))
                stable = (
                    abs(prev_f[near] - fn[j]) <= s.frequency_tol * fn[j]
                    and abs(prev_z[near] - zeta[j]) <= s.damping_tol * zeta[j]
                )
            diagram.append(StabilisationPoint(k + 1, float(fn[j]), float(zeta[j]), bool(stable)))
            if stable:
                stable_poles.append((float(fn[j]), float(zeta[j]), k, int(idx[j])))
    groups: list[list[tuple[float, float, int, int]]] = []
    for p in sorted(stable_poles):
        if groups and p[0] - groups[-1][-1][0] <= s.group_gap * p[0]:
            groups[-1].append(p)
        else:
            groups.append([p])
    need = max(2, math.ceil(s.min_share * len(orders)))
    chosen = []
    for g in groups:
        orders_seen = {p[2] for p in g}
        if len(orders_seen) >= need:
            best = max(g, key=lambda p: (p[2], -abs(p[0] - float(np.median([q[0] for q in g])))))
            chosen.append((best, len(orders_seen)))
    if not chosen:
        msg = f'{frfs.source}: no stable pole between {lower:g} and {upper:g} Hz (is there a resonance in the band?)'
        raise EmaError(msg)
    model.pole_ind = np.array([[b[2], b[3]] for b, _ in chosen], dtype=int)
    model.nat_freq = np.array([b[0] for b, _ in chosen])
    model.nat_xi = np.array([b[1] for b, _ in chosen])
    with contextlib.redirect_stderr(io.StringIO()), warnings.catch_warnings():
        warnings.simplefilter('ignore', UserWarning)
        _, A = model.get_constants()
    modes = []
    for r, (best, seen) in enumerate(chosen):
        f_mode, z_meas = float(best[0]), float(best[1])
        z_true = max(z_meas - frfs.window_decay_per_s / (2.0 * math.pi * f_mode), 0.0)  # the window's decay
        shape = normalise(A[:, r])
        modes.append(IdentifiedMode(f_mode, z_true, complexity(shape), shape, seen))
    return ModalResult(tuple(modes), frfs.points, frfs.driving_point, tuple(diagram), s)
