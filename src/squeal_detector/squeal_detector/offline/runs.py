"""Brake applications: events assigned to run steps, and one row per step, silent ones included."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from squeal_detector.events import SquealEvent
from squeal_detector.offline.analysis import RecordingAnalysis, Step
from squeal_detector.offline.applications import (
    ApplicationSegmentation,
    is_aborted,
    segment_pressure,
    segment_stop_number,
)
from squeal_detector.offline.hold import Hold, event_point, find_hold, median_point
from squeal_detector.operating_point import OperatingPoint

_APPLIED_SHARE = 0.5
"""Operating point of a step: the median over the samples with pressure >= this share of the step's maximum."""


@dataclass(frozen=True)
class EventRow:
    """An event with where it belongs: a row of events.csv."""

    source: str
    event: SquealEvent
    t0_s: float
    run_id: str = ''
    step_index: int = -1
    operating_point: OperatingPoint | None = None
    """Median over the event's time inside its application's hold; None: the one at the peak (event's)."""

    @property
    def point(self) -> OperatingPoint:
        """The event's operating point: in the hold (median) when known, else at its peak."""
        return self.operating_point if self.operating_point is not None else self.event.operating_point

    @property
    def start_s(self) -> float:
        """Start relative to the recording's start [s]."""
        return self.event.start_s - self.t0_s

    @property
    def end_s(self) -> float:
        """End relative to the recording's start [s]."""
        return self.event.end_s - self.t0_s


@dataclass(frozen=True)
class RunRow:
    """A brake application: a row of runs.csv."""

    source: str
    run_id: str
    step_index: int
    start_s: float
    end_s: float
    """Span relative to the recording's start [s]."""
    pressure_bar: float
    speed_rpm: float
    disc_temperature_c: float
    n_events: int
    """Squeals (fundamentals) in the application; harmonics are not counted, nor the same squeal twice when
    several microphones heard it (see `squeals_across_channels`)."""
    max_spl_dba: float
    """Loudest squeal [dB(A)]; NaN when silent."""
    squeal_frequencies_hz: tuple[float, ...] = ()
    pressure_setpoint_bar: float = math.nan
    speed_setpoint_rpm: float = math.nan
    outcome: str = ''
    """How the application ended when it did not run its course (STOPPED, FAULT, CUT_SHORT: why); else empty."""
    data_lost_s: float = 0.0
    """Seconds of the application lost to damaged data (a gap: neither silent nor squealing)."""

    @property
    def squeal(self) -> bool:
        """Whether the application squealed (SAE J2521: a tone >= the onset level)."""
        return self.n_events > 0

    @property
    def aborted(self) -> bool:
        """Whether it was stopped, faulted or cut short (left out of the occurrence statistics by default)."""
        return is_aborted(self.outcome)


_SAME_SQUEAL_TOLERANCE = 0.02
"""Events of different microphones within this relative frequency and overlapping in time are one squeal."""


def squeals_across_channels(events: list[SquealEvent]) -> list[list[SquealEvent]]:
    """Group the events of several microphones into squeals: same tone (2 %), overlapping spans, other channels.

    Each group is one squeal heard on as many channels as it has events; one microphone gives one event a group.
    """
    groups: list[list[SquealEvent]] = []
    for e in sorted(events, key=lambda x: (x.start_s, x.channel)):
        for g in groups:
            if any(o.channel == e.channel for o in g):
                continue
            f = g[0].frequency_hz
            if abs(e.frequency_hz - f) <= _SAME_SQUEAL_TOLERANCE * f and any(
                e.start_s <= o.end_s and o.start_s <= e.end_s for o in g
            ):
                g.append(e)
                break
        else:
            groups.append([e])
    return groups


def _step_of(event: SquealEvent, steps: list[Step]) -> Step | None:
    t = event.peak_time_s
    for s in steps:
        if s.start_s <= t <= s.end_s:
            return s
    return None


def applications(analysis: RecordingAnalysis, segmentation: ApplicationSegmentation | None = None) -> list[Step]:
    """The recording's brake applications: its controller steps, else from the stop number or pressure trace.

    A recording with none of these (an audio file) is one application.
    """
    if analysis.steps:
        return analysis.steps
    t, n = analysis.stop_numbers
    found = segment_stop_number(t, n) if len(t) else []
    if not found:
        t, p = analysis.pressure
        found = segment_pressure(t, p, segmentation) if len(t) else []
    return found or [Step('', 0, analysis.t0_s, analysis.t0_s + analysis.duration_s)]


