"""The analysis tables: events.csv (microphone), vibration_events.csv (accelerometer), runs.csv, summary.json."""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, TypeVar

from squeal_detector.errors import DetectorError
from squeal_detector.offline.analysis import RecordingAnalysis
from squeal_detector.offline.header import TestHeader
from squeal_detector.offline.matrices import Tone
from squeal_detector.offline.occurrence import occurrence_summary
from squeal_detector.offline.runs import EventRow, RunRow

EVENT_COLUMNS = (
    'source',
    'channel',
    'start_s',
    'end_s',
    'frequency_hz',
    'peak_spl_dba',
    'peak_spl_db',
    'prominence_db',
    'harmonic_order',
    'pressure_bar',
    'speed_rpm',
    'disc_temperature_c',
    'run_id',
    'step_index',
    # beyond the fixed interface:
    'fundamental_hz',
    'frequency_min_hz',
    'frequency_max_hz',
    'duration_s',
    'confirmed',
    'clipped',
    'event_id',
    'pressure_at_peak_bar',
    'speed_at_peak_rpm',
    'disc_temperature_at_peak_c',
)
"""events.csv columns: the fixed ones first (shared with the gap diagnosis), then the detector's extras.

pressure_bar, speed_rpm and disc_temperature_c are the medians over the event's time inside its application's
hold; the *_at_peak_* columns are the instantaneous values at the event's peak level."""
RUN_COLUMNS = (
    'source',
    'run_id',
    'step_index',
    'start_s',
    'end_s',
    'pressure_bar',
    'speed_rpm',
    'disc_temperature_c',
    'squeal',
    'n_events',
    'max_spl_dba',
    'squeal_frequencies_hz',
    'pressure_setpoint_bar',
    'speed_setpoint_rpm',
    'outcome',
    'data_lost_s',
)
"""runs.csv columns: the fixed ones, then the squeal frequencies (';'-separated), the step's setpoints, the
outcome of an aborted application (STOPPED, FAULT, CUT_SHORT and why; empty when it ran its course) and the
seconds of it lost to damaged data (0: all of it was analysed)."""


def _num(value: float, digits: int) -> str:
    """A number for a CSV cell; empty where unknown (NaN)."""
    return '' if value is None or not math.isfinite(value) else f'{value:.{digits}f}'


def event_cells(row: EventRow) -> list[str]:
    """The cells of one events.csv row."""
    e = row.event
    op = row.point
    peak = e.operating_point
    return [
        row.source,
        e.channel,
        _num(row.start_s, 3),
        _num(row.end_s, 3),
        _num(e.frequency_hz, 2),
        _num(e.peak_spl_dba, 2),
        _num(e.peak_spl_db, 2),
        _num(e.prominence_db, 1),
        str(e.harmonic_order),
        _num(op.pressure_bar, 3),
        _num(op.speed_rpm, 2),
        _num(op.disc_temperature_c, 2),
        row.run_id,
        '' if row.step_index < 0 else str(row.step_index),
        _num(e.fundamental_hz, 2),
        _num(e.frequency_min_hz, 2),
        _num(e.frequency_max_hz, 2),
        _num(e.duration_s, 3),
        str(int(e.confirmed)),
        str(int(e.clipped)),
        str(e.event_id),
        _num(peak.pressure_bar, 3),
        _num(peak.speed_rpm, 2),
        _num(peak.disc_temperature_c, 2),
    ]


def write_events_csv(path: Path, rows: Sequence[EventRow]) -> Path:
    """Write events (one row each) in EVENT_COLUMNS."""
    with path.open('w', newline='') as f:
        w = csv.writer(f)
        w.writerow(EVENT_COLUMNS)
        for r in rows:
            w.writerow(event_cells(r))
    return path


