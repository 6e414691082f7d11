"""Measured campaigns: brake applications (runs) and their squeal tones, read from `brake-bench analyze` tables.

`events.csv` and `runs.csv` have one schema and one reader, the detector's (`squeal_detector.offline.tables`:
EVENT_COLUMNS, RUN_COLUMNS, read_event_records, read_run_records); the campaign simulator writes the same
tables, so that a simulated campaign and a bench campaign enter the diagnosis by one path.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cea_predictor.conditions import OperatingConditions
from gap_diagnosis.errors import GapError
from squeal_detector.errors import DetectorError
from squeal_detector.offline.applications import is_aborted
from squeal_detector.offline.tables import (
    EVENT_COLUMNS,
    RUN_COLUMNS,
    EventRecord,
    RunRecord,
    read_event_records,
    read_run_records,
)

MODEL_RUN_COLUMNS = ('mu', 'pad_set', 'slot')
"""runs.csv columns beyond the detector's that say how to ask the model (written by the simulator)."""
MODEL_RUN_TEXTS = {'pad_set': 'A', 'slot': 'none', 'outcome': ''}
MODEL_RUN_NUMBERS = {'mu': 0.4}
"""The model columns' defaults where a runs.csv (the bench's) lacks them."""


@dataclass(frozen=True)
class RecordedStep(RunRecord):
    """One brake application (a row of runs.csv), silent or not: its fixed fields, then how to ask the model."""

    mu: float = 0.4
    pad_set: str = 'A'
    slot: str = 'none'
    outcome: str = ''  # empty: ran its course; STOPPED / FAULT / CUT_SHORT and why (runs.csv `outcome`)

    @property
    def aborted(self) -> bool:
        """Whether the application did not run its course (its tones say nothing of the whole hold)."""
        return is_aborted(self.outcome)

    @property
    def key(self) -> tuple[str, str, int]:
        """Identity of the brake application: (source, run_id, step_index)."""
        return (self.source, self.run_id, self.step_index)

    @property
    def point(self) -> OperatingConditions:
        """The operating point at which the model is asked."""
        return OperatingConditions(
            pressure_bar=self.pressure_bar,
            speed_rpm=self.speed_rpm,
            disc_temperature_c=self.disc_temperature_c,
            mu=self.mu,
            pad_set=self.pad_set,
            slot=self.slot,
        )


@dataclass(frozen=True)
class DetectedTone:
    """One squeal tone heard in a run: the events of the run merged by frequency."""

    frequency_hz: float
    level_dba: float
    n_events: int


@dataclass
class MeasuredCampaign:
    """Runs and their measured tones (fundamentals; harmonics are kept apart and not matched)."""

    runs: list[RecordedStep]
    events: list[EventRecord]
    tones: list[list[DetectedTone]] = field(default_factory=list)
    n_harmonics: list[int] = field(default_factory=list)
    unassigned_events: int = 0
    band_hz: tuple[float, float] | None = None  # the detector's squeal band, when the data record it

    def __len__(self) -> int:
        return len(self.runs)

    def column(self, name: str) -> np.ndarray:
        """An operating variable of every run as an array (pressure_bar, speed_rpm, disc_temperature_c)."""
        return np.array([getattr(r, name) for r in self.runs], dtype=float)

    def squeal(self) -> np.ndarray:
        """Whether each run had at least one fundamental tone."""
        return np.array([len(t) > 0 for t in self.tones], dtype=bool)

    def subset(self, index: Sequence[int] | np.ndarray) -> MeasuredCampaign:
        """The campaign restricted to the runs at `index` (events kept for those runs only)."""
        idx = [int(i) for i in np.asarray(index, dtype=int)]
        keys = {self.runs[i].key for i in idx}
        return MeasuredCampaign(
            runs=[self.runs[i] for i in idx],
            events=[e for e in self.events if (e.source, e.run_id, e.step_index) in keys],
            tones=[self.tones[i] for i in idx],
            n_harmonics=[self.n_harmonics[i] for i in idx],
            band_hz=self.band_hz,
        )


def merge_tones(events: Iterable[EventRecord], tolerance_rel: float) -> tuple[list[DetectedTone], int]:
    """Merge a run's fundamental events into tones (events within `tolerance_rel`/2 of each other are one tone).

    Returns the tones sorted by frequency and the number of harmonic events (order >= 2), which are not tones.
    """
    fundamentals = sorted((e for e in events if e.harmonic_order <= 1), key=lambda e: e.frequency_hz)
    n_harm = sum(1 for e in events if e.harmonic_order > 1)
    groups: list[list[EventRecord]] = []
    for e in fundamentals:
        if groups and e.frequency_hz - groups[-1][-1].frequency_hz <= 0.5 * tolerance_rel * e.frequency_hz:
            groups[-1].append(e)
        else:
            groups.append([e])
    tones = [
        DetectedTone(
            frequency_hz=float(np.median([e.frequency_hz for e in g])),
            level_dba=float(max(e.peak_spl_dba for e in g)),
            n_events=len(g),
        )
        for g in groups
    ]
    return tones, n_harm


