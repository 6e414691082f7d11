"""Bench recordings as ASAM MDF4 files (asammdf): the one reader and writer of the format in the workspace.

Layout (MDF 4.10, readable by asammdf, CANape, Dewesoft and other MDF4 tools): one channel group per DAQ channel
(float32 samples in its unit, time master in seconds from the header's start time, comment
`kind=... sample_rate_hz=... full_scale=...`), a group `operating_point` (pressure_bar, speed_rpm,
disc_temperature_c), `line_pressure_bar` and `stop_number` when recorded, and the controller's steps as an
embedded attachment `steps.yaml`. Timestamps are the data's own (chunk stamps), so events keep their times.
"""

from __future__ import annotations

import datetime
import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import yaml
from numpy.typing import NDArray

from squeal_detector.detector import Chunk
from squeal_detector.errors import DetectorError
from squeal_detector.offline.analysis import RecordingAnalysis, RecordingAnalyzer, Step
from squeal_detector.operating_point import OperatingPoint
from squeal_detector.settings import DetectorSettings

MDF4_SUFFIXES = frozenset({'.mf4', '.mdf'})
STEPS_ATTACHMENT = 'steps.yaml'
OPERATING_POINT_GROUP = 'operating_point'
_BLOCK_S = 1.0


@dataclass
class Mdf4Channel:
    """One DAQ channel's samples with their absolute times [s]."""

    name: str
    unit: str
    sample_rate_hz: float
    full_scale: float = 0.0
    kind: str = ''
    times_s: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    samples: NDArray[np.float32] = field(default_factory=lambda: np.zeros(0, dtype=np.float32))


@dataclass
class Mdf4Recording:
    """What an MDF4 bench file holds (times are absolute seconds, as in the bag)."""

    source: str
    channels: list[Mdf4Channel]
    operating_points: tuple[NDArray[np.float64], ...] = ()
    """(times, pressure [bar], speed [rpm], disc temperature [degC]) or empty."""
    line_pressure: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
    stop_numbers: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
    steps: list[Step] = field(default_factory=list)


def is_mdf4_file(path: Path) -> bool:
    """Whether a path names an MDF4 file by its suffix."""
    return path.suffix.lower() in MDF4_SUFFIXES


def _comment(ch: Mdf4Channel) -> str:
    return f'kind={ch.kind} sample_rate_hz={ch.sample_rate_hz:.17g} full_scale={ch.full_scale:.17g}'


def _parse_comment(text: str) -> dict[str, str]:
    out = {}
    for word in text.split():
        key, sep, value = word.partition('=')
        if sep:
            out[key] = value
    return out


def write_mdf4(path: Path, recording: Mdf4Recording) -> Path:
    """Write a recording as MDF 4.10; the start time is the earliest sample's."""
    from asammdf import MDF, Signal

    starts = [float(ch.times_s[0]) for ch in recording.channels if len(ch.times_s)]
    if recording.operating_points and len(recording.operating_points[0]):
        starts.append(float(recording.operating_points[0][0]))
    if not starts:
        msg = f'{recording.source}: nothing to write to MDF4 (no samples)'
        raise DetectorError(msg)
    t0 = math.floor(min(starts))
    mdf = MDF(version='4.10')
    mdf.header.start_time = datetime.datetime.fromtimestamp(t0, datetime.UTC)
    mdf.header.comment = f'brake_bench recording {recording.source}'
    for ch in recording.channels:
        sig = Signal(ch.samples.astype(np.float32), ch.times_s - t0, unit=ch.unit, name=ch.name, comment=_comment(ch))
        mdf.append([sig], comment=ch.name)
    if recording.operating_points and len(recording.operating_points[0]):
        t, p, v, temp = recording.operating_points
        mdf.append(
            [
                Signal(p, t - t0, unit='bar', name='pressure_bar'),
                Signal(v, t - t0, unit='rpm', name='speed_rpm'),
                Signal(temp, t - t0, unit='degC', name='disc_temperature_c'),
            ],
            comment=OPERATING_POINT_GROUP,
        )
    if recording.line_pressure is not None and len(recording.line_pressure[0]):
        t, p = recording.line_pressure
        mdf.append([Signal(p, t - t0, unit='bar', name='line_pressure_bar')], comment='line_pressure_bar')
    if recording.stop_numbers is not None and len(recording.stop_numbers[0]):
        t, n = recording.stop_numbers
        mdf.append([Signal(n, t - t0, name='stop_number')], comment='stop_number')
    steps = yaml.safe_dump([asdict(s) for s in recording.steps], sort_keys=False).encode()
    mdf.attach(steps, file_name=STEPS_ATTACHMENT, embedded=True, mime='text/yaml', comment='controller steps')
    path.parent.mkdir(parents=True, exist_ok=True)
    mdf.save(path, overwrite=True)
    mdf.close()
    return path


