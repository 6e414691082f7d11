"""Calibration of the model's contact and caliper parameters on the thesis (2-bar assembly test, baseline CEA).

`python -m cea_predictor.calibration` searches the parameters marked [cal] in config/brakes/thesis_lcv.yaml
(bounded, derivative-free) and prints the calibrated values and the residual of each target, to be copied into the
model file. The objective also holds the trends of thesis chapter 6 (pressure window, pad sets, slots) as soft
constraints; which targets are calibrated and which are then predictions is documented in docs/cea.md.
"""

from __future__ import annotations

import argparse
import copy
import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from bench_config import config_path
from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import CeaResult, Mode, solve
from cea_predictor.model import BrakeModel, default_model_path

WINDOW_HZ = (3300.0, 3800.0)  # where the thesis's disc squeal mode (3514 Hz) is looked for


def squeal_mode(result: CeaResult, window: tuple[float, float] = WINDOW_HZ) -> Mode | None:
    """The disc-dominated mode in the window with the largest real part (the thesis's 'selected' mode)."""
    return result.squeal_mode(0.5 * (window[0] + window[1]), 0.5 * (window[1] - window[0]))


def squeal_real_part(result: CeaResult) -> float:
    """Real part of squeal_mode [1/s] (-inf when there is no disc mode in the window)."""
    mode = squeal_mode(result)
    return mode.real_part_per_s if mode is not None else -math.inf


@dataclass(frozen=True)
class Parameter:
    """One calibrated parameter: its path in the model file, bounds, and whether it is searched in log10."""

    path: str
    low: float
    high: float
    log: bool = False


PARAMETERS: tuple[Parameter, ...] = (
    Parameter('pad.modulus_z_pa', 7.5, 8.3, log=True),
    Parameter('contact.pressure_exponent', 0.6, 1.4),
    Parameter('caliper.finger_stiffness_ref_n_per_m', 8.0, 8.5, log=True),
    Parameter('caliper.piston_stiffness_ref_n_per_m', 8.3, 8.8, log=True),
    Parameter('caliper.pressure_exponent', 0.3, 1.2),
    Parameter('disc.doublet_split.5', -0.008, -0.002),
    Parameter('disc.thickness_m', 0.009, 0.016),
    Parameter('pad.friction_layer_bending_share', 0.1, 0.5),
)


def get_path(params: dict[str, Any], path: str) -> Any:
    """Value at a dotted path of the model file."""
    node: Any = params
    for key in path.split('.'):
        node = node[_key(node, key)]
    return node


def _key(node: Any, key: str) -> Any:
    """Index of a list, integer key of a dict with integer keys, or the string key."""
    if isinstance(node, list) or (isinstance(node, dict) and key.isdigit() and int(key) in node):
        return int(key)
    return key


def set_path(params: dict[str, Any], path: str, value: float) -> None:
    """Set the value at a dotted path of the model file."""
    keys = path.split('.')
    node: Any = params
    for key in keys[:-1]:
        node = node[_key(node, key)]
    node[_key(node, keys[-1])] = value


def to_params(
    base: dict[str, Any], x: Sequence[float] | np.ndarray, parameters: Sequence[Parameter] = PARAMETERS
) -> dict:
    """A model file with the searched values x (log10 where the parameter says so)."""
    params = copy.deepcopy(base)
    for p, v in zip(parameters, x, strict=True):
        set_path(params, p.path, float(10.0**v if p.log else v))
    return params


def hinge(x: float) -> float:
    """max(x, 0), with -inf/inf/nan mapped to a large finite penalty."""
    if not math.isfinite(x):
        return 0.0 if x < 0 else 1e3
    return max(x, 0.0)


