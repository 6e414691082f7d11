"""Squeal occurrence in the spirit of SAE J2521: the share of brake applications that squeal, by band and condition."""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Sequence
from typing import Any

import numpy as np

from squeal_detector.offline.runs import RunRow

THIRD_OCTAVE_CENTRES_HZ = (1250, 1600, 2000, 2500, 3150, 4000, 5000, 6300, 8000, 10000, 12500, 16000)
"""IEC 61260 one-third-octave band centres of the J2521 squeal range."""
LEVEL_CLASSES_DBA = ((70.0, 80.0), (80.0, 90.0), (90.0, 100.0), (100.0, math.inf))


def third_octave_band(frequency_hz: float) -> int | None:
    """The J2521-range one-third-octave band (its nominal centre) holding a frequency, or None outside."""
    for centre in THIRD_OCTAVE_CENTRES_HZ:
        exact = 1000.0 * 10.0 ** (round(10.0 * math.log10(centre / 1000.0)) / 10.0)
        if exact * 10.0 ** (-0.05) <= frequency_hz < exact * 10.0**0.05:
            return centre
    return None


def _bins(values: Sequence[float], width: float) -> list[tuple[float, float]]:
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return []
    lo = math.floor(min(finite) / width) * width
    hi = math.floor(max(finite) / width) * width
    return [(lo + k * width, lo + (k + 1) * width) for k in range(round((hi - lo) / width) + 1)]


def _by_condition(runs: Sequence[RunRow], attr: str, setpoint: str | None, width: float) -> list[dict[str, Any]]:
    """Applications grouped by setpoint when every one has one (the matrix's conditions), else by value bins."""
    if setpoint is not None and runs and all(math.isfinite(getattr(r, setpoint)) for r in runs):
        by_setpoint: dict[float, list[RunRow]] = defaultdict(list)
        for r in runs:
            by_setpoint[round(getattr(r, setpoint), 3)].append(r)
        return [
            {'setpoint': value, 'range': [value, value], **_counts(by_setpoint[value])} for value in sorted(by_setpoint)
        ]
    bins = _bins([getattr(r, attr) for r in runs], width)
    if not bins:
        return []
    lo0 = bins[0][0]
    by_bin: dict[int, list[RunRow]] = defaultdict(list)
    for r in runs:
        value = getattr(r, attr)
        if not math.isfinite(value):
            continue
        k = min(len(bins) - 1, max(0, math.floor((value - lo0) / width)))
        while k > 0 and value < bins[k][0]:
            k -= 1
        while k < len(bins) - 1 and value >= bins[k][1]:
            k += 1
        if bins[k][0] <= value < bins[k][1]:
            by_bin[k].append(r)
    return [{'range': list(bins[k]), **_counts(by_bin[k])} for k in sorted(by_bin)]


def _counts(inside: Sequence[RunRow]) -> dict[str, Any]:
    n = sum(1 for r in inside if r.squeal)
    return {'applications': len(inside), 'applications_with_squeal': n, 'share': _share(n, len(inside))}


def _share(n: int, total: int) -> float:
    return n / total if total else math.nan


def occurrence_summary(
    runs: Sequence[RunRow],
    *,
    pressure_bin_bar: float = 0.5,
    speed_bin_rpm: float = 10.0,
    temperature_bin_c: float = 10.0,
    include_aborted: bool = False,
) -> dict[str, Any]:
    """Share of brake applications with squeal: overall, per band, per level class and per operating condition.

    Bands are one-third octaves of 1.25-16 kHz; conditions are the steps' pressure and speed setpoints (bins of
    the measured values when setpoints are unknown) and bins of disc temperature.
    Each share is (applications with squeal) / (applications) of its group. Aborted applications (STOPPED,
    FAULT, CUT_SHORT) are left out unless include_aborted, and listed apart under 'aborted'.
    """
    aborted = [r for r in runs if r.aborted]
    if not include_aborted:
        runs = [r for r in runs if not r.aborted]
    total = len(runs)
    squealing = [r for r in runs if r.squeal]
    out: dict[str, Any] = {
        'applications': total,
        'applications_with_squeal': len(squealing),
        'share_with_squeal': _share(len(squealing), total),
    }
    by_band = []
    for centre in THIRD_OCTAVE_CENTRES_HZ:
        n = sum(1 for r in runs if any(third_octave_band(f) == centre for f in r.squeal_frequencies_hz))
        by_band.append({'band_centre_hz': centre, 'applications_with_squeal': n, 'share': _share(n, total)})
    out['by_band'] = by_band
    by_level = []
    for lo, hi in LEVEL_CLASSES_DBA:
        n = sum(1 for r in squealing if lo <= r.max_spl_dba < hi)
        by_level.append(
            {'level_dba': [lo, hi if math.isfinite(hi) else None], 'applications': n, 'share': _share(n, total)}
        )
    out['by_level'] = by_level
    conditions = (
        ('by_pressure', 'pressure_bar', 'pressure_setpoint_bar', pressure_bin_bar),
        ('by_speed', 'speed_rpm', 'speed_setpoint_rpm', speed_bin_rpm),
        ('by_temperature', 'disc_temperature_c', None, temperature_bin_c),
    )
    for key, attr, setpoint, width in conditions:
        out[key] = _by_condition(runs, attr, setpoint, width)
    freqs = [f for r in runs for f in r.squeal_frequencies_hz]
    out['squeal_frequencies_hz'] = {'count': len(freqs), 'median': float(np.median(freqs)) if freqs else None}
    out['aborted_included'] = include_aborted
    out['aborted'] = [
        {
            'source': r.source,
            'run_id': r.run_id,
            'step_index': r.step_index,
            'start_s': r.start_s,
            'end_s': r.end_s,
            'squeal': r.squeal,
            'outcome': r.outcome,
        }
        for r in aborted
    ]
    return out
