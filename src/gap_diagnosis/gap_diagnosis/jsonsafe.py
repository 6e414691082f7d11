"""Plain JSON values for gap.json and the validation files: NaN/inf become null, numpy scalars Python numbers."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np


def json_safe(obj: object) -> object:
    """A copy of obj that json.dumps(allow_nan=False) accepts (dict keys as strings, tuples as lists)."""
    if isinstance(obj, float | np.floating):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, dict):
        return {str(k): json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_safe(v) for v in obj]
    return obj


def json_safe_dict(obj: Mapping[str, object]) -> dict[str, object]:
    """json_safe of a mapping, typed as the dict it returns."""
    return {str(k): json_safe(v) for k, v in obj.items()}
