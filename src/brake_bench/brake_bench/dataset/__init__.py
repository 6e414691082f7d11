"""The campaign dataset: every analysed recording of an archive in three Parquet tables, and its notebook API.

`brake-bench analyze ... --dataset DIR` appends to it (partitioned by campaign and date; recordings already in
it with the same settings are skipped). From Python:

    from brake_bench import dataset
    apps = dataset.applications('archive', campaign='j2521', pad_set='B')      # pandas DataFrame, runs.csv columns
    tones = dataset.events('archive', date=('2026-12-01', '2026-12-17'))     # events.csv columns + kind
    recs = dataset.recordings('archive')                                     # one row per recording, with hashes
    audio = dataset.signals('archive', 'run_001')['audio']                   # Signal: times_s, values, unit

Filters: campaign and pad_set take one value or several, date one 'YYYY-MM-DD' or an inclusive (first, last).
pyarrow and pandas are imported on first use.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import pandas as pd

    from brake_bench.dataset.timeseries import Signal

Choice = str | Sequence[str] | None
Dates = str | tuple[str, str] | None


def applications(
    root: str | Path, *, campaign: Choice = None, date: Dates = None, pad_set: Choice = None
) -> pd.DataFrame:
    """Brake applications (one row each, silent ones included): runs.csv's columns and where each belongs."""
    from brake_bench.dataset.reader import load_table

    return load_table(Path(root), 'applications', campaign=campaign, date=date, pad_set=pad_set)


def events(root: str | Path, *, campaign: Choice = None, date: Dates = None, pad_set: Choice = None) -> pd.DataFrame:
    """Squeal and vibration events (kind 'sound' / 'vibration'): events.csv's columns and where each belongs."""
    from brake_bench.dataset.reader import load_table

    return load_table(Path(root), 'events', campaign=campaign, date=date, pad_set=pad_set)


def recordings(
    root: str | Path, *, campaign: Choice = None, date: Dates = None, pad_set: Choice = None
) -> pd.DataFrame:
    """Analysed recordings: path, content hash, settings hash, duration, counts."""
    from brake_bench.dataset.reader import load_table

    return load_table(Path(root), 'recordings', campaign=campaign, date=date, pad_set=pad_set)


def signals(root: str | Path, recording: str, *, campaign: Choice = None) -> dict[str, Signal]:
    """A recording's signals (by source name or content-hash prefix), read from the file it was analysed from."""
    from brake_bench.dataset.timeseries import recording_signals
    from brake_bench.errors import BenchError

    recs = recordings(root, campaign=campaign)
    match = recs[(recs['source'] == recording) | recs['recording_hash'].str.startswith(recording)]
    if match.empty:
        msg = f'{root}: no recording {recording!r} (recordings: {", ".join(sorted(set(recs["source"])))})'
        raise BenchError(msg)
    if len(set(match['recording_hash'])) > 1:
        msg = f'{root}: {recording!r} names {len(match)} recordings: give its campaign or its content hash'
        raise BenchError(msg)
    row = match.iloc[0]
    return recording_signals(Path(row['path']), row['detector_options'])


__all__ = ['applications', 'events', 'recordings', 'signals']
