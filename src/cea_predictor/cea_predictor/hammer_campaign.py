"""Simulated impact-hammer tests of a brake model file: free-free components and the clamped assembly.

The truth of each test is the model file itself: component modes with shapes at a few points (disc: out-of-plane
at equally spaced rim angles; pad: a 2 x 3 grid; caliper and carrier: fixed pseudo-random shapes) and the
assembly's frictionless modes at the test pressure read on the disc rim. Damping ratios come from the file's
damping_ratios section where it has one, else from COMPONENT_DAMPING. Files are what a test would deliver:
UFF 58 time records and multi-channel WAV with its channel-role file, plus points.yaml (the disc angles).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from cea_predictor import shapes
from cea_predictor.brake_modes import COMPONENTS, assembly_modes, component_modes
from cea_predictor.model import BrakeModel

COMPONENT_DAMPING = {'disc': 0.0015, 'pad': 0.02, 'caliper': 0.004, 'carrier': 0.003}  # cast iron, friction pad
ASSEMBLY_DAMPING = 0.004
DISC_POINTS = 16
POINTS_FORMAT = 'brake-bench-ema-points'


def disc_angles(n: int = DISC_POINTS) -> np.ndarray:
    """Equally spaced rim angles [rad], point 1 (the driving point) at 0."""
    return np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)


def component_system(params: Mapping[str, Any], component: str) -> Any:
    """The ModalSystem of one free-free component of the model file."""
    from modal_analysis.sim import ModalSystem

    modes = component_modes(params, component)
    f = np.array([m.frequency_hz for m in modes])
    damping = params.get('damping_ratios', {})
    z = np.array([float(damping.get(m.path, COMPONENT_DAMPING[component])) for m in modes])
    if component == 'disc':
        th = disc_angles()
        cols = []
        others = iter([np.ones_like(th), np.cos(th), 0.5 + np.sin(th)] * 4)
        for m in modes:
            cols.append(np.cos(m.nodal_diameters * th) if m.nodal_diameters else 0.3 * next(others))
        S = np.array(cols).T / math.sqrt(float(params['disc']['modal_mass_kg']))
    elif component == 'pad':
        L, W = float(params['pad']['length_m']), float(params['pad']['width_m'])
        x, y = np.meshgrid(np.linspace(-L / 2, L / 2, 3), np.array([-W / 2, W / 2]), indexing='ij')
        x, y = x.ravel(), y.ravel()
        xi = (x + L / 2) / L
        b1, _ = shapes.free_free_beam(1, xi)
        tw, _ = shapes.plate_twist(x, y, L, W)
        b2, _ = shapes.free_free_beam(2, xi)
        S = np.column_stack([b1, tw, b2]) / math.sqrt(float(params['pad']['mass_kg']))
    else:
        rng = np.random.default_rng(sum(map(ord, component)))
        S = rng.uniform(-1.0, 1.0, (8, f.size))
        S[0] = 1.0  # every mode seen at the driving point
        S *= 0.2
    points = tuple(f'{i + 1}+Z' for i in range(S.shape[0]))
    return ModalSystem(f, z, S, points, 0)


def assembly_system(model: BrakeModel, pressure_bar: float, max_hz: float = 9000.0) -> Any:
    """The ModalSystem of the clamped assembly (mu = 0) measured out of plane on the disc rim."""
    from modal_analysis.sim import ModalSystem

    a = assembly_modes(model, pressure_bar, disc_angles(), max_hz)
    keep = a.frequencies_hz >= 300.0
    f = a.frequencies_hz[keep]
    assert a.shapes is not None  # angles were given
    S = a.shapes[:, keep]
    return ModalSystem(f, np.full(f.size, ASSEMBLY_DAMPING), S, tuple(f'{i + 1}+Z' for i in range(S.shape[0])), 0)


def write_points(path: Path, n: int = DISC_POINTS) -> None:
    """points.yaml: the disc angle of each rim point (read by `model calibrate`)."""
    pts = {f'{i + 1}+Z': {'disc_angle_deg': float(np.degrees(a))} for i, a in enumerate(disc_angles(n))}
    path.write_text(yaml.safe_dump({'format': POINTS_FORMAT, 'version': 1, 'points': pts}, sort_keys=False))


def write_tests(params: Mapping[str, Any], out: Path, pressure_bar: float = 2.0, wav: bool = True) -> dict[str, Path]:
    """Simulate and write every test of the brake: out/<component>/<component>.uff (+ .wav), out/assembly/."""
    from modal_analysis import uff
    from modal_analysis import wav as wavfile
    from modal_analysis.sim import HammerSettings, hammer_test

    written = {}
    systems = {c: component_system(params, c) for c in COMPONENTS}
    systems['assembly'] = assembly_system(BrakeModel(params), pressure_bar)
    for k, (name, system) in enumerate(systems.items()):
        folder = out / name
        folder.mkdir(parents=True, exist_ok=True)
        rec = hammer_test(system, HammerSettings(seed=10 + k), name=name)
        uff.write_time(rec, folder / f'{name}.uff')
        if wav:
            wavfile.write_audio(rec, folder / f'{name}.wav')
        if name in ('disc', 'assembly'):
            write_points(folder / 'points.yaml')
        written[name] = folder / f'{name}.uff'
    return written