def residuals(model: BrakeModel, thesis: dict[str, Any]) -> dict[str, float]:
    """Each calibration and trend target's residual (0 = met); the objective is their sum of squares."""
    res: dict[str, float] = {}

    def run(p: float, mu: float = 0.4, rpm: float = 45.0, pad_set: str = 'A', slot: str = 'none') -> CeaResult:
        return solve(OperatingConditions(p, rpm, mu, pad_set=pad_set, slot=slot), model=model)

    base = run(4.0)
    mode = squeal_mode(base)
    target = float(thesis['baseline']['disc_mode_hz'])
    res['baseline disc mode frequency'] = (mode.frequency_hz - target) / (0.01 * target) if mode else 10.0
    re4 = squeal_real_part(base)
    res['baseline disc mode unstable'] = hinge(10.0 - re4) / 5.0
    spurious = [m.real_part_per_s for m in base.modes if m.label != 'clip' and m is not mode]
    res['no other unstable non-clip mode'] = math.sqrt(sum(hinge(r) ** 2 for r in spurious)) / 2.0
    assembly = run(2.0, mu=0.0)
    for f in thesis['assembly_2bar_hz']:
        near = assembly.nearest(float(f), 'disc')
        res[f'assembly {f} Hz'] = (near.frequency_hz - f) / (0.02 * f) if near else 10.0
    r3 = run(3.0)
    res['unstable at 3 bar'] = hinge(5.0 - squeal_real_part(r3)) / 5.0
    m3 = squeal_mode(r3)
    if m3 is not None and mode is not None:
        res['frequency rises 3 -> 4 bar'] = hinge(m3.frequency_hz - mode.frequency_hz + 2.0) / 5.0
    for p in (2.0, 5.0, 6.0):
        res[f'stable at {p:g} bar'] = hinge(squeal_real_part(run(p))) / 2.0
    for s in ('B', 'C'):
        res[f'set {s} suppresses'] = hinge(squeal_real_part(run(4.0, pad_set=s))) / 2.0
    res['set D raises real part'] = hinge(1.3 * re4 - squeal_real_part(run(4.0, pad_set='D'))) / 5.0
    slot_base = squeal_real_part(run(4.0, 0.6, 80.0))
    res['slot baseline unstable'] = hinge(10.0 - slot_base) / 5.0
    for s in ('center', 'double'):
        res[f'{s} slot lowers real part'] = hinge(squeal_real_part(run(4.0, 0.6, 80.0, slot=s)) - 0.8 * slot_base) / 5.0
    return res


def objective_factory(base: dict[str, Any], thesis: dict[str, Any]) -> Callable[[np.ndarray], float]:
    """The scalar objective over the searched vector (sum of squared residuals)."""

    def f(x: np.ndarray) -> float:
        try:
            model = BrakeModel(to_params(base, x))
            return float(sum(r * r for r in residuals(model, thesis).values()))
        except (ValueError, np.linalg.LinAlgError):
            return 1e9

    return f


def main(argv: Sequence[str] | None = None) -> int:
    """Run the calibration and print the values and residuals."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--model', type=Path, default=default_model_path())
    parser.add_argument('--thesis', type=Path, default=config_path('cea', 'thesis.yaml'))
    parser.add_argument('--maxiter', type=int, default=30)
    parser.add_argument('--popsize', type=int, default=8)
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--report', action='store_true', help='only print the residuals of the model as it is')
    args = parser.parse_args(argv)
    from scipy.optimize import differential_evolution

    base = yaml.safe_load(args.model.read_text())
    thesis = yaml.safe_load(args.thesis.read_text())
    if args.report:
        for k, v in residuals(BrakeModel(base), thesis).items():
            print(f'{k:40s} {v:8.3f}')
        return 0
    x0 = [math.log10(get_path(base, p.path)) if p.log else get_path(base, p.path) for p in PARAMETERS]
    x0 = [min(max(v, p.low), p.high) for v, p in zip(x0, PARAMETERS, strict=True)]
    f = objective_factory(base, thesis)
    print(f'start objective {f(np.array(x0)):.3f}', file=sys.stderr)

    def progress(xk: np.ndarray, convergence: float = 0.0) -> None:
        print(f'  objective {f(xk):.3f}', file=sys.stderr, flush=True)

    out = differential_evolution(
        f,
        [(p.low, p.high) for p in PARAMETERS],
        x0=x0,
        maxiter=args.maxiter,
        popsize=args.popsize,
        seed=args.seed,
        polish=False,
        callback=progress,
        tol=1e-6,
    )
    params = to_params(base, out.x)
    for p in PARAMETERS:
        print(f'{p.path}: {get_path(params, p.path):.6g}')
    for k, v in residuals(BrakeModel(params), thesis).items():
        print(f'{k:40s} {v:8.3f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