def write_runs_csv(path: Path, rows: Sequence[RunRow]) -> Path:
    """Write brake applications (one row each, silent ones included) in RUN_COLUMNS."""
    with path.open('w', newline='') as f:
        w = csv.writer(f)
        w.writerow(RUN_COLUMNS)
        for r in rows:
            w.writerow(
                [
                    r.source,
                    r.run_id,
                    str(r.step_index),
                    _num(r.start_s, 3),
                    _num(r.end_s, 3),
                    _num(r.pressure_bar, 3),
                    _num(r.speed_rpm, 2),
                    _num(r.disc_temperature_c, 2),
                    str(int(r.squeal)),
                    str(r.n_events),
                    _num(r.max_spl_dba, 2),
                    ';'.join(f'{f:.1f}' for f in r.squeal_frequencies_hz),
                    _num(r.pressure_setpoint_bar, 3),
                    _num(r.speed_setpoint_rpm, 2),
                    r.outcome,
                    _num(r.data_lost_s, 3),
                ]
            )
    return path


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def recording_summary(analysis: RecordingAnalysis, runs: Sequence[RunRow]) -> dict[str, Any]:
    """The summary.json entry of one recording."""
    sound = analysis.sound_events
    return {
        'source': analysis.source,
        'path': analysis.path,
        't0_s': analysis.t0_s,
        'duration_s': analysis.duration_s,
        'analysis_wall_s': analysis.elapsed_s,
        'x_real_time': _finite(analysis.duration_s / analysis.elapsed_s) if analysis.elapsed_s > 0 else None,
        'channels': {name: vars(st) for name, st in analysis.channels.items()},
        'events': len(sound),
        'squeals': sum(1 for e in sound if e.is_squeal),
        'harmonics': sum(1 for e in sound if not e.is_squeal),
        'confirmed': sum(1 for e in sound if e.confirmed),
        'vibration_events': len(analysis.vibration_events),
        'applications': sum(1 for r in runs if not r.aborted),
        'applications_with_squeal': sum(1 for r in runs if r.squeal and not r.aborted),
        'aborted_applications': sum(1 for r in runs if r.aborted),
        'metadata': analysis.metadata,
        'damage': [vars(d) for d in analysis.damage],
    }


def write_summary_json(
    path: Path,
    analyses: Sequence[RecordingAnalysis],
    runs: Sequence[RunRow],
    failures: Sequence[tuple[str, str]],
    files: Sequence[str],
    *,
    header: TestHeader | None = None,
    spectrogram_db_range: tuple[float, float] | None = None,
) -> dict[str, Any]:
    """Write summary.json: header, settings, per-recording summaries, the occurrence summary, failures and files."""
    per_source: dict[str, list[RunRow]] = {}
    for r in runs:
        per_source.setdefault(r.source, []).append(r)
    settings = analyses[0].settings.to_mapping() if analyses else {}
    data = {
        'format': 'brake_bench analysis 1',
        'header': (header or TestHeader()).to_dict(),
        'spectrogram_db_range': list(spectrogram_db_range) if spectrogram_db_range else None,
        'level_references': {
            'sound': '20 uPa (dB), dB(A) IEC 61672',
            'vibration': (f'{settings.get("vibration_reference_m_s2", 1.0):g} m/s^2'),
        },
        'times': 'start_s/end_s are seconds from the start of each recording (its t0_s)',
        'settings': settings,
        'recordings': [recording_summary(a, per_source.get(a.source, [])) for a in analyses],
        'occurrence': occurrence_summary(runs),
        'failed': [{'input': name, 'error': err} for name, err in failures],
        'files': list(files),
    }
    data = _clean(data)
    path.write_text(json.dumps(data, indent=2, allow_nan=False))
    return data


def _clean(value: Any) -> Any:
    """JSON-ready: NaN and inf become null, numpy scalars plain numbers, tuples lists."""
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    if hasattr(value, 'item') and not isinstance(value, str):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


# Reading the tables back: the one reader of events.csv and runs.csv, strict (every rule below is checked).
# Its rules: every required column in the header; a required cell filled and finite; an optional cell empty
# (its default) or a number; a frequency > 0; a ';'-list of numbers in a list cell. The gap diagnosis, the
# campaign report and the HTML report read through it alike.


@dataclass(frozen=True)
class EventRecord:
    """One row of events.csv, its fixed columns: a squeal event, its operating point and brake application."""

    source: str
    channel: str
    start_s: float
    end_s: float
    frequency_hz: float
    peak_spl_dba: float  # NaN: not A-weighted (an accelerometer's event)
    harmonic_order: int = 1  # 1 (or 0): a fundamental; >= 2: a harmonic of another event's tone
    run_id: str = ''
    step_index: int = -1  # -1: not assigned to a brake application
    peak_spl_db: float = math.nan
    prominence_db: float = math.nan
    pressure_bar: float = math.nan
    speed_rpm: float = math.nan
    disc_temperature_c: float = math.nan

    @property
    def is_fundamental(self) -> bool:
        """A squeal tone of its own, not a harmonic (harmonic_order <= 1)."""
        return self.harmonic_order <= 1


