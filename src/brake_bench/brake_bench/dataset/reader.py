"""Loading a campaign dataset's tables as pandas DataFrames, filtered by campaign, date and pad set."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.dataset as ds

from brake_bench.dataset.schema import FORMAT, PARTITIONING_SCHEMA, SORT_KEYS, TABLES, table_schema
from brake_bench.errors import BenchError

if TYPE_CHECKING:
    import pandas as pd

Choice = str | Sequence[str] | None
"""A filter value: one value, several (any of them), or None (no filter)."""


def is_dataset(path: Path) -> bool:
    """True for a campaign dataset folder (it has dataset.json)."""
    return (Path(path) / 'dataset.json').is_file()


def check_dataset(root: Path) -> None:
    """Raise BenchError naming the folder unless it is a dataset this reader understands."""
    marker = Path(root) / 'dataset.json'
    if not marker.is_file():
        msg = f'{root}: not a campaign dataset (no dataset.json; write one with `brake-bench analyze --dataset`)'
        raise BenchError(msg)
    try:
        fmt = json.loads(marker.read_text()).get('format')
    except (OSError, ValueError, AttributeError) as exc:
        msg = f'{marker}: cannot read: {exc}'
        raise BenchError(msg) from exc
    if fmt != FORMAT:
        msg = f'{marker}: format {fmt!r} is not {FORMAT!r}'
        raise BenchError(msg)


def _any_of(column: str, value: Choice) -> pc.Expression | None:
    if value is None:
        return None
    values = [value] if isinstance(value, str) else list(value)
    return pc.field(column).isin(values)


def _dates(value: str | tuple[str, str] | None) -> pc.Expression | None:
    """One date 'YYYY-MM-DD', or (first, last) inclusive; ISO dates compare as text."""
    if value is None:
        return None
    if isinstance(value, str):
        return pc.field('date') == value
    first, last = value
    return (pc.field('date') >= first) & (pc.field('date') <= last)


def filter_expression(
    campaign: Choice = None, date: str | tuple[str, str] | None = None, pad_set: Choice = None
) -> pc.Expression | None:
    """The row filter of campaign, date and pad set (None: every row)."""
    parts = [e for e in (_any_of('campaign', campaign), _dates(date), _any_of('pad_set', pad_set)) if e is not None]
    if not parts:
        return None
    expr = parts[0]
    for e in parts[1:]:
        expr = expr & e
    return expr


def load_arrow(
    root: Path,
    table: str,
    *,
    campaign: Choice = None,
    date: str | tuple[str, str] | None = None,
    pad_set: Choice = None,
    columns: Sequence[str] | None = None,
) -> pa.Table:
    """A table of the dataset as an Arrow table, filtered, in the table's sort order."""
    root = Path(root)
    check_dataset(root)
    if table not in TABLES:
        msg = f'{root}: no table {table!r} in a campaign dataset (tables: {", ".join(TABLES)})'
        raise BenchError(msg)
    schema = pa.unify_schemas([table_schema(table), PARTITIONING_SCHEMA])
    folder = root / table
    if not folder.is_dir():
        data = schema.empty_table()
    else:
        try:
            dataset = ds.dataset(
                folder,
                schema=schema,
                format='parquet',
                partitioning=ds.partitioning(PARTITIONING_SCHEMA, flavor='hive'),
            )
            data = dataset.to_table(filter=filter_expression(campaign, date, pad_set))
        except (OSError, pa.ArrowException) as exc:
            msg = f'{folder}: cannot read the {table} table: {exc}'
            raise BenchError(msg) from exc
    if data.num_rows:
        data = data.sort_by([(k, 'ascending') for k in SORT_KEYS[table]])
    if columns is not None:
        missing = [c for c in columns if c not in data.column_names]
        if missing:
            msg = f'{root}: table {table!r} has no column(s) {missing}'
            raise BenchError(msg)
        data = data.select(list(columns))
    return data


def load_table(
    root: Path,
    table: str,
    *,
    campaign: Choice = None,
    date: str | tuple[str, str] | None = None,
    pad_set: Choice = None,
    columns: Sequence[str] | None = None,
) -> pd.DataFrame:
    """A table of the dataset as a pandas DataFrame (filtered; a fresh 0..n-1 index)."""
    data = load_arrow(root, table, campaign=campaign, date=date, pad_set=pad_set, columns=columns)
    return data.to_pandas().reset_index(drop=True)
