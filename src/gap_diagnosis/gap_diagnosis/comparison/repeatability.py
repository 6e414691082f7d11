"""The bench's tone-frequency repeatability, measured from the campaign's own repeated applications.

A tone heard again in another application of the same operating cell drifts by the bench's scatter
(pad wear and temperature within the step, STFT resolution). The median distance from each tone to the
nearest tone of another run of its cell is that scatter in Hz: the yardstick for "heard shifted", since
a model's mode farther from its tone than a few repeatabilities is not where the bench hears it.
"""

from __future__ import annotations

import math

import numpy as np

from gap_diagnosis.fitting.holdout import cell_groups
from gap_diagnosis.inputs import Campaign

MIN_REPEAT_TONES = 10
"""Fewer tones with a repeat than this: no repeatability is claimed (NaN)."""


def tone_repeatability_hz(campaign: Campaign, tolerance_rel: float) -> float:
    """Median distance [Hz] from a tone to the nearest tone of another run in its cell (within the tolerance).

    NaN when fewer than MIN_REPEAT_TONES tones have a repeat (a campaign without repeated cells).
    """
    groups = cell_groups(campaign)
    freqs = [np.array([t.frequency_hz for t in tones], dtype=float) for tones in campaign.tones]
    nearest: list[float] = []
    for g in np.unique(groups):
        runs = np.flatnonzero(groups == g)
        if runs.size < 2:
            continue
        for i in runs:
            others = np.concatenate([freqs[j] for j in runs if j != i])
            if others.size == 0:
                continue
            for f in freqs[i]:
                d = float(np.min(np.abs(others - f)))
                if d <= tolerance_rel * f:
                    nearest.append(d)
    return float(np.median(nearest)) if len(nearest) >= MIN_REPEAT_TONES else math.nan
