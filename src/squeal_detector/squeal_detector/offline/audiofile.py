"""WAV/FLAC recordings: samples in Pa (or m/s^2), or in volts with a sensitivity, read block by block."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from squeal_detector.detector import Chunk
from squeal_detector.errors import DetectorError
from squeal_detector.offline.analysis import RecordingAnalysis, RecordingAnalyzer
from squeal_detector.settings import DetectorSettings

AUDIO_SUFFIXES = ('.wav', '.flac')
STANDARD_GRAVITY = 9.80665
_BLOCK_S = 60.0
_INTERLEAVE_S = 2.0


def unit_of(channel: str) -> str:
    """The unit of a channel by its name: 'vibration...' / 'accel...' -> m/s^2, anything else -> Pa."""
    return 'm/s^2' if channel.startswith(('vibration', 'accel')) else 'Pa'


def analyze_audio_file(
    path: Path,
    settings: DetectorSettings | None = None,
    *,
    channels: Sequence[str] = ('audio', 'vibration'),
    sensitivity_mv_per_pa: float | None = None,
    sensitivity_mv_per_g: float | None = None,
    progress: Callable[[float], None] | None = None,
) -> RecordingAnalysis:
    """Analyse a WAV/FLAC file; its channels are named in order by `channels` (extra ones are skipped).

    Without a sensitivity, samples are taken as calibrated (Pa, m/s^2) unless the file states one (written by
    `brake-bench export`); with one, as volts. PCM files clip at full scale, which flags the frames concerned.
    progress(share) is called after each block.
    """
    import soundfile

    if sensitivity_mv_per_pa is None:
        sensitivity_mv_per_pa = file_sensitivity_mv_per_pa(path)

    try:
        info = soundfile.info(str(path))
    except Exception as exc:
        msg = f'{path}: cannot read as WAV/FLAC: {exc}'
        raise DetectorError(msg) from exc
    scales: list[float] = []
    names = list(channels)[: info.channels]
    if not names:
        msg = f'{path}: no channel names given for its {info.channels} channel(s)'
        raise DetectorError(msg)
    for name in names:
        if unit_of(name) == 'Pa':
            sens = sensitivity_mv_per_pa
            scales.append(1.0 if sens is None else 1000.0 / sens)
        else:
            sens = sensitivity_mv_per_g
            scales.append(1.0 if sens is None else 1000.0 * STANDARD_GRAVITY / sens)
        if sens is not None and not (math.isfinite(sens) and sens > 0.0):
            msg = f'sensitivity for channel {name!r} must be a positive number of mV, got {sens!r}'
            raise DetectorError(msg)
    pcm = info.subtype.startswith('PCM')
    analyzer = RecordingAnalyzer(path.name, str(path), settings)
    analyzer.metadata.update({'format': info.format, 'subtype': info.subtype, 'channels': str(info.channels)})
    fs = float(info.samplerate)
    block = max(1, round(_BLOCK_S * fs))
    index = 0
    try:
        with soundfile.SoundFile(str(path)) as f:
            for data in f.blocks(blocksize=block, dtype='float64', always_2d=True):
                # Several channels go in interleaved slices, as the live node sees them.
                step = len(data) if len(names) == 1 else max(1, round(_INTERLEAVE_S * fs))
                for lo in range(0, len(data), step):
                    part = data[lo : lo + step]
                    for c, name in enumerate(names):
                        full_scale = scales[c] * (1.0 - 2.0**-15) if pcm else 0.0
                        analyzer.chunk(
                            Chunk(
                                name,
                                unit_of(name),
                                fs,
                                index + lo,
                                (index + lo) / fs,
                                part[:, c] * scales[c],
                                full_scale,
                            )
                        )
                index += len(data)
                if progress is not None and info.frames:
                    progress(min(1.0, index / info.frames))
    except DetectorError:
        raise
    except Exception as exc:
        msg = f'{path}: read failed after {index} samples: {exc}'
        raise DetectorError(msg) from exc
    return analyzer.finish()


def is_audio_file(path: Path) -> bool:
    """Whether the path names a WAV or FLAC file."""
    return path.suffix.lower() in AUDIO_SUFFIXES


METADATA_TAG = 'brake-bench'
"""The comment of a WAV/FLAC written here starts with this, then KEY=VALUE items (unit, sensitivity_mv_per_pa ...)."""


def format_metadata(values: dict[str, str | float]) -> str:
    """The comment text of a written file: 'brake-bench unit=Pa sensitivity_mv_per_pa=1000 ...'."""
    return ' '.join([METADATA_TAG, *(f'{k}={v:g}' if isinstance(v, float) else f'{k}={v}' for k, v in values.items())])


def read_metadata(path: Path) -> dict[str, str]:
    """The KEY=VALUE items of a file's brake-bench comment ({} when it has none)."""
    import soundfile

    try:
        with soundfile.SoundFile(str(path)) as f:
            comment = f.comment or ''
    except Exception:
        return {}
    words = comment.split()
    if not words or words[0] != METADATA_TAG:
        return {}
    return dict(w.split('=', 1) for w in words[1:] if '=' in w)


def file_sensitivity_mv_per_pa(path: Path) -> float | None:
    """The microphone sensitivity a written file states (samples x 1000 / it = Pa), or None."""
    text = read_metadata(path).get('sensitivity_mv_per_pa')
    try:
        value = float(text) if text is not None else math.nan
    except ValueError:
        return None
    return value if math.isfinite(value) and value > 0.0 else None


def is_integer_pcm(path: Path) -> bool:
    """Whether a WAV/FLAC holds integer samples (their unit is unknown without a sensitivity)."""
    import soundfile

    try:
        return soundfile.info(str(path)).subtype.startswith('PCM')
    except Exception:
        return False


def write_audio_file(
    path: Path,
    samples: np.ndarray,
    sample_rate_hz: float,
    subtype: str = 'FLOAT',
    metadata: dict[str, str | float] | None = None,
) -> None:
    """Write samples (frames x channels, or 1-D) as WAV/FLAC, with a brake-bench comment when metadata is given."""
    import soundfile

    with soundfile.SoundFile(
        str(path), 'w', int(sample_rate_hz), 1 if samples.ndim == 1 else samples.shape[1], subtype=subtype
    ) as f:
        if metadata:
            f.comment = format_metadata(metadata)
            f.software = 'brake-bench'
        f.write(samples)
