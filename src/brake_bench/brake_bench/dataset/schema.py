"""The campaign dataset's tables and their Parquet types; the column names are the analysis tables' own.

applications and events take their columns from squeal_detector.offline.tables (RUN_COLUMNS, EVENT_COLUMNS:
the columns of runs.csv and events.csv), then the columns that place a row in the archive. The dataset is
partitioned by campaign and date (hive layout: TABLE/campaign=NAME/date=YYYY-MM-DD/PART.parquet).
"""

from __future__ import annotations

import pyarrow as pa

from squeal_detector.offline.tables import EVENT_COLUMNS, RUN_COLUMNS

FORMAT = 'brake_bench campaign dataset 1'
"""dataset.json's format: what this reader understands."""
PARTITIONS = ('campaign', 'date')
PLACE_COLUMNS = ('pad_set', 'recording_hash', 'settings_hash')
"""Columns of every table beyond the partitions: the pad set tested, the recording's content, the settings."""
RECORDING_COLUMNS = (
    'source',
    'path',
    't0_s',
    'duration_s',
    'applications',
    'events',
    'squeals',
    'channels',
    'detector_options',
)
"""recordings: one row per analysed recording (channels and detector_options as JSON text)."""
TABLES: dict[str, tuple[str, ...]] = {
    'applications': (*RUN_COLUMNS, *PLACE_COLUMNS),
    'events': (*EVENT_COLUMNS, 'kind', *PLACE_COLUMNS),
    'recordings': (*RECORDING_COLUMNS, *PLACE_COLUMNS),
}
"""Table name -> its columns in the files (the partition columns come from the folder names)."""
SORT_KEYS: dict[str, tuple[str, ...]] = {
    'applications': ('campaign', 'date', 'source', 'start_s', 'step_index'),
    'events': ('campaign', 'date', 'source', 'kind', 'start_s', 'frequency_hz', 'channel'),
    'recordings': ('campaign', 'date', 'source', 'recording_hash'),
}
"""The order tables are loaded in (the files' order on disk says nothing)."""

_TEXT = {
    'source',
    'channel',
    'run_id',
    'kind',
    'path',
    'channels',
    'detector_options',
    *PLACE_COLUMNS,
    *PARTITIONS,
}
_INTEGER = {'step_index', 'harmonic_order', 'n_events', 'event_id', 'applications', 'events', 'squeals'}
_BOOLEAN = {'confirmed', 'clipped', 'squeal'}
_FLOAT_LISTS = {'squeal_frequencies_hz'}


def arrow_type(column: str) -> pa.DataType:
    """The Parquet type of a column (numbers without a rule above are float64, NaN where unknown)."""
    if column in _TEXT:
        return pa.string()
    if column in _INTEGER:
        return pa.int64()
    if column in _BOOLEAN:
        return pa.bool_()
    if column in _FLOAT_LISTS:
        return pa.list_(pa.float64())
    return pa.float64()


def table_schema(table: str) -> pa.Schema:
    """The schema of a table's files."""
    return pa.schema([(c, arrow_type(c)) for c in TABLES[table]])


PARTITIONING_SCHEMA = pa.schema([(p, pa.string()) for p in PARTITIONS])
