"""A campaign dataset's rows as the gap diagnosis's measured campaign (what `gap diagnose --measured` reads)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from brake_bench.dataset.reader import Choice, load_table
from brake_bench.errors import BenchError

if TYPE_CHECKING:
    from gap_diagnosis.inputs import MeasuredCampaign

_RUN_REQUIRED = ('start_s', 'end_s', 'pressure_bar', 'speed_rpm', 'disc_temperature_c')


def _names(apps: Any) -> dict[tuple[str, str], str]:
    """Each (source, recording_hash) its name in the campaign: the source, qualified by hash where repeated."""
    pairs = sorted(set(zip(apps['source'], apps['recording_hash'], strict=True)))
    counts: dict[str, int] = {}
    for source, _ in pairs:
        counts[source] = counts.get(source, 0) + 1
    return {(s, h): s if counts[s] == 1 else f'{s}@{h[:8]}' for s, h in pairs}


def dataset_band(recs: Any) -> tuple[float, float] | None:
    """The squeal band [Hz] common to the recordings' detector settings, clipped to their sound Nyquist."""
    lows, highs = [], []
    for options, channels in zip(recs['detector_options'], recs['channels'], strict=True):
        settings = json.loads(options).get('settings') or {}
        if 'squeal_f_min_hz' not in settings or 'squeal_f_max_hz' not in settings:
            continue
        hi = float(settings['squeal_f_max_hz'])
        for ch in json.loads(channels).values():
            if ch.get('kind') == 'sound' and ch.get('sample_rate_hz', 0) > 0:
                hi = min(hi, 0.5 * float(ch['sample_rate_hz']))
        lows.append(float(settings['squeal_f_min_hz']))
        highs.append(hi)
    if not lows:
        return None
    return max(lows), min(highs)


def campaign_from_dataset(
    root: Path,
    tolerance_rel: float,
    *,
    campaign: Choice = None,
    date: str | tuple[str, str] | None = None,
    pad_set: Choice = None,
) -> MeasuredCampaign:
    """The filtered applications (runs, each with its pad set) and sound events of a dataset, as a MeasuredCampaign."""
    from gap_diagnosis.inputs import RecordedStep, build_campaign
    from squeal_detector.offline.tables import EventRecord

    filters: dict[str, Any] = {'campaign': campaign, 'date': date, 'pad_set': pad_set}
    apps = load_table(root, 'applications', **filters)
    if apps.empty:
        chosen = ', '.join(f'{k} {v}' for k, v in filters.items() if v is not None) or 'no filter'
        msg = f'{root}: no brake applications in the dataset ({chosen})'
        raise BenchError(msg)
    names = _names(apps)
    runs = []
    for row in apps.itertuples(index=False):
        for field in _RUN_REQUIRED:
            value = getattr(row, field)
            if not math.isfinite(value):
                msg = f'{root}: recording {row.source} application {row.step_index}: {field} is unknown (NaN)'
                raise BenchError(msg)
        runs.append(
            RecordedStep(
                source=names[(row.source, row.recording_hash)],
                run_id=row.run_id,
                step_index=int(row.step_index),
                start_s=float(row.start_s),
                end_s=float(row.end_s),
                pressure_bar=float(row.pressure_bar),
                speed_rpm=float(row.speed_rpm),
                disc_temperature_c=float(row.disc_temperature_c),
                pad_set=row.pad_set,
            )
        )
    ev = load_table(root, 'events', **filters)
    ev = ev[ev['kind'] == 'sound']
    events = [
        EventRecord(
            source=names.get((e.source, e.recording_hash), e.source),
            channel=e.channel,
            start_s=float(e.start_s),
            end_s=float(e.end_s),
            frequency_hz=float(e.frequency_hz),
            peak_spl_dba=float(e.peak_spl_dba),
            harmonic_order=int(e.harmonic_order),
            run_id=e.run_id,
            step_index=int(e.step_index),
            peak_spl_db=float(e.peak_spl_db),
            prominence_db=float(e.prominence_db),
            pressure_bar=float(e.pressure_bar),
            speed_rpm=float(e.speed_rpm),
            disc_temperature_c=float(e.disc_temperature_c),
        )
        for e in ev.itertuples(index=False)
    ]
    result = build_campaign(runs, events, tolerance_rel)
    result.band_hz = dataset_band(load_table(root, 'recordings', **filters))
    return result
