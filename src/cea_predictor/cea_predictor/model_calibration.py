"""Calibrate a brake model file on EMA: component modes, then joints/contacts on assembly modes, then clip cells.

As thesis chapter 4: component free-free frequencies first (in this reduced model they are the model's own
parameters, so they are set from the test once each test mode is matched to the model mode it is), then the
assembly's joint and contact parameters by least squares on the assembly modes (paired by MAC where shapes were
measured, by frequency among disc-dominated modes otherwise), then, when a baseline CEA is given, the clip cells on
its unstable modes. A parameter the data cannot move, or that moves only together with another, is refused.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cea_predictor.brake_modes import COMPONENTS, AssemblyModes, ComponentMode, assembly_modes, component_modes
from cea_predictor.calibration import get_path, set_path
from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import solve
from cea_predictor.errors import CeaError
from cea_predictor.model import BrakeModel

DEFAULT_JOINTS = ('pad.modulus_z_pa',)  # the joint the disc-measured assembly modes identify (docs/ema.md)
ND_SHARE_MIN = 0.8  # share of a disc test shape in one nodal-diameter pair that makes it that ND mode
MAC_PAIR_MIN = 0.6  # an assembly test mode pairs only with model modes at least this similar
PAIR_WINDOW = 0.1  # ... and within this relative frequency distance
MIN_SENSITIVITY_PCT = 0.05  # a joint parameter must move a paired frequency by this much [%] per 10 % change
MIN_SINGULAR_RATIO = 1e-3  # below this, the fitted parameters are not separately identifiable


@dataclass(frozen=True)
class EmaModes:
    """Modes of one EMA (a modes.csv): frequencies, damping ratios, and shapes at disc angles when known."""

    frequencies_hz: np.ndarray
    damping_ratios: np.ndarray
    source: str
    shapes: np.ndarray | None = None  # (points, modes)
    angles_rad: np.ndarray | None = None  # (points,) disc angle of each point (disc and assembly tests)


@dataclass(frozen=True)
class CorrelationRow:
    """One line of the correlation table: a test mode against its model mode."""

    stage: str  # 'component', 'assembly', 'baseline CEA'
    item: str  # e.g. 'disc 5ND', 'caliper mode 4', 'assembly mode 3'
    test_hz: float
    model_hz: float
    mac: float | None  # None when the test has no shapes
    parameter: str = ''  # the model field set or fitted from this row

    @property
    def error_pct(self) -> float:
        """(model - test) / test [%]."""
        return 100.0 * (self.model_hz - self.test_hz) / self.test_hz


@dataclass(frozen=True)
class Calibration:
    """The calibrated model file, the correlation table and what was fitted."""

    params: dict[str, Any]
    rows: tuple[CorrelationRow, ...]
    fitted: dict[str, tuple[float, float]] = field(default_factory=dict)  # path -> (template, calibrated)
    notes: tuple[str, ...] = ()


def _nd_share(shape: np.ndarray, angles: np.ndarray, n: int) -> float:
    """Share of a shape's energy in the cos/sin pair of n nodal diameters at the given angles."""
    v = np.real(shape) if np.iscomplexobj(shape) else shape
    total = float(v @ v)
    share = 0.0
    for basis in (np.cos(n * angles), np.sin(n * angles)):
        norm = float(basis @ basis)
        if norm > 1e-9 * angles.size:
            share += float(v @ basis) ** 2 / norm
    return share / total if total > 0 else 0.0


def _ordered(component: str, test: EmaModes, model: list[ComponentMode]) -> list[tuple[int, ComponentMode]]:
    if test.frequencies_hz.size != len(model):
        msg = (
            f'{test.source}: {test.frequencies_hz.size} {component} test modes for {len(model)} model modes '
            f'({", ".join(m.path for m in model)}): cannot tell which test mode identifies which parameter'
        )
        raise CeaError(msg)
    return list(enumerate(model))


