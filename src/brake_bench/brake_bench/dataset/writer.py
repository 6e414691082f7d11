"""Appending analyses to a campaign dataset: one Parquet part per recording and table, the recording's last.

A part is named by the recording's content hash and the settings hash, written to a temporary name and renamed,
and the recordings part goes last: a recording listed in `recordings` has its applications and events whole.
"""

from __future__ import annotations

import datetime as dt
import json
import os
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pyarrow as pa
import pyarrow.parquet as pq

from brake_bench.dataset.hashing import content_hash, settings_hash
from brake_bench.dataset.schema import FORMAT, PARTITIONS, TABLES, table_schema
from brake_bench.errors import BenchError

if TYPE_CHECKING:
    from brake_bench.batch.analysis import AnalysisJob, AnalysisOutcome
    from squeal_detector.offline.analysis import RecordingAnalysis

_NAME = re.compile(r'^[A-Za-z0-9][A-Za-z0-9_.-]*$')
_WALL_CLOCK_S = 946_684_800.0
"""A recording whose first stamp is after 2000-01-01 carries wall-clock time (else simulated or file time)."""


@dataclass(frozen=True)
class Place:
    """Where a recording's rows go: partitions, pad set and the keys of the re-run check."""

    campaign: str
    date: str
    pad_set: str
    recording_hash: str
    settings_hash: str

    @property
    def part_name(self) -> str:
        """The file name of the recording's part in every table."""
        return f'{self.recording_hash[:20]}-{self.settings_hash[:12]}.parquet'

    def folder(self, root: Path, table: str) -> Path:
        """The partition folder of a table."""
        return root / table / f'campaign={self.campaign}' / f'date={self.date}'


def check_name(value: str, what: str) -> str:
    """A partition value: letters, digits, '_', '.', '-' (it names a folder)."""
    if not _NAME.match(value):
        msg = f'{what} {value!r} must be letters, digits, "_", "." or "-" (it names a dataset folder)'
        raise BenchError(msg)
    return value


def check_date(value: str) -> str:
    """A date partition: YYYY-MM-DD."""
    try:
        return dt.date.fromisoformat(value).isoformat()
    except ValueError:
        msg = f'--date {value!r} is not a date YYYY-MM-DD'
        raise BenchError(msg) from None


def write_marker(root: Path) -> None:
    """dataset.json: the format and every table's columns (what tells a dataset folder from others)."""
    root.mkdir(parents=True, exist_ok=True)
    marker = root / 'dataset.json'
    if marker.is_file():
        try:
            fmt = json.loads(marker.read_text()).get('format')
        except (OSError, ValueError) as exc:
            msg = f'{marker}: cannot read: {exc}'
            raise BenchError(msg) from exc
        if fmt != FORMAT:
            msg = f'{marker}: format {fmt!r} is not {FORMAT!r}'
            raise BenchError(msg)
        return
    info = {
        'format': FORMAT,
        'partitions': list(PARTITIONS),
        'tables': {t: [f'{f.name}: {f.type}' for f in table_schema(t)] for t in TABLES},
    }
    marker.write_text(json.dumps(info, indent=2) + '\n')