def read_mdf4(path: Path) -> Mdf4Recording:
    """Read an MDF4 bench file; DetectorError names the file when it is no MDF4 or lacks the layout."""
    from asammdf import MDF

    try:
        mdf = MDF(path)
    except Exception as exc:  # asammdf raises many kinds for foreign or damaged files
        msg = f'{path}: cannot read as MDF4 ({exc})'
        raise DetectorError(msg) from exc
    try:
        t0 = mdf.header.start_time.timestamp()
        rec = Mdf4Recording(source=path.name, channels=[])
        names = [n for n in mdf.channels_db if n not in {'time', 't'}]
        for name in names:
            sig = mdf.get(name)
            t = np.asarray(sig.timestamps, dtype=np.float64) + t0
            meta = _parse_comment(str(sig.comment or ''))
            if 'sample_rate_hz' in meta:
                rec.channels.append(
                    Mdf4Channel(
                        name,
                        str(sig.unit),
                        float(meta['sample_rate_hz']),
                        float(meta.get('full_scale', 0.0)),
                        meta.get('kind', ''),
                        t,
                        np.asarray(sig.samples, dtype=np.float32),
                    )
                )
        if 'pressure_bar' in mdf.channels_db:
            sigs = [mdf.get(n) for n in ('pressure_bar', 'speed_rpm', 'disc_temperature_c')]
            t = np.asarray(sigs[0].timestamps, dtype=np.float64) + t0
            rec.operating_points = (t, *(np.asarray(s.samples, dtype=np.float64) for s in sigs))
        for name, attr in (('line_pressure_bar', 'line_pressure'), ('stop_number', 'stop_numbers')):
            if name in mdf.channels_db:
                sig = mdf.get(name)
                setattr(
                    rec,
                    attr,
                    (np.asarray(sig.timestamps, dtype=np.float64) + t0, np.asarray(sig.samples, dtype=np.float64)),
                )
        for index, block in enumerate(mdf.attachments):
            if str(getattr(block, 'file_name', '')).endswith(STEPS_ATTACHMENT):
                data, _, _ = mdf.extract_attachment(index)
                text = data if isinstance(data, str) else bytes(data).decode()
                rec.steps = [Step(**s) for s in yaml.safe_load(text) or []]
    finally:
        mdf.close()
    if not rec.channels:
        msg = f'{path}: no signal channel of a bench recording (channel comments with sample_rate_hz)'
        raise DetectorError(msg)
    return rec


def _chunks(ch: Mdf4Channel) -> list[Chunk]:
    """A channel's samples as chunks of about a second; a gap in the timestamps is a gap in sample index."""
    fs = ch.sample_rate_hz
    if not len(ch.samples):
        return []
    t = ch.times_s
    breaks = np.flatnonzero(np.diff(t) > 1.5 / fs) + 1
    chunks = []
    block = max(1, round(_BLOCK_S * fs))
    for seg in np.split(np.arange(len(t)), breaks):
        first = round((t[seg[0]] - t[0]) * fs)
        for k in range(0, len(seg), block):
            idx = seg[k : k + block]
            chunks.append(Chunk(ch.name, ch.unit, fs, first + k, float(t[idx[0]]), ch.samples[idx], ch.full_scale))
    return chunks


def analyze_mdf4(
    path: Path, settings: DetectorSettings | None = None, progress: Callable[[float], None] | None = None
) -> RecordingAnalysis:
    """Analyse an MDF4 bench file as `analyze` does a bag: sound and vibration channels, operating point, steps."""
    rec = read_mdf4(path)
    analyzer = RecordingAnalyzer(path.name, str(path), settings)
    if rec.operating_points:
        t, p, v, temp = rec.operating_points
        for i in range(len(t)):
            analyzer.operating_point(float(t[i]), OperatingPoint(float(p[i]), float(v[i]), float(temp[i]), False))
    if rec.line_pressure is not None:
        for ti, pi in zip(*rec.line_pressure, strict=True):
            analyzer.pressure_sample(float(ti), float(pi))
    if rec.stop_numbers is not None:
        for ti, ni in zip(*rec.stop_numbers, strict=True):
            analyzer.stop_number(float(ti), float(ni))
    analysed = [ch for ch in rec.channels if ch.unit in {'Pa', 'm/s^2'}]
    chunks = sorted((c for ch in analysed for c in _chunks(ch)), key=lambda c: (c.stamp_s, c.channel))
    for i, chunk in enumerate(chunks):
        analyzer.chunk(chunk)
        if progress is not None and i % 20 == 0:
            progress(i / len(chunks))
    analyzer.metadata['channels'] = ', '.join(ch.name for ch in rec.channels)
    return analyzer.finish(rec.steps)


def channels_from_chunks(
    chunks: Sequence[tuple[str, str, float, float, int, float, NDArray[np.float32]]], kinds: dict[str, str]
) -> list[Mdf4Channel]:
    """Channels from recorded chunks (channel, unit, rate, full scale, first index, stamp [s], samples)."""
    by_name: dict[str, list[tuple[str, str, float, float, int, float, NDArray[np.float32]]]] = {}
    for c in chunks:
        by_name.setdefault(c[0], []).append(c)
    out = []
    for name, parts in by_name.items():
        parts.sort(key=lambda c: c[4])
        _, unit, fs, full_scale, _, _, _ = parts[0]
        times = np.concatenate([c[5] + np.arange(len(c[6])) / c[2] for c in parts])
        samples = np.concatenate([np.asarray(c[6], dtype=np.float32) for c in parts])
        out.append(Mdf4Channel(name, unit, fs, full_scale, kinds.get(name, ''), times, samples))
    return out
