"""Brake applications found in the signals when a recording has no controller steps.

A recording made beside the user's own procedure carries no /bench/status; its applications are segmented from
the brake-line pressure (thresholds with hysteresis and a minimum duration) or, when the dyno's stop number is
mapped, from that number. Aborted applications (STOPPED, FAULT, cut short) keep their outcome so the occurrence
statistics can leave them out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from squeal_detector.errors import DetectorError
from squeal_detector.offline.analysis import Step

PRESSURE_RUN_ID = 'pressure'
"""run_id of applications segmented from the pressure trace."""
STOP_NUMBER_RUN_ID = 'stop_number'
"""run_id of applications segmented from the dyno's stop number."""
CUT_SHORT = 'CUT_SHORT'
ABORTED_OUTCOMES = ('STOPPED', 'FAULT', CUT_SHORT)
"""Outcome prefixes of an application that did not run its course."""


@dataclass(frozen=True)
class ApplicationSegmentation:
    """How brake applications are cut out of a pressure trace (bar and seconds of the recording)."""

    on_bar: float = 0.5
    """An application starts when the line pressure rises to this [bar] (the plant's own application threshold)."""
    off_bar: float = 0.3
    """...and ends when it falls below this [bar]; the gap to on_bar is the hysteresis against gauge noise."""
    min_duration_s: float = 0.5
    """A pressure excursion shorter than this is a blip, not an application [s]."""
    cut_short_share: float = 0.5
    """An application lasting under this share of the recording's median application is CUT_SHORT [-]."""

    def __post_init__(self) -> None:
        for name in ('on_bar', 'off_bar', 'min_duration_s', 'cut_short_share'):
            value = getattr(self, name)
            if not math.isfinite(value) or value < 0.0:
                msg = f'application segmentation: {name} = {value} must be a finite number >= 0'
                raise DetectorError(msg)
        if self.off_bar > self.on_bar:
            msg = f'application segmentation: off_bar = {self.off_bar} bar must not exceed on_bar = {self.on_bar} bar'
            raise DetectorError(msg)


def is_aborted(outcome: str) -> bool:
    """Whether an application's outcome says it did not run its course (STOPPED, FAULT, CUT_SHORT)."""
    return outcome.upper().startswith(ABORTED_OUTCOMES)


def segment_pressure(
    times_s: NDArray[np.float64],
    pressure_bar: NDArray[np.float64],
    params: ApplicationSegmentation | None = None,
) -> list[Step]:
    """Applications in a pressure trace: spans from a rise to on_bar until the fall below off_bar.

    NaN samples neither start nor end an application. An application still applied at the trace's end, or much
    shorter than the recording's others, is marked CUT_SHORT.
    """
    p = params if params is not None else ApplicationSegmentation()
    t = np.asarray(times_s, dtype=np.float64)
    x = np.asarray(pressure_bar, dtype=np.float64)
    spans: list[tuple[float, float, bool]] = []
    start: float | None = None
    for ti, xi in zip(t, x, strict=True):
        if not math.isfinite(xi):
            continue
        if start is None and xi >= p.on_bar:
            start = float(ti)
        elif start is not None and xi < p.off_bar:
            spans.append((start, float(ti), False))
            start = None
    if start is not None:
        spans.append((start, float(t[-1]), True))
    spans = [s for s in spans if s[1] - s[0] >= p.min_duration_s]
    full = [b - a for a, b, open_end in spans if not open_end]
    median = float(np.median(full)) if len(full) >= 2 else math.nan
    steps = []
    for k, (a, b, open_end) in enumerate(spans):
        outcome = ''
        if open_end:
            outcome = f'{CUT_SHORT}: the recording ends during the application'
        elif math.isfinite(median) and b - a < p.cut_short_share * median:
            outcome = f'{CUT_SHORT}: {b - a:.2f} s against a median application of {median:.2f} s'
        steps.append(Step(PRESSURE_RUN_ID, k, a, b, outcome=outcome))
    return steps


def segment_stop_number(times_s: NDArray[np.float64], numbers: NDArray[np.float64]) -> list[Step]:
    """Applications from the dyno's stop number: each run of one positive number is one stop (its index)."""
    t = np.asarray(times_s, dtype=np.float64)
    n = np.asarray(numbers, dtype=np.float64)
    steps: list[Step] = []
    current: float | None = None
    start = end = 0.0
    for ti, ni in zip(t, n, strict=True):
        if not math.isfinite(ni):
            continue
        if current is not None and ni != current:
            steps.append(Step(STOP_NUMBER_RUN_ID, int(current), start, end))
            current = None
        if current is None and ni > 0:
            current, start = float(ni), float(ti)
        end = float(ti)
    if current is not None:
        steps.append(Step(STOP_NUMBER_RUN_ID, int(current), start, end))
    return steps