def holds(analysis: RecordingAnalysis, steps: list[Step]) -> dict[tuple[str, int], Hold | None]:
    """The hold of each brake application (by run_id, step_index), from the recorded pressure trace."""
    t, p = analysis.pressure
    return {(s.run_id, s.step_index): find_hold(t, p, s.start_s, s.end_s) for s in steps}


def event_rows(analysis: RecordingAnalysis, segmentation: ApplicationSegmentation | None = None) -> list[EventRow]:
    """Every event of a recording with its application (by the time of its peak) and its operating point in the hold."""
    rows = []
    steps = applications(analysis, segmentation)
    by_step = holds(analysis, steps)
    for e in analysis.events:
        s = _step_of(e, steps)
        hold = by_step.get((s.run_id, s.step_index)) if s else None
        point = event_point(analysis.operating_points, hold, e.start_s, e.end_s, e.operating_point)
        rows.append(
            EventRow(analysis.source, e, analysis.t0_s, s.run_id if s else '', s.step_index if s else -1, point)
        )
    return rows


def _operating_point(analysis: RecordingAnalysis, start: float, end: float) -> tuple[float, float, float]:
    t, p, v, temp = analysis.operating_points
    sel = (t >= start) & (t <= end)
    if not np.any(sel):
        return math.nan, math.nan, math.nan
    p, v, temp = p[sel], v[sel], temp[sel]
    finite_p = p[np.isfinite(p)]
    if len(finite_p) and np.nanmax(finite_p) > 0.0:
        applied = p >= _APPLIED_SHARE * np.nanmax(finite_p)
        p, v, temp = p[applied], v[applied], temp[applied]

    def med(x: np.ndarray) -> float:
        x = x[np.isfinite(x)]
        return float(np.median(x)) if len(x) else math.nan

    return med(p), med(v), med(temp)


def run_rows(analysis: RecordingAnalysis, segmentation: ApplicationSegmentation | None = None) -> list[RunRow]:
    """One row per brake application (see `applications`), aborted ones with their outcome."""
    sound_ids = {id(e) for e in analysis.sound_events}
    steps = applications(analysis, segmentation)
    by_step = holds(analysis, steps)
    rows = []
    for s in steps:
        inside = [
            e for e in analysis.events if id(e) in sound_ids and e.is_squeal and s.start_s <= e.peak_time_s <= s.end_s
        ]
        squeals = [max(g, key=lambda e: e.peak_spl_dba) for g in squeals_across_channels(inside)]
        hold = by_step[(s.run_id, s.step_index)]
        point = median_point(analysis.operating_points, hold.start_s, hold.end_s) if hold is not None else None
        if point is not None:
            p, v, temp = point.pressure_bar, point.speed_rpm, point.disc_temperature_c
        else:
            p, v, temp = _operating_point(analysis, s.start_s, s.end_s)
        if math.isnan(p):
            p = s.pressure_setpoint_bar
        if math.isnan(v):
            v = s.speed_setpoint_rpm
        rows.append(
            RunRow(
                source=analysis.source,
                run_id=s.run_id,
                step_index=s.step_index,
                start_s=s.start_s - analysis.t0_s,
                end_s=s.end_s - analysis.t0_s,
                pressure_bar=p,
                speed_rpm=v,
                disc_temperature_c=temp,
                n_events=len(squeals),
                max_spl_dba=max((e.peak_spl_dba for e in inside), default=math.nan),
                squeal_frequencies_hz=tuple(sorted(e.frequency_hz for e in squeals)),
                pressure_setpoint_bar=s.pressure_setpoint_bar,
                speed_setpoint_rpm=s.speed_setpoint_rpm,
                outcome=s.outcome if is_aborted(s.outcome) else '',
                data_lost_s=sum(
                    max(0.0, min(d.end_s, s.end_s) - max(d.start_s, s.start_s))
                    for d in analysis.damage
                    if d.lost and math.isfinite(d.start_s) and math.isfinite(d.end_s)
                ),
            )
        )
    return rows


@dataclass(frozen=True)
class RecordingRows:
    """A recording's rows of events.csv and runs.csv (default segmentation), made once per analysis."""

    source: str
    events: list[EventRow]
    runs: list[RunRow]


def recording_rows(analysis: RecordingAnalysis) -> RecordingRows:
    """The recording's event and application rows, made once and kept on the analysis.

    A batch task makes them on its worker, so the process writing the tables only joins them; rows made under
    another source name (an input analysed twice is renamed `name#2`) are made again.
    """
    made = analysis.rows
    if made is None or made.source != analysis.source:
        made = RecordingRows(analysis.source, event_rows(analysis), run_rows(analysis))
        analysis.rows = made
    return made
