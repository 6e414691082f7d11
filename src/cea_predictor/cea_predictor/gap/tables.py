"""Measured campaigns: brake applications (runs) and their squeal tones, read from `brake-bench analyze` tables.

`events.csv` and `runs.csv` have the columns fixed between the detector and the diagnosis; the
campaign simulator writes the same tables so that a simulated campaign and a bench campaign enter the
diagnosis by one path.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cea_predictor.gap.errors import GapError
from cea_predictor.gap.model import OperatingPoint

EVENT_COLUMNS = (
    'source', 'channel', 'start_s', 'end_s', 'frequency_hz', 'peak_spl_dba', 'peak_spl_db', 'prominence_db',
    'harmonic_order', 'pressure_bar', 'speed_rpm', 'disc_temperature_c', 'run_id', 'step_index',
)
RUN_COLUMNS = (
    'source', 'run_id', 'step_index', 'start_s', 'end_s', 'pressure_bar', 'speed_rpm', 'disc_temperature_c',
    'squeal', 'n_events', 'max_spl_dba',
)
_EVENT_REQUIRED = ('source', 'start_s', 'end_s', 'frequency_hz', 'peak_spl_dba')
_RUN_REQUIRED = ('source', 'run_id', 'step_index', 'start_s', 'end_s', 'pressure_bar', 'speed_rpm',
                 'disc_temperature_c')


@dataclass(frozen=True)
class Event:
    """One detected squeal event (a row of events.csv)."""

    source: str
    channel: str
    start_s: float
    end_s: float
    frequency_hz: float
    peak_spl_dba: float
    harmonic_order: int = 1
    run_id: str = ''
    step_index: int = -1
    peak_spl_db: float = math.nan
    prominence_db: float = math.nan
    pressure_bar: float = math.nan
    speed_rpm: float = math.nan
    disc_temperature_c: float = math.nan


@dataclass(frozen=True)
class Run:
    """One brake application (a row of runs.csv), silent or not."""

    source: str
    run_id: str
    step_index: int
    start_s: float
    end_s: float
    pressure_bar: float
    speed_rpm: float
    disc_temperature_c: float
    mu: float = 0.4
    pad_set: str = 'A'
    slot: str = 'none'

    @property
    def key(self) -> tuple[str, str, int]:
        """Identity of the brake application: (source, run_id, step_index)."""
        return (self.source, self.run_id, self.step_index)

    @property
    def point(self) -> OperatingPoint:
        """The operating point at which the model is asked."""
        return OperatingPoint(self.pressure_bar, self.speed_rpm, self.disc_temperature_c, self.mu,
                              self.pad_set, self.slot)


@dataclass(frozen=True)
class Tone:
    """One squeal tone heard in a run: the events of the run merged by frequency."""

    frequency_hz: float
    level_dba: float
    n_events: int


@dataclass
class Campaign:
    """Runs and their measured tones (fundamentals; harmonics are kept apart and not matched)."""

    runs: list[Run]
    events: list[Event]
    tones: list[list[Tone]] = field(default_factory=list)
    n_harmonics: list[int] = field(default_factory=list)
    unassigned_events: int = 0
    band_hz: tuple[float, float] | None = None     # the detector's squeal band, when the data record it

    def __len__(self) -> int:
        return len(self.runs)

    def column(self, name: str) -> np.ndarray:
        """An operating variable of every run as an array (pressure_bar, speed_rpm, disc_temperature_c)."""
        return np.array([getattr(r, name) for r in self.runs], dtype=float)

    def squeal(self) -> np.ndarray:
        """Whether each run had at least one fundamental tone."""
        return np.array([len(t) > 0 for t in self.tones], dtype=bool)

    def subset(self, index: Sequence[int] | np.ndarray) -> Campaign:
        """The campaign restricted to the runs at `index` (events kept for those runs only)."""
        idx = [int(i) for i in np.asarray(index, dtype=int)]
        keys = {self.runs[i].key for i in idx}
        return Campaign(
            runs=[self.runs[i] for i in idx],
            events=[e for e in self.events if (e.source, e.run_id, e.step_index) in keys],
            tones=[self.tones[i] for i in idx],
            n_harmonics=[self.n_harmonics[i] for i in idx],
            band_hz=self.band_hz,
        )


def merge_tones(events: Iterable[Event], tolerance_rel: float) -> tuple[list[Tone], int]:
    """Merge a run's fundamental events into tones (events within `tolerance_rel`/2 of each other are one tone).

    Returns the tones sorted by frequency and the number of harmonic events (order >= 2), which are not tones.
    """
    fundamentals = sorted((e for e in events if e.harmonic_order <= 1), key=lambda e: e.frequency_hz)
    n_harm = sum(1 for e in events if e.harmonic_order > 1)
    groups: list[list[Event]] = []
    for e in fundamentals:
        if groups and e.frequency_hz - groups[-1][-1].frequency_hz <= 0.5 * tolerance_rel * e.frequency_hz:
            groups[-1].append(e)
        else:
            groups.append([e])
    tones = [
        Tone(
            frequency_hz=float(np.median([e.frequency_hz for e in g])),
            level_dba=float(max(e.peak_spl_dba for e in g)),
            n_events=len(g),
        )
        for g in groups
    ]
    return tones, n_harm


def build_campaign(runs: Sequence[Run], events: Sequence[Event], tolerance_rel: float) -> Campaign:
    """Assign events to runs (by run_id/step_index, else by source and time) and merge them into tones."""
    if not runs:
        msg = 'campaign has no runs (runs.csv empty?)'
        raise GapError(msg)
    by_key: dict[tuple[str, str, int], int] = {r.key: i for i, r in enumerate(runs)}
    per_run: list[list[Event]] = [[] for _ in runs]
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
    return Campaign(runs=list(runs), events=list(events), tones=tones, n_harmonics=harms,
                    unassigned_events=unassigned)


def _run_by_time(runs: Sequence[Run], e: Event) -> int | None:
    mid = 0.5 * (e.start_s + e.end_s)
    for i, r in enumerate(runs):
        if r.source == e.source and r.start_s <= mid <= r.end_s:
            return i
    return None


def read_events_csv(path: Path) -> list[Event]:
    """Read an events.csv written by `brake-bench analyze` (or `sim campaign`)."""
    rows = _read_csv(path, _EVENT_REQUIRED)
    events = []
    for line, row in rows:
        events.append(Event(
            source=row['source'],
            channel=row.get('channel', ''),
            start_s=_num(row, 'start_s', path, line),
            end_s=_num(row, 'end_s', path, line),
            frequency_hz=_num(row, 'frequency_hz', path, line, positive=True),
            peak_spl_dba=_num(row, 'peak_spl_dba', path, line),
            harmonic_order=int(_num(row, 'harmonic_order', path, line, default=1.0)),
            run_id=row.get('run_id', '') or '',
            step_index=int(_num(row, 'step_index', path, line, default=-1.0)),
            peak_spl_db=_num(row, 'peak_spl_db', path, line, default=math.nan),
            prominence_db=_num(row, 'prominence_db', path, line, default=math.nan),
            pressure_bar=_num(row, 'pressure_bar', path, line, default=math.nan),
            speed_rpm=_num(row, 'speed_rpm', path, line, default=math.nan),
            disc_temperature_c=_num(row, 'disc_temperature_c', path, line, default=math.nan),
        ))
    return events


def read_runs_csv(path: Path) -> list[Run]:
    """Read a runs.csv (one row per brake application, silent ones included)."""
    rows = _read_csv(path, _RUN_REQUIRED)
    runs = []
    for line, row in rows:
        runs.append(Run(
            source=row['source'],
            run_id=row['run_id'],
            step_index=int(_num(row, 'step_index', path, line)),
            start_s=_num(row, 'start_s', path, line),
            end_s=_num(row, 'end_s', path, line),
            pressure_bar=_num(row, 'pressure_bar', path, line),
            speed_rpm=_num(row, 'speed_rpm', path, line),
            disc_temperature_c=_num(row, 'disc_temperature_c', path, line),
            mu=_num(row, 'mu', path, line, default=0.4),
            pad_set=row.get('pad_set') or 'A',
            slot=row.get('slot') or 'none',
        ))
    return runs


def write_events_csv(path: Path, events: Sequence[Event]) -> None:
    """Write events in the events.csv columns of `brake-bench analyze`."""
    with path.open('w', newline='') as f:
        w = csv.writer(f)
        w.writerow(EVENT_COLUMNS)
        for e in events:
            w.writerow([e.source, e.channel, f'{e.start_s:.3f}', f'{e.end_s:.3f}', f'{e.frequency_hz:.1f}',
                        f'{e.peak_spl_dba:.1f}', f'{e.peak_spl_db:.1f}', f'{e.prominence_db:.1f}',
                        e.harmonic_order, f'{e.pressure_bar:.3f}', f'{e.speed_rpm:.2f}',
                        f'{e.disc_temperature_c:.2f}', e.run_id, e.step_index])


def write_runs_csv(path: Path, campaign: Campaign) -> None:
    """Write the runs of a campaign in the runs.csv columns of `brake-bench analyze` (plus mu, pad_set, slot)."""
    with path.open('w', newline='') as f:
        w = csv.writer(f)
        w.writerow((*RUN_COLUMNS, 'mu', 'pad_set', 'slot'))
        for r, tones in zip(campaign.runs, campaign.tones, strict=True):
            levels = [t.level_dba for t in tones]
            n_events = sum(t.n_events for t in tones)
            w.writerow([r.source, r.run_id, r.step_index, f'{r.start_s:.3f}', f'{r.end_s:.3f}',
                        f'{r.pressure_bar:.3f}', f'{r.speed_rpm:.2f}', f'{r.disc_temperature_c:.2f}',
                        int(bool(tones)), n_events, f'{max(levels):.1f}' if levels else '',
                        f'{r.mu:.3f}', r.pad_set, r.slot])


def read_campaign(paths: Sequence[Path], tolerance_rel: float) -> Campaign:
    """Read one or more analysis directories (each with events.csv and runs.csv) or events.csv files."""
    runs: list[Run] = []
    events: list[Event] = []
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
            msg = (f'{str(ru)!r} not found: the diagnosis needs runs.csv (silent runs are evidence); '
                   'run `brake-bench analyze` on the recording first')
            raise GapError(msg)
        runs.extend(read_runs_csv(ru))
        if ev.is_file():
            events.extend(read_events_csv(ev))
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
        msg = (f'{str(path)!r}: settings squeal_f_min_hz = {settings["squeal_f_min_hz"]!r}, squeal_f_max_hz = '
               f'{settings["squeal_f_max_hz"]!r} are not numbers')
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


def _read_csv(path: Path, required: Sequence[str]) -> list[tuple[int, dict[str, str]]]:
    path = Path(path)
    try:
        with path.open(newline='') as f:
            reader = csv.DictReader(f)
            header = reader.fieldnames or []
            missing = [c for c in required if c not in header]
            if missing:
                msg = f'{str(path)!r} lacks column(s) {missing} (has {header})'
                raise GapError(msg)
            return [(i + 2, row) for i, row in enumerate(reader)]
    except OSError as exc:
        msg = f'cannot read {str(path)!r}: {exc}'
        raise GapError(msg) from exc


def _num(row: dict[str, str], name: str, path: Path, line: int, *, default: float | None = None,
         positive: bool = False) -> float:
    text = (row.get(name) or '').strip()
    if not text:
        if default is None:
            msg = f'{str(path)!r} line {line}: field {name!r} is empty'
            raise GapError(msg)
        return default
    try:
        value = float(text)
    except ValueError:
        msg = f'{str(path)!r} line {line}: field {name!r} = {text!r} is not a number'
        raise GapError(msg) from None
    if default is None and not math.isfinite(value):
        msg = f'{str(path)!r} line {line}: field {name!r} = {text!r} is not finite'
        raise GapError(msg)
    if positive and not value > 0:
        msg = f'{str(path)!r} line {line}: field {name!r} = {text!r} must be > 0'
        raise GapError(msg)
    return value
