"""What a brake model file says an EMA should measure: component free-free modes and assembly modes at points.

Component modes are the model file's own frequencies (the reduced model is built on them), each with the dotted
path of the field that holds it. Assembly modes are the real modes of the model without friction (mu = 0) at the
test's brake pressure; their shapes are read at out-of-plane disc points given by their angle.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from cea_predictor import shapes
from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import matrices
from cea_predictor.model import TWO_PI, BrakeModel

Array = np.ndarray

COMPONENTS = ('disc', 'pad', 'caliper', 'carrier')
PAD_KEYS = ('bending', 'torsion', 'bending2')


@dataclass(frozen=True)
class ComponentMode:
    """One free-free component mode of a model file and the field that holds its frequency."""

    component: str  # 'disc', 'pad', 'caliper', 'carrier'
    path: str  # e.g. 'disc.nodal_diameter_modes_hz.5', 'caliper.modes_hz.3'
    frequency_hz: float
    nodal_diameters: int | None = None  # disc out-of-plane ND modes only


def component_modes(params: Mapping[str, Any], component: str) -> list[ComponentMode]:
    """The free-free modes of one component in the model file, by frequency."""
    out: list[ComponentMode] = []
    if component == 'disc':
        d = params['disc']
        for n, f in d['nodal_diameter_modes_hz'].items():
            out.append(ComponentMode('disc', f'disc.nodal_diameter_modes_hz.{int(n)}', float(f), int(n)))
        for i, f in enumerate(d['other_modes_hz']):
            out.append(ComponentMode('disc', f'disc.other_modes_hz.{i}', float(f)))
    elif component == 'pad':
        for key in PAD_KEYS:
            out.append(ComponentMode('pad', f'pad.modes_hz.{key}', float(params['pad']['modes_hz'][key])))
    else:
        for i, f in enumerate(params[component]['modes_hz']):
            out.append(ComponentMode(component, f'{component}.modes_hz.{i}', float(f)))
    return sorted(out, key=lambda m: m.frequency_hz)


def disc_rows(model: BrakeModel, angles_rad: Sequence[float] | np.ndarray) -> Array:
    """(points, dof): out-of-plane disc displacement at the friction radius, outer face, at the given angles."""
    theta = np.asarray(angles_rad, dtype=float)
    R = np.zeros((theta.size, model.ndof))
    m_d = float(model.params['disc']['modal_mass_kg'])
    for n, ic, is_ in model.disc_nd:
        c, s, _, _ = shapes.disc_nodal_diameter(n, theta, np.ones_like(theta))
        R[:, ic] = c / math.sqrt(m_d)
        R[:, is_] = s / math.sqrt(m_d)
    return R


@dataclass(frozen=True)
class AssemblyModes:
    """Real modes of the assembled model without friction: frequencies, disc share, shapes at the points."""

    frequencies_hz: Array  # (modes,)
    disc_participation: Array  # (modes,) kinetic-energy share of the disc
    shapes: Array | None  # (points, modes), None without points


def assembly_modes(
    model: BrakeModel,
    pressure_bar: float,
    angles_rad: Sequence[float] | np.ndarray | None = None,
    max_hz: float | None = None,
) -> AssemblyModes:
    """The assembly's modes at a pressure, mu = 0 (an impact test on the stopped, clamped brake)."""
    ref = model.reference
    K, _ = matrices(OperatingConditions(pressure_bar, 0.0, 0.0, ref.disc_temperature_c), model=model)
    w2, V = np.linalg.eigh(0.5 * (K + K.T))
    f = np.sqrt(np.clip(w2, 0.0, None)) / TWO_PI
    keep = (f > 1.0) & (f <= (max_hz or model.max_frequency_hz))
    f, V = f[keep], V[:, keep]
    disc = np.sum(V[model.disc_mask] ** 2, axis=0) / np.sum(V**2, axis=0)
    S = disc_rows(model, angles_rad) @ V if angles_rad is not None else None
    return AssemblyModes(f, disc, S)
