"""Default sweep grid of the CEA tables and the default table's location."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from bench_config import config_path

# Covers the bench (0-10 bar, 0-400 rpm), the thesis's friction range and disc temperatures of a campaign.
DEFAULT_AXES: dict[str, list[float]] = {
    'pressure_bar': [float(v) for v in np.round(np.arange(0.5, 10.01, 0.25), 6)],
    'speed_rpm': [0.0, 400.0],  # the baseline has no speed term (gyroscopic terms are an effect)
    'mu': [0.2, 0.3, 0.4, 0.5, 0.6],
    'disc_temperature_c': [20.0, 35.0, 60.0, 100.0],
}


def default_table_path() -> Path:
    """config/cea/tables/baseline.npz: the table the predictor node loads by default."""
    return config_path('cea', 'tables', 'baseline.npz')


def parse_axis(text: str) -> list[float]:
    """Parse 'START:STOP:STEP' (inclusive) or 'V1,V2,...' into a list of floats."""
    text = text.strip()
    if ':' in text:
        parts = [float(p) for p in text.split(':')]
        if len(parts) != 3 or parts[2] <= 0 or parts[1] < parts[0]:
            msg = f'axis {text!r} is not START:STOP:STEP with STEP > 0 and STOP >= START'
            raise ValueError(msg)
        start, stop, step = parts
        n = int(np.floor((stop - start) / step + 1e-9)) + 1
        return [float(v) for v in np.round(start + step * np.arange(n), 9)]
    return [float(v) for v in text.split(',') if v.strip()]