@dataclass(frozen=True)
class RunRecord:
    """One row of runs.csv, its fixed columns: a brake application's identity, time span and operating point."""

    source: str
    run_id: str
    step_index: int
    start_s: float
    end_s: float
    pressure_bar: float
    speed_rpm: float
    disc_temperature_c: float


RecordT = TypeVar('RecordT')
REQUIRED = None
"""Default of a field that must be present, as a column and in every row."""
EVENT_TEXTS: dict[str, str | None] = {'source': REQUIRED, 'channel': '', 'run_id': ''}
EVENT_NUMBERS: dict[str, float | None] = {
    'start_s': REQUIRED,
    'end_s': REQUIRED,
    'frequency_hz': REQUIRED,
    'peak_spl_dba': math.nan,
    'harmonic_order': 1.0,
    'step_index': -1.0,
    'peak_spl_db': math.nan,
    'prominence_db': math.nan,
    'pressure_bar': math.nan,
    'speed_rpm': math.nan,
    'disc_temperature_c': math.nan,
}
EVENT_HEADER = ('source', 'start_s', 'end_s', 'frequency_hz', 'peak_spl_dba')
"""Columns every events.csv has."""
RUN_TEXTS: dict[str, str | None] = {'source': REQUIRED, 'run_id': REQUIRED}
RUN_NUMBERS: dict[str, float | None] = {
    'step_index': REQUIRED,
    'start_s': REQUIRED,
    'end_s': REQUIRED,
    'pressure_bar': REQUIRED,
    'speed_rpm': REQUIRED,
    'disc_temperature_c': REQUIRED,
}
RUN_OPERATING_POINT = ('pressure_bar', 'speed_rpm', 'disc_temperature_c')
"""A run's operating point, empty in runs.csv where the recording had none: optional for the reports."""
INTEGER_FIELDS = ('harmonic_order', 'step_index', 'n_events')
RUN_RECORD_COLUMNS = RUN_COLUMNS[: RUN_COLUMNS.index('disc_temperature_c') + 1]
"""A run's identity, span and operating point: the leading columns of runs.csv, the fields of RunRecord."""
RUN_ROW_NUMBERS = {
    'n_events': -1.0,  # absent: counted from squeal_frequencies_hz
    'max_spl_dba': math.nan,
    'pressure_setpoint_bar': math.nan,
    'speed_setpoint_rpm': math.nan,
    'data_lost_s': 0.0,
}
"""The columns of runs.csv beyond the fixed ones that the reports read into RunRow, with their defaults."""


def read_event_records(path: Path) -> list[EventRecord]:
    """The events of an events.csv (of `analyze` or `sim campaign`); DetectorError naming file, line and field.

    Required: source, start_s, end_s and frequency_hz (> 0) in every row, and a peak_spl_dba column (empty for
    an accelerometer's event); the other fixed columns may be absent or empty (their defaults); every number
    given must parse.
    """
    return [record for record, _row in _event_rows(path)]


def _event_rows(path: Path) -> list[tuple[EventRecord, dict[str, str]]]:
    return [
        (EventRecord(**_fields(row, path, line, EVENT_TEXTS, EVENT_NUMBERS, positive=('frequency_hz',))), row)
        for line, row in _read_rows(path, EVENT_HEADER)
    ]


def read_run_records(
    path: Path,
    record: type[RecordT],
    *,
    texts: Mapping[str, str] | None = None,
    numbers: Mapping[str, float] | None = None,
    optional: Sequence[str] = (),
    lists: Sequence[str] = (),
) -> list[RecordT]:
    """The brake applications of a runs.csv as `record`s (RunRecord, or a dataclass with more columns).

    The fixed columns (RUN_RECORD_COLUMNS) must all be present and filled, numbers finite, except the
    `optional` ones, which may be empty (NaN). `texts` and `numbers` are the record's further columns
    with their defaults (used where a column is absent or a cell empty); `lists` its ';'-separated number
    columns (absent or empty: ()). DetectorError names file, line, field.
    """
    optional_set = set(optional)
    texts_all = {**RUN_TEXTS, **(texts or {})}
    numbers_all: dict[str, float | None] = {
        **{k: (math.nan if k in optional_set else v) for k, v in RUN_NUMBERS.items()},
        **(numbers or {}),
    }
    return [
        record(**_fields(row, path, line, texts_all, numbers_all, lists=lists))
        for line, row in _read_rows(path, RUN_RECORD_COLUMNS)
    ]