def build_campaign(
    runs: Sequence[RecordedStep], events: Sequence[EventRecord], tolerance_rel: float
) -> MeasuredCampaign:
    """Assign events to runs (by run_id/step_index, else by source and time) and merge them into tones."""
    if not runs:
        msg = 'campaign has no runs (runs.csv empty?)'
        raise GapError(msg)
    by_key: dict[tuple[str, str, int], int] = {r.key: i for i, r in enumerate(runs)}
    per_run: list[list[EventRecord]] = [[] for _ in runs]
    unassigned = 0
    for e in events:
        i = by_key.get((e.source, e.run_id, e.step_index)) if e.run_id else None
        if i is None:
            i = _run_by_time(runs, e)
        if i is None:
            unassigned += 1
            continue
        per_run[i].append(e)
    tones, harms = [], []
    for evs in per_run:
        t, h = merge_tones(evs, tolerance_rel)
        tones.append(t)
        harms.append(h)
    return MeasuredCampaign(
        runs=list(runs), events=list(events), tones=tones, n_harmonics=harms, unassigned_events=unassigned
    )


def _run_by_time(runs: Sequence[RecordedStep], e: EventRecord) -> int | None:
    mid = 0.5 * (e.start_s + e.end_s)
    for i, r in enumerate(runs):
        if r.source == e.source and r.start_s <= mid <= r.end_s:
            return i
    return None


def read_tables(runs_csv: Path, events_csv: Path | None) -> tuple[list[RecordedStep], list[EventRecord]]:
    """One analysis's runs (every fixed column required) and events, by the detector's one strict reader."""
    try:
        runs = read_run_records(runs_csv, RecordedStep, texts=MODEL_RUN_TEXTS, numbers=MODEL_RUN_NUMBERS)
        events = read_event_records(events_csv) if events_csv is not None else []
    except DetectorError as exc:
        raise GapError(str(exc)) from None
    return runs, events


