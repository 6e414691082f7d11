"""Measured campaigns: brake applications (runs) and their squeal tones, read from `brake-bench analyze` tables.

`events.csv` and `runs.csv` have one schema, the detector's (`squeal_detector.offline.tables`: EVENT_COLUMNS,
RUN_COLUMNS; a run's fixed fields are those of `squeal_detector.offline.runs.RunRow`); the campaign simulator
writes the same tables, so that a simulated campaign and a bench campaign enter the diagnosis by one path.
"""

from __future__ import annotations

import csv
import dataclasses
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from gap_diagnosis.errors import GapError
from gap_diagnosis.prediction import OperatingPoint
from squeal_detector.offline.runs import RunRow
from squeal_detector.offline.tables import EVENT_COLUMNS, RUN_COLUMNS

MODEL_RUN_COLUMNS = ('mu', 'pad_set', 'slot')
"""runs.csv columns beyond the detector's that say how to ask the model (written by the simulator)."""
_EVENT_REQUIRED = ('source', 'start_s', 'end_s', 'frequency_hz', 'peak_spl_dba')
_RUN_FIXED = RUN_COLUMNS[: RUN_COLUMNS.index('disc_temperature_c') + 1]
"""A run's identity, span and operating point: the leading columns of runs.csv, all required."""
if tuple(f.name for f in dataclasses.fields(RunRow)[: len(_RUN_FIXED)]) != _RUN_FIXED:
    msg = f'squeal_detector RunRow no longer starts with the runs.csv columns {_RUN_FIXED}'
    raise ImportError(msg)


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


def _run_key(self: Run) -> tuple[str, str, int]:
    """Identity of the brake application: (source, run_id, step_index)."""
    return (self.source, self.run_id, self.step_index)


def _run_point(self: Run) -> OperatingPoint:
    """The operating point at which the model is asked."""
    return OperatingPoint(
        pressure_bar=self.pressure_bar,
        speed_rpm=self.speed_rpm,
        disc_temperature_c=self.disc_temperature_c,
        mu=self.mu,
        pad_set=self.pad_set,
        slot=self.slot,
    )


Run = dataclasses.make_dataclass(
    'Run',
    [(f.name, f.type) for f in dataclasses.fields(RunRow)[: len(_RUN_FIXED)]]
    + [
        ('mu', 'float', field(default=0.4)),
        ('pad_set', 'str', field(default='A')),
        ('slot', 'str', field(default='none')),
    ],
    frozen=True,
    namespace={
        '__doc__': 'One brake application (a row of runs.csv), silent or not: the fixed fields of '
        "squeal_detector's RunRow, then how to ask the model (mu, pad_set, slot).",
        'key': property(_run_key),
        'point': property(_run_point),
    },
)
Run.__module__ = __name__  # picklable as gap_diagnosis.inputs.Run (trials run in worker processes)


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
    band_hz: tuple[float, float] | None = None  # the detector's squeal band, when the data record it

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
    return Campaign(runs=list(runs), events=list(events), tones=tones, n_harmonics=harms, unassigned_events=unassigned)


def _run_by_time(runs: Sequence[Run], e: Event) -> int | None:
    mid = 0.5 * (e.start_s + e.end_s)
    for i, r in enumerate(runs):
        if r.source == e.source and r.start_s <= mid <= r.end_s:
            return i
    return None


_REQUIRED = None
"""Default of a field that must be present."""
_EVENT_TEXT = {'source': _REQUIRED, 'channel': '', 'run_id': ''}
_EVENT_NUMBERS = {
    'start_s': _REQUIRED,
    'end_s': _REQUIRED,
    'frequency_hz': _REQUIRED,
    'peak_spl_dba': _REQUIRED,
    'harmonic_order': 1.0,
    'step_index': -1.0,
    'peak_spl_db': math.nan,
    'prominence_db': math.nan,
    'pressure_bar': math.nan,
    'speed_rpm': math.nan,
    'disc_temperature_c': math.nan,
}
_RUN_TEXT = {'source': _REQUIRED, 'run_id': _REQUIRED, 'pad_set': 'A', 'slot': 'none'}
_RUN_NUMBERS = {
    'step_index': _REQUIRED,
    'start_s': _REQUIRED,
    'end_s': _REQUIRED,
    'pressure_bar': _REQUIRED,
    'speed_rpm': _REQUIRED,
    'disc_temperature_c': _REQUIRED,
    'mu': 0.4,
}
_INTEGERS = ('harmonic_order', 'step_index')


def read_events_csv(path: Path) -> list[Event]:
    """Read an events.csv written by `brake-bench analyze` (or `sim campaign`)."""
    return [
        Event(**_fields(row, path, line, _EVENT_TEXT, _EVENT_NUMBERS, positive=('frequency_hz',)))
        for line, row in _read_csv(path, _EVENT_REQUIRED)
    ]


def read_runs_csv(path: Path) -> list[Run]:
    """Read a runs.csv (one row per brake application, silent ones included)."""
    return [Run(**_fields(row, path, line, _RUN_TEXT, _RUN_NUMBERS)) for line, row in _read_csv(path, _RUN_FIXED)]


def _fields(
    row: dict[str, str],
    path: Path,
    line: int,
    texts: Mapping[str, str | None],
    numbers: Mapping[str, float | None],
    positive: Sequence[str] = (),
) -> dict[str, object]:
    """One CSV row as dataclass keyword arguments: text fields (empty -> default) and checked numbers."""
    out: dict[str, object] = {
        name: (row[name] if default is None else row.get(name) or default) for name, default in texts.items()
    }
    for name, default in numbers.items():
        value = _num(row, name, path, line, default=default, positive=name in positive)
        out[name] = int(value) if name in _INTEGERS else value
    return out


def _write_csv(path: Path, columns: Sequence[str], rows: Iterable[Mapping[str, object]]) -> None:
    """Write rows (column -> cell) under the header `columns`; a column a row lacks stays empty."""
    with path.open('w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=list(columns), restval='', extrasaction='raise')
        w.writeheader()
        w.writerows(rows)


def write_events_csv(path: Path, events: Sequence[Event]) -> None:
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


def write_runs_csv(path: Path, campaign: Campaign) -> None:
    """Write the runs of a campaign in the runs.csv schema of `brake-bench analyze`, plus mu, pad_set, slot."""

    def cells(r: Run, tones: list[Tone]) -> dict[str, object]:
        levels = [t.level_dba for t in tones]
        return {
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
        }

    _write_csv(
        path,
        (*RUN_COLUMNS, *MODEL_RUN_COLUMNS),
        (cells(r, tones) for r, tones in zip(campaign.runs, campaign.tones, strict=True)),
    )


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
            msg = (
                f'{str(ru)!r} not found: the diagnosis needs runs.csv (silent runs are evidence); '
                'run `brake-bench analyze` on the recording first'
            )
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
    except (UnicodeDecodeError, csv.Error) as exc:
        msg = f'{str(path)!r} is not a text CSV table: {exc}'
        raise GapError(msg) from exc


def _num(
    row: dict[str, str], name: str, path: Path, line: int, *, default: float | None = None, positive: bool = False
) -> float:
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