def read_runs_csv(path: Path) -> list[RunRow]:
    """The brake applications of a runs.csv (of `analyze` or `sim campaign`) as RunRows, by the one reader.

    The operating point may be empty (NaN); an absent n_events is the number of squeal frequencies. The outcome
    of an aborted application and the data lost in it are read, so that readers can leave it out as the summary
    does.
    """
    rows = read_run_records(
        path,
        RunRow,
        texts={'outcome': ''},
        numbers=RUN_ROW_NUMBERS,
        optional=RUN_OPERATING_POINT,
        lists=('squeal_frequencies_hz',),
    )
    return [r if r.n_events >= 0 else replace(r, n_events=len(r.squeal_frequencies_hz)) for r in rows]


def read_squeals_csv(path: Path) -> list[Tone]:
    """The squeals (fundamentals with a level) of an events.csv (of `analyze` or `sim campaign`), by the one reader."""
    return [
        Tone(
            e.source,
            e.run_id,
            e.step_index,
            e.frequency_hz,
            e.peak_spl_dba,
            e.start_s,
            e.end_s,
            e.pressure_bar,
            e.speed_rpm,
            e.disc_temperature_c,
            row.get('confirmed', '') == '1',
        )
        for e, row in _event_rows(path)
        if e.is_fundamental and math.isfinite(e.peak_spl_dba)
    ]


def _fields(
    row: Mapping[str, str],
    path: Path,
    line: int,
    texts: Mapping[str, str | None],
    numbers: Mapping[str, float | None],
    positive: Sequence[str] = (),
    lists: Sequence[str] = (),
) -> dict[str, Any]:
    """One CSV row as dataclass keyword arguments: text fields (empty -> default) and checked numbers."""
    out: dict[str, Any] = {
        name: (row[name] if default is None else row.get(name) or default) for name, default in texts.items()
    }
    for name, default in numbers.items():
        value = _cell(row, name, path, line, default=default, positive=name in positive)
        out[name] = int(value) if name in INTEGER_FIELDS else value
    for name in lists:
        out[name] = _number_list(row, name, path, line)
    return out


def _number_list(row: Mapping[str, str], name: str, path: Path, line: int) -> tuple[float, ...]:
    """A ';'-separated list of numbers (empty or absent: ())."""
    items = [t.strip() for t in (row.get(name) or '').split(';') if t.strip()]
    try:
        return tuple(float(t) for t in items)
    except ValueError:
        msg = f'{str(path)!r} line {line}: field {name!r} = {row.get(name)!r} is not a ;-separated list of numbers'
        raise DetectorError(msg) from None


def _read_rows(path: Path, required: Sequence[str]) -> list[tuple[int, dict[str, str]]]:
    """The rows of a CSV file with their line numbers; every `required` column must be in its header."""
    path = Path(path)
    try:
        with path.open(newline='') as f:
            reader = csv.DictReader(f)
            header = reader.fieldnames or []
            missing = [c for c in required if c not in header]
            if missing:
                msg = f'{str(path)!r} lacks column(s) {missing} (has {header})'
                raise DetectorError(msg)
            return [(i + 2, row) for i, row in enumerate(reader)]
    except OSError as exc:
        msg = f'cannot read {str(path)!r}: {exc}'
        raise DetectorError(msg) from exc
    except (UnicodeDecodeError, csv.Error) as exc:
        msg = f'{str(path)!r} is not a text CSV table: {exc}'
        raise DetectorError(msg) from exc


def _cell(
    row: Mapping[str, str], name: str, path: Path, line: int, *, default: float | None = None, positive: bool = False
) -> float:
    """A numeric cell: empty -> `default` (None: required), else a number (finite when required, > 0 if positive)."""
    text = (row.get(name) or '').strip()
    if not text:
        if default is None:
            msg = f'{str(path)!r} line {line}: field {name!r} is empty'
            raise DetectorError(msg)
        return default
    try:
        value = float(text)
    except ValueError:
        msg = f'{str(path)!r} line {line}: field {name!r} = {text!r} is not a number'
        raise DetectorError(msg) from None
    if default is None and not math.isfinite(value):
        msg = f'{str(path)!r} line {line}: field {name!r} = {text!r} is not finite'
        raise DetectorError(msg)
    if positive and not value > 0:
        msg = f'{str(path)!r} line {line}: field {name!r} = {text!r} must be > 0'
        raise DetectorError(msg)
    return value