def _write_csv(path: Path, columns: Sequence[str], rows: Iterable[Mapping[str, object]]) -> None:
    """Write rows (column -> cell) under the header `columns`; a column a row lacks stays empty."""
    with path.open('w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(columns), restval='', extrasaction='raise')
        w.writeheader()
        w.writerows(rows)


def write_events_csv(path: Path, events: Sequence[EventRecord]) -> None:
    """Write events in the events.csv schema of `brake-bench analyze` (the detector-only columns left empty)."""
    _write_csv(
        path,
        EVENT_COLUMNS,
        (
            {
                'source': e.source,
                'channel': e.channel,
                'start_s': f'{e.start_s:.3f}',
                'end_s': f'{e.end_s:.3f}',
                'frequency_hz': f'{e.frequency_hz:.1f}',
                'peak_spl_dba': f'{e.peak_spl_dba:.1f}',
                'peak_spl_db': f'{e.peak_spl_db:.1f}',
                'prominence_db': f'{e.prominence_db:.1f}',
                'harmonic_order': e.harmonic_order,
                'pressure_bar': f'{e.pressure_bar:.3f}',
                'speed_rpm': f'{e.speed_rpm:.2f}',
                'disc_temperature_c': f'{e.disc_temperature_c:.2f}',
                'run_id': e.run_id,
                'step_index': e.step_index,
            }
            for e in events
        ),
    )


def write_runs_csv(
    path: Path, campaign: MeasuredCampaign, setpoints: Sequence[tuple[float, float]] | None = None
) -> None:
    """Write the runs of a campaign in the runs.csv schema of `brake-bench analyze`, plus mu, pad_set, slot.

    setpoints: (pressure [bar], speed [rpm]) the matrix asked of each run, when known (a simulated campaign).
    """
    asked = list(setpoints) if setpoints is not None else [(math.nan, math.nan)] * len(campaign.runs)

    def cells(r: RecordedStep, tones: list[DetectedTone], setpoint: tuple[float, float]) -> dict[str, object]:
        levels = [t.level_dba for t in tones]
        return {
            'pressure_setpoint_bar': '' if math.isnan(setpoint[0]) else f'{setpoint[0]:.3f}',
            'speed_setpoint_rpm': '' if math.isnan(setpoint[1]) else f'{setpoint[1]:.2f}',
            'source': r.source,
            'run_id': r.run_id,
            'step_index': r.step_index,
            'start_s': f'{r.start_s:.3f}',
            'end_s': f'{r.end_s:.3f}',
            'pressure_bar': f'{r.pressure_bar:.3f}',
            'speed_rpm': f'{r.speed_rpm:.2f}',
            'disc_temperature_c': f'{r.disc_temperature_c:.2f}',
            'squeal': int(bool(tones)),
            'n_events': sum(t.n_events for t in tones),
            'max_spl_dba': f'{max(levels):.1f}' if levels else '',
            'squeal_frequencies_hz': ';'.join(f'{t.frequency_hz:.1f}' for t in tones),
            'mu': f'{r.mu:.3f}',
            'pad_set': r.pad_set,
            'slot': r.slot,
            'outcome': r.outcome,
        }

    _write_csv(
        path,
        (*RUN_COLUMNS, *MODEL_RUN_COLUMNS),
        (cells(r, tones, sp) for r, tones, sp in zip(campaign.runs, campaign.tones, asked, strict=True)),
    )


def read_campaign(paths: Sequence[Path], tolerance_rel: float) -> MeasuredCampaign:
    """Read one or more analysis directories (each with events.csv and runs.csv) or events.csv files."""
    runs: list[RecordedStep] = []
    events: list[EventRecord] = []
    bands: list[tuple[float, float]] = []
    for raw in paths:
        p = Path(raw)
        if p.is_dir():
            ev, ru = p / 'events.csv', p / 'runs.csv'
        elif p.name.endswith('events.csv'):
            ev, ru = p, p.with_name(p.name.replace('events.csv', 'runs.csv'))
        elif p.name.endswith('runs.csv'):
            ev, ru = p.with_name(p.name.replace('runs.csv', 'events.csv')), p
        else:
            msg = f'measured input {str(p)!r} is neither an analysis directory nor an events.csv/runs.csv'
            raise GapError(msg)
        if not ru.is_file():
            msg = (
                f'{str(ru)!r} not found: the diagnosis needs runs.csv (silent runs are evidence); '
                'run `brake-bench analyze` on the recording first'
            )
            raise GapError(msg)
        ru_runs, ev_events = read_tables(ru, ev if ev.is_file() else None)
        runs.extend(ru_runs)
        events.extend(ev_events)
        band = read_band(ru.parent / 'summary.json')
        if band is not None:
            bands.append(band)
    keys = [r.key for r in runs]
    if len(set(keys)) != len(keys):
        dup = next(k for k in keys if keys.count(k) > 1)
        msg = f'run {dup!r} appears twice in the measured runs'
        raise GapError(msg)
    campaign = build_campaign(runs, events, tolerance_rel)
    if bands:
        # a mode outside any input's band could not be heard in that input: the band common to all
        campaign.band_hz = (max(b[0] for b in bands), min(b[1] for b in bands))
    return campaign


def read_band(summary_json: Path) -> tuple[float, float] | None:
    """The squeal band [Hz] the detector used, from `brake-bench analyze`'s summary.json (None if not recorded).

    The settings' squeal_f_min_hz / squeal_f_max_hz, the upper end clipped to the Nyquist frequency of the
    recordings' sound channels, as the detector clips it.
    """
    import json

    path = Path(summary_json)
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        msg = f'cannot read {str(path)!r}: {exc}'
        raise GapError(msg) from exc
    settings = data.get('settings') if isinstance(data, dict) else None
    if not isinstance(settings, dict) or 'squeal_f_min_hz' not in settings or 'squeal_f_max_hz' not in settings:
        return None
    try:
        lo, hi = float(settings['squeal_f_min_hz']), float(settings['squeal_f_max_hz'])
    except (TypeError, ValueError):
        msg = (
            f'{str(path)!r}: settings squeal_f_min_hz = {settings["squeal_f_min_hz"]!r}, squeal_f_max_hz = '
            f'{settings["squeal_f_max_hz"]!r} are not numbers'
        )
        raise GapError(msg) from None
    for rec in data.get('recordings') or []:
        for ch in (rec.get('channels') or {}).values():
            rate = ch.get('sample_rate_hz') if isinstance(ch, dict) else None
            if ch.get('kind') == 'sound' and isinstance(rate, int | float) and rate > 0:
                hi = min(hi, 0.5 * float(rate))
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
        msg = f'{str(path)!r}: squeal band {lo}-{hi} Hz (squeal_f_min_hz, squeal_f_max_hz) is not a band'
        raise GapError(msg)
    return lo, hi