def match_component(component: str, test: EmaModes, model: list[ComponentMode]) -> list[tuple[int, ComponentMode]]:
    """Pair test modes (by index) with model modes: disc ND modes by shape when angles are known, else by order."""
    if component != 'disc' or test.shapes is None or test.angles_rad is None:
        return _ordered(component, test, model)
    nds = sorted({m.nodal_diameters for m in model if m.nodal_diameters is not None})
    pairs: list[tuple[int, ComponentMode]] = []
    claimed: dict[int, tuple[float, int]] = {}
    others: list[int] = []
    for i in range(test.frequencies_hz.size):
        shares = {n: _nd_share(test.shapes[:, i], test.angles_rad, n) for n in nds}
        best = max(shares, key=lambda n: shares[n])
        if shares[best] >= ND_SHARE_MIN:
            if best not in claimed or shares[best] > claimed[best][0]:
                claimed[best] = (shares[best], i)
        else:
            others.append(i)
    top = float(test.frequencies_hz.max())
    for m in model:
        if m.nodal_diameters is None:
            continue
        if m.nodal_diameters in claimed:
            pairs.append((claimed[m.nodal_diameters][1], m))
        elif m.frequency_hz < top:
            msg = (
                f'{test.source}: no disc test mode has {m.nodal_diameters} nodal diameters: {m.path} is not identified'
            )
            raise CeaError(msg)
    other_model = [m for m in model if m.nodal_diameters is None]
    sub = EmaModes(test.frequencies_hz[others], test.damping_ratios[others], test.source)
    pairs += [(others[i], m) for i, m in _ordered('disc (not nodal-diameter)', sub, other_model)]
    return pairs


def _label(path: str) -> str:
    """'caliper mode 4' for caliper.modes_hz.3, 'disc other mode 1' for disc.other_modes_hz.0, 'pad torsion'."""
    parts = path.split('.')
    if parts[-1].isdigit():
        kind = 'other mode' if parts[1] == 'other_modes_hz' else 'mode'
        return f'{parts[0]} {kind} {int(parts[-1]) + 1}'
    return f'{parts[0]} {parts[-1]}'


def _component_step(params: dict[str, Any], tests: Mapping[str, EmaModes], rows: list[CorrelationRow]) -> None:
    damping = params.setdefault('damping_ratios', {})
    for component in COMPONENTS:
        if component not in tests:
            continue
        test = tests[component]
        model = component_modes(params, component)
        for i, m in match_component(component, test, model):
            f = float(test.frequencies_hz[i])
            set_path(params, m.path, f)
            z = float(test.damping_ratios[i])
            if math.isfinite(z):
                damping[m.path] = z
            label = f'disc {m.nodal_diameters}ND' if m.nodal_diameters else _label(m.path)
            rows.append(CorrelationRow('component', label, f, f, None, m.path))


def _pair(test: EmaModes, modes: AssemblyModes) -> list[tuple[int, int, float | None]]:
    """(test index, model index, MAC) for each test mode that has a model partner."""
    from modal_analysis.mac import mac_matrix

    out: list[tuple[int, int, float | None]] = []
    mac = mac_matrix(test.shapes, modes.shapes) if test.shapes is not None and modes.shapes is not None else None
    for i, f in enumerate(test.frequencies_hz):
        rel = np.abs(modes.frequencies_hz - f) / f
        if mac is not None:
            ok = (rel <= PAIR_WINDOW) & (mac[i] >= MAC_PAIR_MIN)
            if ok.any():
                score = np.where(ok, mac[i] - 2.0 * rel, -np.inf)
                j = int(np.argmax(score))
                out.append((i, j, float(mac[i, j])))
        else:
            ok = (rel <= PAIR_WINDOW) & (modes.disc_participation >= 0.5)
            if ok.any():
                out.append((i, int(np.argmin(np.where(ok, rel, np.inf))), None))
    return out


