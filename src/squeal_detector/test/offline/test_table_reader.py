"""The one reader of events.csv and runs.csv: strict rules, typed records, the writer's columns read back."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

from squeal_detector.errors import DetectorError
from squeal_detector.offline.runs import RunRow
from squeal_detector.offline.tables import (
    EVENT_COLUMNS,
    RUN_RECORD_COLUMNS,
    EventRecord,
    RunRecord,
    read_event_records,
    read_run_records,
)

RUN_HEADER = ','.join(RUN_RECORD_COLUMNS)


def test_the_records_hold_the_leading_columns_the_writer_writes():
    """RunRecord is runs.csv's fixed columns, the writer's RunRow starts with them; EventRecord is events.csv's."""
    assert tuple(f.name for f in dataclasses.fields(RunRecord)) == RUN_RECORD_COLUMNS
    assert tuple(f.name for f in dataclasses.fields(RunRow))[: len(RUN_RECORD_COLUMNS)] == RUN_RECORD_COLUMNS
    fixed = EVENT_COLUMNS[: EVENT_COLUMNS.index('step_index') + 1]
    assert {f.name for f in dataclasses.fields(EventRecord)} == set(fixed)


def test_events_read_with_defaults_and_harmonics_told_apart(tmp_path: Path):
    """Absent or empty optional cells take their defaults; harmonic order 2 is no fundamental, 0 and 1 are."""
    path = tmp_path / 'events.csv'
    path.write_text(
        'source,channel,start_s,end_s,frequency_hz,peak_spl_dba,harmonic_order,run_id,step_index\n'
        'b,audio,1,2,3400,90,1,r,3\nb,audio,1,2,6800,80,2,r,3\nb,,5,6,2400.5,85,,,\nb,audio,7,8,2500,85,0,r,4\n'
    )
    ev = read_event_records(path)
    assert [e.frequency_hz for e in ev] == [3400.0, 6800.0, 2400.5, 2500.0]
    assert [e.is_fundamental for e in ev] == [True, False, True, True]
    assert (ev[2].channel, ev[2].run_id, ev[2].step_index, ev[2].harmonic_order) == ('', '', -1, 1)
    assert ev[0].step_index == 3 and isinstance(ev[0].step_index, int)
    assert math.isnan(ev[0].pressure_bar)


@pytest.mark.parametrize(
    ('row', 'message'),
    [
        ('b,audio,1,2,,90', "line 2: field 'frequency_hz' is empty"),
        ('b,audio,1,2,-5,90', "line 2: field 'frequency_hz' = '-5' must be > 0"),
        ('b,audio,1,2,3400,loud', "line 2: field 'peak_spl_dba' = 'loud' is not a number"),
        ('b,audio,inf,2,3400,90', "line 2: field 'start_s' = 'inf' is not finite"),
    ],
)
def test_a_bad_event_cell_is_named_with_file_line_field_and_value(tmp_path: Path, row: str, message: str):
    """Required cells must be there, numbers must parse, required numbers be finite, frequencies positive."""
    path = tmp_path / 'events.csv'
    path.write_text(f'source,channel,start_s,end_s,frequency_hz,peak_spl_dba\n{row}\n')
    with pytest.raises(DetectorError, match=message) as info:
        read_event_records(path)
    assert 'events.csv' in str(info.value)


def test_a_table_lacking_a_required_column_or_file_is_refused(tmp_path: Path):
    """A missing column is named with the header found; a missing file is named."""
    path = tmp_path / 'runs.csv'
    path.write_text('source,run_id,step_index,start_s,end_s,pressure_bar,speed_rpm\nb,r,0,0,1,4,45\n')
    with pytest.raises(DetectorError, match=r"lacks column\(s\) \['disc_temperature_c'\]"):
        read_run_records(path, RunRecord)
    with pytest.raises(DetectorError, match='cannot read'):
        read_event_records(tmp_path / 'nothing.csv')


def test_runs_read_strictly_and_optional_operating_point_cells_as_nan(tmp_path: Path):
    """Every fixed cell is required unless named optional; a subclass's extra columns take their defaults."""
    path = tmp_path / 'runs.csv'
    path.write_text(f'{RUN_HEADER},mu\nb,r,0,0,10,4,45,\nb,r,1,20,30,3,45,60,0.35\n')
    with pytest.raises(DetectorError, match="line 2: field 'disc_temperature_c' is empty"):
        read_run_records(path, RunRecord)
    runs = read_run_records(path, RunRecord, optional=('disc_temperature_c',))
    assert math.isnan(runs[0].disc_temperature_c) and runs[1].disc_temperature_c == 60.0
    assert runs[1].step_index == 1 and isinstance(runs[1].step_index, int)

    @dataclasses.dataclass(frozen=True)
    class WithMu(RunRecord):
        mu: float = 0.4
        pad_set: str = 'A'

    more = read_run_records(path, WithMu, texts={'pad_set': 'A'}, numbers={'mu': 0.4}, optional=('disc_temperature_c',))
    assert [(r.mu, r.pad_set) for r in more] == [(0.4, 'A'), (0.35, 'A')]


def test_the_reports_read_runs_and_squeals_by_the_same_rules(tmp_path: Path):
    """read_runs_csv and read_squeals_csv are the one reader's rules: a bad cell is refused the same way."""
    from squeal_detector.offline.tables import read_runs_csv, read_squeals_csv, write_runs_csv

    runs_csv = tmp_path / 'runs.csv'
    written = [
        RunRow('b', 'r', 0, 0.0, 10.0, 4.0, 45.0, math.nan, 2, 88.5, (3400.0, 6800.0), 4.0, 45.0),
        RunRow('b', 'r', 1, 20.0, 30.0, 3.0, 80.0, 61.0, 0, math.nan),
    ]
    write_runs_csv(runs_csv, written)
    read = read_runs_csv(runs_csv)
    assert [(r.step_index, r.n_events, r.squeal_frequencies_hz) for r in read] == [(0, 2, (3400.0, 6800.0)), (1, 0, ())]
    assert read[0].speed_setpoint_rpm == 45.0 and math.isnan(read[1].speed_setpoint_rpm)
    assert math.isnan(read[0].disc_temperature_c) and math.isnan(read[1].max_spl_dba)
    events_csv = tmp_path / 'events.csv'
    events_csv.write_text(
        'source,channel,start_s,end_s,frequency_hz,peak_spl_dba,harmonic_order,run_id,step_index,confirmed\n'
        'b,audio,1,2,3400,90,1,r,0,1\nb,audio,1,2,6800,80,2,r,0,0\nb,vibration,1,2,3400,,1,r,0,1\n'
    )
    (squeal,) = read_squeals_csv(events_csv)
    assert (squeal.frequency_hz, squeal.level_dba, squeal.step_index, squeal.confirmed) == (3400.0, 90.0, 0, True)
    assert math.isnan(read_event_records(events_csv)[2].peak_spl_dba)  # an accelerometer's event: no dB(A)
    runs_csv.write_text(f'{RUN_HEADER}\nb,r,,0,10,4,45,60\n')
    with pytest.raises(DetectorError, match="line 2: field 'step_index' is empty"):
        read_runs_csv(runs_csv)
    events_csv.write_text('source,channel,start_s,end_s,frequency_hz,peak_spl_dba\nb,audio,1,2,3400,loud\n')
    with pytest.raises(DetectorError, match="line 2: field 'peak_spl_dba' = 'loud' is not a number"):
        read_squeals_csv(events_csv)
