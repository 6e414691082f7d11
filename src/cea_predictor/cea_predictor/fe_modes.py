"""Component natural frequencies from FE modal analyses, to build or check a brake model file.

Abaqus `.dat` (*FREQUENCY step): the table under 'E I G E N V A L U E    O U T P U T' whose rows are
MODE NO, EIGENVALUE, FREQUENCY (RAD/TIME), FREQUENCY (CYCLES/TIME), GENERALIZED MASS[, COMPOSITE MODAL DAMPING];
the CYCLES/TIME column (4th) is read. Nastran `.f06` (SOL 103): the 'R E A L   E I G E N V A L U E S' table with
MODE NO., EXTRACTION ORDER, EIGENVALUE, RADIANS, CYCLES, GENERALIZED MASS, GENERALIZED STIFFNESS; CYCLES (5th) is
read. Modes below RIGID_BODY_HZ (the free-free rigid-body modes) are dropped. Nastran `.op2` needs pyNastran,
whose releases pin numpy < 2 (this workspace runs numpy 2): it is refused with that reason.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from cea_predictor.errors import CeaError

RIGID_BODY_HZ = 10.0
_NUMBER = r'[-+]?(?:\d+\.?\d*|\.\d+)(?:[EeDd][-+]?\d+)?'
_ABAQUS_HEAD = re.compile(r'E\s*I\s*G\s*E\s*N\s*V\s*A\s*L\s*U\s*E\s+O\s*U\s*T\s*P\s*U\s*T')
_NASTRAN_HEAD = re.compile(r'R\s+E\s+A\s+L\s+E\s+I\s+G\s+E\s+N\s+V\s+A\s+L\s+U\s+E\s+S')


def _rows(lines: list[str], start: int, min_cols: int) -> list[list[float]]:
    """Numeric rows after a table header, until the first non-numeric line after data began."""
    rows: list[list[float]] = []
    row = re.compile(rf'^\s*\d+\s+(?:{_NUMBER}\s+){{{min_cols - 2}}}{_NUMBER}')
    for line in lines[start:]:
        if row.match(line):
            rows.append([float(v.replace('D', 'E').replace('d', 'e')) for v in line.split()])
        elif rows and line.strip() and not line.strip().startswith(('MODE', '(', 'NO.', 'ORDER')):
            break
    return rows


def op2_refusal(path: Path) -> str:
    """Why a Nastran .op2 is not read, and what to give instead, in one line."""
    return (
        f'{path}: Nastran .op2 is not read: pyNastran releases (up to 1.4.1) require numpy < 2 and this '
        f'workspace runs numpy {np.__version__}; give the .f06 of the same SOL 103 run instead (its REAL '
        'EIGENVALUES table is read)'
    )


def read_fe_frequencies(path: Path) -> np.ndarray:
    """Elastic natural frequencies [Hz] of an Abaqus .dat or Nastran .f06 modal analysis, ascending."""
    suffix = path.suffix.lower()
    if suffix == '.op2':
        raise CeaError(op2_refusal(path))
    try:
        lines = path.read_text(errors='replace').splitlines()
    except OSError as exc:
        msg = f'{path}: cannot read ({exc})'
        raise CeaError(msg) from exc
    if suffix == '.dat':
        head, col, min_cols, table = _ABAQUS_HEAD, 3, 5, 'EIGENVALUE OUTPUT'
    elif suffix == '.f06':
        head, col, min_cols, table = _NASTRAN_HEAD, 4, 7, 'REAL EIGENVALUES'
    else:
        msg = f'{path}: unknown FE result type {suffix!r} (Abaqus .dat or Nastran .f06)'
        raise CeaError(msg)
    freqs: list[float] = []
    for i, line in enumerate(lines):
        if head.search(line):
            freqs += [r[col] for r in _rows(lines, i + 1, min_cols)]
    if not freqs:
        msg = f'{path}: no {table} table with numeric rows found'
        raise CeaError(msg)
    f = np.array(sorted(set(freqs)))
    return f[f >= RIGID_BODY_HZ]
