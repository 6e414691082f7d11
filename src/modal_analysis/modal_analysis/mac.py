"""The modal assurance criterion between two sets of mode shapes at the same points."""

from __future__ import annotations

import numpy as np

from modal_analysis.errors import EmaError
from modal_analysis.records import Array


def mac_matrix(a: np.ndarray, b: np.ndarray) -> Array:
    """MAC[i, j] = |a_i^H b_j|^2 / (|a_i|^2 |b_j|^2) for shapes as columns of a (points, m) and b (points, n)."""
    a = np.atleast_2d(np.asarray(a, dtype=complex))
    b = np.atleast_2d(np.asarray(b, dtype=complex))
    if a.shape[0] != b.shape[0]:
        msg = f'MAC needs shapes at the same points: {a.shape[0]} points against {b.shape[0]}'
        raise EmaError(msg)
    num = np.abs(a.conj().T @ b) ** 2
    den = np.outer(np.sum(np.abs(a) ** 2, axis=0), np.sum(np.abs(b) ** 2, axis=0))
    with np.errstate(invalid='ignore', divide='ignore'):
        return np.where(den > 0, num / den, 0.0)
