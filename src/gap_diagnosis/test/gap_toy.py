"""An analytic toy brake with the CEA engine's shape: the gap method's known-answer reference.

Four modes (clip 881 Hz, disc 2ND 2400 Hz stable, disc 5ND ~3514 Hz unstable in a 3-4 bar window, clip
4325 Hz) and one closed-form effect each, so that tests know what every effect does to the gap.
Not a brake model: the diagnosis is validated on the real engine (docs/gap.md).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from gap_diagnosis.prediction import EffectInfo, OperatingPoint, Prediction

TOY_EFFECTS = {
    'pad_compressibility': EffectInfo('pad_compressibility', 'stiffening', '1/bar', 0.0, 1.0, 0.0),
    'pad_modulus_temperature': EffectInfo('pad_modulus_temperature', 'modulus_slope', '1/K', 0.0, 0.004, 0.0),
    'friction_velocity_slope': EffectInfo('friction_velocity_slope', 'dmu_dv', 's/m', 0.0, 1.0, 0.0),
    'material_damping': EffectInfo('material_damping', 'loss_factor', '-', 0.0, 0.004, 0.0),
    'mu_temperature': EffectInfo('mu_temperature', 'dmu_dT', '1/K', -0.004, 0.0, 0.0),
    'pad_scatter': EffectInfo('pad_scatter', 'pad_frequency_offset', '-', -0.04, 0.04, 0.0),
    'clip_preload': EffectInfo('clip_preload', 'preload_factor', '-', 0.0, 1.0, 0.0, candidate=False),
}
MID = {name: 0.5 * (e.low + e.high) for name, e in TOY_EFFECTS.items()} | {'pad_scatter': 0.02}


def toy_solve(point: OperatingPoint, effects: Mapping[str, float]) -> Prediction:
    """Four modes: disc 5ND ~3514 Hz unstable at 3-4 bar, two clip modes always unstable, a stable disc 2ND."""
    e = {k: float(v) for k, v in effects.items()}
    p, v, t = point.pressure_bar, point.speed_rpm, point.disc_temperature_c
    mu = point.mu + e.get('mu_temperature', 0.0) * (t - 35.0)
    pad = 1.0 + e.get('pad_scatter', 0.0) - e.get('pad_modulus_temperature', 0.0) * (t - 35.0)
    stiff = e.get('pad_compressibility', 0.0)
    f_disc = 3514.0 + 10.0 * (p - 3.5) + 1200.0 * (pad - 1.0) + 120.0 * stiff * (p - 2.0)
    centre = 3.5 + 0.8 * stiff
    s_disc = 60.0 * (mu - 0.25) / 0.15 * (1.0 - ((p - centre) / 0.7) ** 2)
    preload = e.get('clip_preload', 0.0)
    f_clip1, f_clip2 = 881.0 + 300.0 * preload, 4325.0 + 500.0 * preload
    s_clip1, s_clip2 = 8.0 * mu / 0.4, 6.0 * mu / 0.4
    f_2nd = 2400.0 + 5.0 * (p - 3.5)
    s_2nd = -8.0 + 40.0 * e.get('friction_velocity_slope', 0.0) * math.exp(-v / 40.0) * 2.0
    s_disc += 30.0 * e.get('friction_velocity_slope', 0.0) * math.exp(-v / 40.0)
    zeta = e.get('material_damping', 0.0)
    freqs = np.array([f_clip1, f_2nd, f_disc, f_clip2])
    sig = np.array([s_clip1, s_2nd, s_disc, s_clip2]) - zeta * 2.0 * math.pi * freqs / 2.0
    labels = ('clip', 'disc 2ND', 'disc 5ND', 'clip')
    keep = sig > 0
    order = np.argsort(freqs[keep])
    return Prediction(freqs[keep][order], sig[keep][order], tuple(np.array(labels)[keep][order]))
