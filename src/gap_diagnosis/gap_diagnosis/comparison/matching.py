"""One-to-one matching of predicted unstable modes to measured squeal tones within a frequency tolerance.

Default tolerance: 5 % of the predicted frequency (176 Hz at 3,514 Hz). Why: the thesis's FE model
holds its component frequencies within 5 % of the EMA; the eight measured pads spread ~200 Hz
(production scatter, +-100 Hz about the mean = 2.7 % at 3.7 kHz); and the thesis itself pairs its
3,514 Hz CEA mode with the 3,400 Hz squeal (3.3 %). A tighter tolerance would call the thesis's own
accepted match a miss plus a false alarm; a wider one (> 7 %) would let the 3,786 Hz clip mode
claim a 3,514 Hz tone's neighbours. The frequency error of matched pairs is reported separately,
so a shift inside the tolerance is still measured.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

from gap_diagnosis.errors import GapError

DEFAULT_TOLERANCE_REL = 0.05
_FORBIDDEN = 1.0e6


def match(
    predicted_hz: np.ndarray, measured_hz: np.ndarray, tolerance_rel: float = DEFAULT_TOLERANCE_REL
) -> tuple[np.ndarray, np.ndarray]:
    """Pair predicted and measured frequencies one to one, most pairs first, then least total |error|.

    A pair is allowed when |measured - predicted| <= tolerance_rel * predicted.
    Returns (predicted indices, measured indices) of the matched pairs.
    """
    if not 0 < tolerance_rel < 1:
        msg = f'tolerance_rel={tolerance_rel!r} must lie in (0, 1)'
        raise GapError(msg)
    p = np.asarray(predicted_hz, dtype=float)
    m = np.asarray(measured_hz, dtype=float)
    if p.size == 0 or m.size == 0:
        empty = np.zeros(0, dtype=int)
        return empty, empty
    diff = np.abs(m[None, :] - p[:, None])
    allowed = diff <= tolerance_rel * p[:, None]
    if not allowed.any():
        empty = np.zeros(0, dtype=int)
        return empty, empty
    cost = np.where(allowed, diff / (tolerance_rel * p[:, None]), _FORBIDDEN)
    rows, cols = linear_sum_assignment(cost)
    keep = allowed[rows, cols]
    return rows[keep], cols[keep]
