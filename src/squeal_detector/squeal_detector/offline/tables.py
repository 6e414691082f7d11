"""The analysis tables: events.csv (microphone), vibration_events.csv (accelerometer), runs.csv, summary.json."""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from squeal_detector.offline.analysis import RecordingAnalysis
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
)
"""events.csv columns: the fixed ones first (shared with the gap diagnosis), then the detector's extras."""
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
    'data_lost_s',
)
"""runs.csv columns: the fixed ones, then the squeal frequencies (';'-separated), the step's setpoints and the
seconds of it lost to damaged data (0: all of it was analysed)."""


def _num(value: float, digits: int) -> str:
    """A number for a CSV cell; empty where unknown (NaN)."""
    return '' if value is None or not math.isfinite(value) else f'{value:.{digits}f}'


def event_cells(row: EventRow) -> list[str]:
    """The cells of one events.csv row."""
    e = row.event
    op = e.operating_point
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
        'applications': len(runs),
        'applications_with_squeal': sum(1 for r in runs if r.squeal),
        'metadata': analysis.metadata,
        'damage': [vars(d) for d in analysis.damage],
    }


def write_summary_json(
    path: Path,
    analyses: Sequence[RecordingAnalysis],
    runs: Sequence[RunRow],
    failures: Sequence[tuple[str, str]],
    files: Sequence[str],
) -> dict[str, Any]:
    """Write summary.json: settings, per-recording summaries, the occurrence summary, failures and files."""
    per_source: dict[str, list[RunRow]] = {}
    for r in runs:
        per_source.setdefault(r.source, []).append(r)
    settings = analyses[0].settings.to_mapping() if analyses else {}
    data = {
        'format': 'brake_bench analysis 1',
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
