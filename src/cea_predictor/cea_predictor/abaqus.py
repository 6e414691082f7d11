"""Import Abaqus complex eigenvalue results (the .dat table of *COMPLEX FREQUENCY) into CEA tables.

What is read: the block headed 'C O M P L E X   E I G E N V A L U E   O U T P U T' of an Abaqus/Standard
.dat file, whose rows are

    MODE NO   EIGENVALUE REAL   EIGENVALUE IMAGINARY   FREQUENCY (CYCLES/TIME)   DAMPING RATIO

(some releases add the frequency in RAD/TIME before CYCLES/TIME; both are accepted). The imaginary part is in
rad/time and the real part in 1/time: with the model in seconds they are 1/s and rad/s. Abaqus's damping ratio
(-2 Re / |Im|) is not used: the table's damping ratio is recomputed as -Re / |lambda| like the engine's.
Mode shapes are not in that table, so modes are labelled 'abaqus' and their disc participation is NaN.

A manifest CSV says which operating point each .dat file holds:
    file,pressure_bar,speed_rpm,mu,disc_temperature_c
    run_4bar.dat,4.0,45,0.4,35
(relative file paths are taken from the manifest's directory). The points must fill a full grid.
"""

from __future__ import annotations

import csv
import datetime as dt
import math
import re
from pathlib import Path

import numpy as np

from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import CeaResult, Mode
from cea_predictor.errors import CeaError
from cea_predictor.table import AXES, CeaTable, git_revision, table_from_results

HEADER = re.compile(r'C\s*O\s*M\s*P\s*L\s*E\s*X\s+E\s*I\s*G\s*E\s*N\s*V\s*A\s*L\s*U\s*E\s+O\s*U\s*T\s*P\s*U\s*T')
NUMBER = re.compile(r'^[-+]?(\d+\.?\d*|\.\d+)([eEdD][-+]?\d+)?$')


def read_dat(path: str | Path) -> list[tuple[int, float, float]]:
    """(mode number, real part [1/s], imaginary part [rad/s]) of every row of the complex eigenvalue table(s)."""
    path = Path(path)
    try:
        lines = path.read_text(errors='replace').splitlines()
    except OSError as exc:
        msg = f'cannot read Abaqus file {path}: {exc}'
        raise CeaError(msg) from exc
    rows: list[tuple[int, float, float]] = []
    in_block = False
    seen_block = False
    for lineno, line in enumerate(lines, 1):
        if HEADER.search(line):
            in_block, seen_block = True, True
            continue
        if not in_block:
            continue
        tokens = line.split()
        if not tokens:
            continue
        if all(NUMBER.match(t) for t in tokens):
            if len(tokens) not in (5, 6):
                msg = f'{path}:{lineno}: expected 5 or 6 numbers in a complex eigenvalue row, got {len(tokens)}'
                raise CeaError(msg)
            values = [float(t.replace('D', 'E').replace('d', 'e')) for t in tokens]
            rows.append((int(values[0]), values[1], values[2]))
        elif rows:
            in_block = False  # the first non-numeric line after the rows ends the table
    if not seen_block:
        msg = f'{path}: no COMPLEX EIGENVALUE OUTPUT table found'
        raise CeaError(msg)
    if not rows:
        msg = f'{path}: the COMPLEX EIGENVALUE OUTPUT table has no rows'
        raise CeaError(msg)
    return rows


def result_from_dat(path: str | Path, conditions: OperatingConditions) -> CeaResult:
    """The modes of one .dat file as an engine-like result (positive frequencies, sorted)."""
    modes = []
    for _, real, imag in read_dat(path):
        freq = abs(imag) / (2.0 * math.pi)
        if freq <= 0.0:
            continue
        mag = math.hypot(real, imag)
        modes.append(Mode(freq, real, -real / mag, 'abaqus', math.nan))
    modes.sort(key=lambda m: m.frequency_hz)
    return CeaResult(conditions, tuple(modes))


def import_manifest(manifest: str | Path) -> CeaTable:
    """Build a CEA table from a manifest CSV of Abaqus .dat files (format in the module docstring)."""
    manifest = Path(manifest)
    try:
        with manifest.open(newline='') as fh:
            rows = list(csv.DictReader(fh))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        msg = f'cannot read manifest {manifest}: {exc}'
        raise CeaError(msg) from exc
    need = ['file', *[n for n, _ in AXES]]
    if not rows or any(k not in rows[0] for k in need):
        msg = f'{manifest}: manifest needs the columns {need}'
        raise CeaError(msg)
    points: dict[tuple[float, ...], Path] = {}
    for i, row in enumerate(rows, 2):
        try:
            key = tuple(float(row[n]) for n, _ in AXES)
        except ValueError:
            msg = f'{manifest}:{i}: non-numeric operating point {[row[n] for n, _ in AXES]}'
            raise CeaError(msg) from None
        if key in points:
            msg = f'{manifest}:{i}: operating point {key} appears twice'
            raise CeaError(msg)
        f = Path(row['file'])
        points[key] = f if f.is_absolute() else manifest.parent / f
    axes = {n: sorted({k[j] for k in points}) for j, (n, _) in enumerate(AXES)}
    grid = [
        (p, s, u, t)
        for p in axes['pressure_bar']
        for s in axes['speed_rpm']
        for u in axes['mu']
        for t in axes['disc_temperature_c']
    ]
    missing = [g for g in grid if g not in points]
    if missing:
        msg = f'{manifest}: the points do not fill a grid; missing e.g. {missing[0]} ({len(missing)} missing)'
        raise CeaError(msg)
    results = [result_from_dat(points[g], OperatingConditions(*g)) for g in grid]
    meta = {
        'source': 'abaqus',
        'created_utc': dt.datetime.now(dt.UTC).isoformat(timespec='seconds'),
        'git_revision': git_revision(),
        'manifest': str(manifest),
        'files': {str(points[g]): list(g) for g in grid},
        'pad_set': 'unknown',
        'slot': 'unknown',
        'effects': {},
        'model': {'path': 'abaqus', 'sha256': '', 'parameters': {}},
        'default_mu': 0.4 if 0.4 in axes['mu'] else float(np.median(axes['mu'])),
    }
    return table_from_results(results, axes, meta)
