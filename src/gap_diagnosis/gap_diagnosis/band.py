"""The detector band the predictions are seen through, and the baseline's unstable modes outside it.

A mode the squeal detector cannot report (below SAE J2521's 1.25 kHz, or above the band) is never heard,
so it is no false alarm; it is reported apart.
"""

from __future__ import annotations

import numpy as np

from gap_diagnosis.inputs import MeasuredCampaign
from gap_diagnosis.prediction import J2521_BAND_HZ, InBand


def detector_band(campaign: MeasuredCampaign, band_hz: tuple[float, float] | None) -> tuple[tuple[float, float], str]:
    """The band inside which a predicted unstable mode counts as predicted squeal, and where it came from.

    The configured band first; else the band the measured data record (the detector's settings in
    `brake-bench analyze`'s summary.json); else SAE J2521's 1.25-16 kHz, the squeal detector's default.
    """
    if band_hz is not None:
        return (float(band_hz[0]), float(band_hz[1])), 'config'
    if campaign.band_hz is not None:
        return (float(campaign.band_hz[0]), float(campaign.band_hz[1])), 'measured data'
    return J2521_BAND_HZ, 'SAE J2521 default'


def out_of_band_modes(campaign: MeasuredCampaign, solver: InBand) -> list[dict[str, object]]:
    """The baseline's unstable modes outside the detector band, per mode: never heard, so not false alarms.

    Modes are grouped by label and by frequency (a new group where the sorted frequencies jump by > 10 %).
    """
    found: dict[str, list[float]] = {}
    for r in campaign.runs:
        out = solver.outside(r.point, {})
        for f, label in zip(out.frequency_hz, out.labels, strict=True):
            found.setdefault(label, []).append(float(f))
    low = solver.band_hz[0]
    modes: list[tuple[int, dict[str, object]]] = []  # (runs, mode)
    for label, fs in found.items():
        fs.sort()
        groups = [[fs[0]]]
        for f in fs[1:]:
            if f > 1.1 * groups[-1][-1]:
                groups.append([])
            groups[-1].append(f)
        for g in groups:
            centre = float(np.median(g))
            side = 'below' if centre < low else 'above'
            modes.append((len(g), {'label': label, 'frequency_hz': centre, 'n_runs': len(g), 'side': side}))
    modes.sort(key=lambda m: -m[0])
    return [mode for _, mode in modes]
