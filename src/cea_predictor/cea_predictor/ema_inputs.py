"""Inputs of `model calibrate`: EMA mode tables (modes.csv + points.yaml) and a baseline CEA's unstable modes."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import yaml

from cea_predictor.errors import CeaError
from cea_predictor.model_calibration import EmaModes

POINTS_FORMAT = 'brake-bench-ema-points'
UNSTABLE_PER_S = 0.1  # as the engine: a real part above this is an unstable mode


def _angles(path: Path, points: tuple[str, ...]) -> np.ndarray | None:
    if not path.is_file():
        return None
    try:
        doc = yaml.safe_load(path.read_text())
        table = doc['points']
        return np.radians([float(table[p]['disc_angle_deg']) for p in points])
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as exc:
        msg = f'{path}: needs points: {{POINT: {{disc_angle_deg: ANGLE}}}} for every point of modes.csv ({exc!r})'
        raise CeaError(msg) from exc


def read_test_modes(where: Path) -> EmaModes:
    """A folder with modes.csv (and points.yaml for disc angles), or a modes CSV file itself."""
    from modal_analysis.errors import EmaError
    from modal_analysis.outputs import read_modes_csv

    csv_path = where / 'modes.csv' if where.is_dir() else where
    try:
        table = read_modes_csv(csv_path)
    except EmaError as exc:
        raise CeaError(str(exc)) from exc
    if not table.modes:
        msg = f'{csv_path}: no modes'
        raise CeaError(msg)
    shapes = table.shapes if table.points else None
    angles = _angles(csv_path.with_name('points.yaml'), table.points) if table.points else None
    return EmaModes(
        table.frequencies_hz,
        np.array([m.damping_ratio for m in table.modes]),
        str(csv_path),
        shapes if angles is not None else None,
        angles,
    )


def read_components(folder: Path) -> dict[str, EmaModes]:
    """Component modes under a folder: <component>/modes.csv, <component>.csv, or FE <component>.dat / .f06."""
    from cea_predictor.brake_modes import COMPONENTS
    from cea_predictor.fe_modes import read_fe_frequencies

    out = {}
    for c in COMPONENTS:
        for cand in (folder / c, folder / f'{c}.csv'):
            if (cand / 'modes.csv').is_file() or cand.is_file():
                out[c] = read_test_modes(cand)
                break
        else:
            for fe in (folder / f'{c}.dat', folder / f'{c}.f06', folder / f'{c}.op2'):
                if fe.is_file():  # FE modal results: frequencies only
                    f = read_fe_frequencies(fe)
                    out[c] = EmaModes(f, np.full(f.size, np.nan), str(fe))
                    break
    if not out:
        msg = (
            f'{folder}: no component modes (expected disc/modes.csv, pad/modes.csv, ..., disc.csv, '
            'or FE results disc.dat / disc.f06)'
        )
        raise CeaError(msg)
    return out


def read_baseline_cea(path: Path) -> list[float]:
    """Unstable frequencies [Hz] of a baseline CEA file.

    YAML with unstable_modes_hz (top level or under baseline:), or CSV with frequency_hz and real_part_per_s columns.
    """
    try:
        text = path.read_text()
    except OSError as exc:
        msg = f'{path}: cannot read ({exc})'
        raise CeaError(msg) from exc
    if path.suffix.lower() == '.csv':
        rows = list(csv.DictReader(text.splitlines()))
        try:
            out = [float(r['frequency_hz']) for r in rows if float(r['real_part_per_s']) > UNSTABLE_PER_S]
        except (KeyError, ValueError) as exc:
            msg = f'{path}: needs numeric frequency_hz and real_part_per_s columns ({exc!r})'
            raise CeaError(msg) from exc
    else:
        doc = yaml.safe_load(text)
        node = doc.get('baseline', doc) if isinstance(doc, dict) else None
        vals = node.get('unstable_modes_hz') if isinstance(node, dict) else None
        if not isinstance(vals, list):
            msg = f'{path}: no unstable_modes_hz list (top level or under baseline:)'
            raise CeaError(msg)
        out = [float(v) for v in vals]
    if not out or not all(math.isfinite(f) and f > 0 for f in out):
        msg = f'{path}: no positive unstable mode frequency'
        raise CeaError(msg)
    return sorted(out)