class DatasetWriter:
    """Appends analysed recordings to the dataset at `root`; knows which ones it holds already."""

    def __init__(self, root: Path, campaign: str | None = None, pad_set: str = 'A', date: str | None = None) -> None:
        self.root = Path(root)
        self.campaign = None if campaign is None else check_name(campaign, '--campaign')
        self.pad_set = check_name(pad_set, '--pad-set')
        self.date = None if date is None else check_date(date)
        write_marker(self.root)
        self._keys: dict[Path, tuple[str, str]] = {}

    def held(self) -> set[tuple[str, str]]:
        """(recording_hash, settings_hash) of every recording in the dataset."""
        from brake_bench.dataset.reader import load_table

        recs = load_table(self.root, 'recordings', columns=['recording_hash', 'settings_hash'])
        return set(zip(recs['recording_hash'], recs['settings_hash'], strict=True))

    def new_jobs(self, jobs: Sequence[AnalysisJob]) -> tuple[list[AnalysisJob], int]:
        """The jobs whose recording is not yet in the dataset with the same settings (and not repeated), skipped."""
        held = self.held()
        new = []
        for job in jobs:
            if not job.path.exists():
                new.append(job)  # the task names it as missing
                continue
            key = (content_hash(job.path), settings_hash(job.detector_options()))
            if key in held:
                continue
            held.add(key)
            self._keys[job.path] = key
            new.append(job)
        return new, len(jobs) - len(new)

    def place(self, job_path: Path, analysis: RecordingAnalysis, options: dict[str, Any]) -> Place:
        """Where a recording goes (partitions from the options, else from the recording)."""
        rec_hash, set_hash = self._keys.get(job_path) or (content_hash(job_path), settings_hash(options))
        campaign = self.campaign
        if campaign is None:
            matrices = sorted({s.matrix for s in analysis.steps if s.matrix})
            campaign = check_name(matrices[0], 'campaign (test matrix name)') if len(matrices) == 1 else 'unnamed'
        date = self.date
        if date is None:
            if analysis.t0_s > _WALL_CLOCK_S:
                stamp = analysis.t0_s
            else:
                stamp = max(p.stat().st_mtime for p in ([job_path] if job_path.is_file() else job_path.rglob('*')))
            date = dt.datetime.fromtimestamp(stamp, dt.UTC).date().isoformat()
        return Place(campaign, date, self.pad_set, rec_hash, set_hash)

    def append(self, outcomes: Sequence[AnalysisOutcome], jobs: Sequence[AnalysisJob]) -> int:
        """Write every analysed outcome's rows; returns the number of recordings added."""
        options = {job.path: job.detector_options() for job in jobs}
        n = 0
        for outcome in outcomes:
            if outcome.analysis is None:
                continue
            opts = options[outcome.path]
            place = self.place(outcome.path, outcome.analysis, opts)
            write_recording(self.root, outcome.analysis, place, opts)
            n += 1
        return n


def write_recording(root: Path, analysis: RecordingAnalysis, place: Place, options: dict[str, Any]) -> None:
    """The applications, events and (last) recordings parts of one analysed recording."""
    from squeal_detector.offline.runs import recording_rows

    made = recording_rows(analysis)
    runs, events = made.runs, made.events
    kinds = {name: st.kind for name, st in analysis.channels.items()}
    common = {
        'pad_set': place.pad_set,
        'recording_hash': place.recording_hash,
        'settings_hash': place.settings_hash,
    }
    app_rows = [{**{c: getattr(r, c) for c in TABLES['applications'] if c not in common}, **common} for r in runs]
    event_table = []
    for row in events:
        values = {'kind': kinds.get(row.event.channel, ''), **common}
        for c in TABLES['events']:
            if c not in values:
                values[c] = _event_value(row, c)
        event_table.append(values)
    sound = analysis.sound_events
    rec_row = {
        'source': analysis.source,
        'path': str(Path(analysis.path).resolve()),
        't0_s': analysis.t0_s,
        'duration_s': analysis.duration_s,
        'applications': len(runs),
        'events': len(events),
        'squeals': sum(1 for e in sound if e.is_squeal),
        'channels': json.dumps({k: vars(v) for k, v in analysis.channels.items()}, sort_keys=True),
        'detector_options': json.dumps(options, sort_keys=True, default=str),
        **common,
    }
    for table, rows in (('applications', app_rows), ('events', event_table), ('recordings', [rec_row])):
        _write_part(place.folder(root, table) / place.part_name, table, rows)


_AT_PEAK = {
    'pressure_at_peak_bar': 'pressure_bar',
    'speed_at_peak_rpm': 'speed_rpm',
    'disc_temperature_at_peak_c': 'disc_temperature_c',
}
"""events columns of the operating point at the event's peak, and the field of that point each one holds."""


def _event_value(row: Any, column: str) -> Any:
    """An events column from the same source as events.csv: the row, its event, its operating point in the hold."""
    if column in _AT_PEAK:
        return getattr(row.event.operating_point, _AT_PEAK[column])
    for obj in (row, row.event, row.point):
        if hasattr(obj, column):
            return getattr(obj, column)
    msg = f'events column {column!r} is on neither EventRow, SquealEvent nor its OperatingPoint'
    raise BenchError(msg)


def _write_part(path: Path, table: str, rows: list[dict[str, Any]]) -> None:
    schema = table_schema(table)
    columns = {f.name: pa.array([_plain(r[f.name]) for r in rows], type=f.type) for f in schema}
    data = pa.table(columns, schema=schema)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f'.{path.name}.tmp')
    pq.write_table(data, tmp)
    os.replace(tmp, path)


def _plain(value: Any) -> Any:
    """Plain values for pyarrow: numpy scalars as Python numbers, tuples as lists."""
    if isinstance(value, tuple):
        return [float(v) for v in value]
    if hasattr(value, 'item') and not isinstance(value, str):
        return value.item()
    return value