def _assembly_step(
    params: dict[str, Any], test: EmaModes, pressure_bar: float, fit: Sequence[str], rows: list[CorrelationRow]
) -> dict[str, tuple[float, float]]:
    from scipy.optimize import least_squares

    base = {p: float(get_path(params, p)) for p in fit}
    for p, v in base.items():
        if not v > 0:
            msg = f'{p} = {v} in the template: a fitted joint parameter must be positive'
            raise CeaError(msg)
    top = 1.1 * float(test.frequencies_hz.max())

    def modes_at(x: np.ndarray) -> AssemblyModes:
        trial = copy.deepcopy(params)
        for (p, v), xi in zip(base.items(), x, strict=True):
            set_path(trial, p, v * math.exp(xi))
        return assembly_modes(BrakeModel(trial), pressure_bar, test.angles_rad, top)

    def residual(x: np.ndarray, tested: list[int]) -> np.ndarray:
        m = modes_at(x)
        partner = {i: j for i, j, _ in _pair(test, m)}
        # a test mode that lost its partner counts as PAIR_WINDOW off, so the fit does not run away from it
        return np.array(
            [
                (m.frequencies_hz[partner[i]] / test.frequencies_hz[i] - 1.0) * 100.0
                if i in partner
                else 100 * PAIR_WINDOW
                for i in tested
            ]
        )

    x = np.zeros(len(base))
    tested = [i for i, _, _ in _pair(test, modes_at(x))]
    if len(tested) < len(base):
        msg = (
            f'{test.source}: {len(tested)} assembly test modes pair with model modes, fewer than the '
            f'{len(base)} joint parameters to fit ({", ".join(base)})'
        )
        raise CeaError(msg)
    h = math.log(1.1)
    r0 = residual(x, tested)
    J = np.column_stack([(residual(x + h * np.eye(len(base))[k], tested) - r0) for k in range(len(base))])
    for k, p in enumerate(base):
        moved = float(np.max(np.abs(J[:, k])))
        if moved < MIN_SENSITIVITY_PCT:
            msg = (
                f'{p}: a 10 % change moves the paired assembly modes ({len(tested)} from {test.source}) by '
                f'{moved:.3f} % at most: the data cannot identify it (leave it out of --fit or measure modes it moves)'
            )
            raise CeaError(msg)
    sv = np.linalg.svd(J / np.linalg.norm(J, axis=0), compute_uv=False)
    if sv[-1] / sv[0] < MIN_SINGULAR_RATIO:
        names = ', '.join(base)
        msg = f'{names}: the assembly modes of {test.source} move them only together (not separately identifiable)'
        raise CeaError(msg)
    x = least_squares(residual, x, args=(tested,), bounds=(-0.7, 0.7), diff_step=1e-2).x
    fitted = {}
    for (p, v), xi in zip(base.items(), x, strict=True):
        set_path(params, p, float(f'{v * math.exp(xi):.6g}'))
        fitted[p] = (v, float(get_path(params, p)))
    final = assembly_modes(BrakeModel(params), pressure_bar, test.angles_rad, top)
    for i, j, mac in _pair(test, final):
        rows.append(
            CorrelationRow(
                'assembly', f'assembly mode {i + 1}', float(test.frequencies_hz[i]), float(final.frequencies_hz[j]), mac
            )
        )
    return fitted


def _nearest(values: Sequence[float], f: float) -> float:
    """The value closest to f."""
    return min(values, key=lambda v: abs(v - f))


def _baseline_step(params: dict[str, Any], unstable_hz: Sequence[float], rows: list[CorrelationRow]) -> None:
    ref = OperatingConditions(**params['reference'])
    target = sorted(float(f) for f in unstable_hz)
    for _ in range(4):
        res = solve(ref, model=BrakeModel(params))
        clip = [m for m in res.unstable if m.label == 'clip']
        other = [m for m in res.unstable if m.label != 'clip']
        left = list(target)
        for m in other:
            if left:
                left.remove(_nearest(left, m.frequency_hz))
        if len(left) != len(clip):
            msg = (
                f"baseline CEA lists {len(left)} unstable modes besides the model's non-clip ones, the model has "
                f'{len(clip)} unstable clip modes at the reference: the clip cells cannot be matched to them'
            )
            raise CeaError(msg)
        cells = params['clips']['cells']
        for m, f in zip(clip, left, strict=True):
            cell = cells[int(np.argmin([abs(float(c['frequency_hz']) - m.frequency_hz) for c in cells]))]
            cell['frequency_hz'] = float(f'{float(cell["frequency_hz"]) * f / m.frequency_hz:.6g}')
    res = solve(ref, model=BrakeModel(params))
    for m in res.unstable:
        f = _nearest(target, m.frequency_hz)
        path = 'clips.cells' if m.label == 'clip' else ''
        rows.append(CorrelationRow('baseline CEA', f'unstable {m.label}', f, m.frequency_hz, None, path))


def calibrate(
    template: Mapping[str, Any],
    components: Mapping[str, EmaModes],
    assembly: EmaModes | None = None,
    assembly_pressure_bar: float = 2.0,
    baseline_unstable_hz: Sequence[float] | None = None,
    fit: Sequence[str] = DEFAULT_JOINTS,
) -> Calibration:
    """Components, then joints on the assembly, then clip cells on the baseline CEA; the table of every step."""
    params = copy.deepcopy(dict(template))
    rows: list[CorrelationRow] = []
    unknown = [c for c in components if c not in COMPONENTS]
    if unknown:
        msg = f'unknown component(s) {", ".join(unknown)} (expected {", ".join(COMPONENTS)})'
        raise CeaError(msg)
    _component_step(params, components, rows)
    fitted: dict[str, tuple[float, float]] = {}
    notes = []
    if assembly is not None and fit:
        fitted = _assembly_step(params, assembly, assembly_pressure_bar, fit, rows)
    elif assembly is None:
        notes.append('no assembly modes: joint and contact parameters kept from the template')
    if baseline_unstable_hz:
        _baseline_step(params, baseline_unstable_hz, rows)
    else:
        notes.append('no baseline CEA: clip cells kept from the template')
    BrakeModel(params)  # the calibrated file must build
    return Calibration(params, tuple(rows), fitted, tuple(notes))
