"""WAV/FLAC recordings: samples in Pa (or m/s^2), or in volts with a sensitivity, read block by block."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from squeal_detector.detector import Chunk
from squeal_detector.errors import DetectorError
from squeal_detector.offline.analysis import DataDamage, RecordingAnalysis, RecordingAnalyzer
from squeal_detector.settings import DetectorSettings

AUDIO_SUFFIXES = ('.wav', '.flac')
STANDARD_GRAVITY = 9.80665
P_REF_PA = 20e-6
MAX_SPL_DB = 194.0
"""The loudest undistorted sound air carries (an RMS of about one atmosphere); louder samples mean a wrong scale."""
MAX_PLAUSIBLE_PA = math.sqrt(2.0) * P_REF_PA * 10.0 ** (MAX_SPL_DB / 20.0)
"""Peak [Pa] of a tone at MAX_SPL_DB: a microphone sample beyond it is refused."""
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
    settings = settings if settings is not None else DetectorSettings()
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
        sens = sensitivity_mv_per_pa if unit_of(name) == 'Pa' else sensitivity_mv_per_g
        if sens is not None and not (math.isfinite(sens) and sens > 0.0):
            msg = f'sensitivity for channel {name!r} must be a positive number of mV, got {sens!r}'
            raise DetectorError(msg)
        if unit_of(name) == 'Pa':
            scales.append(1.0 if sens is None else 1000.0 / sens)
        else:
            scales.append(1.0 if sens is None else 1000.0 * STANDARD_GRAVITY / sens)
    fs = float(info.samplerate)
    refuse_unanalysable(path, fs, int(info.frames), settings)
    pcm = info.subtype.startswith('PCM')
    analyzer = RecordingAnalyzer(path.name, str(path), settings)
    analyzer.metadata.update({'format': info.format, 'subtype': info.subtype, 'channels': str(info.channels)})
    truncated = wav_truncation(path)
    if truncated is not None:
        declared, present = truncated
        analyzer.damage.append(
            DataDamage(
                f'{path.name}: truncated: its header declares {declared} frames ({declared / fs:.3f} s), '
                f'the file holds {present} ({present / fs:.3f} s)',
                present / fs,
                declared / fs,
            )
        )
    block = max(1, round(_BLOCK_S * fs))
    index = 0
    finite = [0] * len(names)
    try:
        with soundfile.SoundFile(str(path)) as f:
            for data in f.blocks(blocksize=block, dtype='float64', always_2d=True):
                # Several channels go in interleaved slices, as the live node sees them.
                step = len(data) if len(names) == 1 else max(1, round(_INTERLEAVE_S * fs))
                for lo in range(0, len(data), step):
                    part = data[lo : lo + step]
                    for c, name in enumerate(names):
                        full_scale = scales[c] * (1.0 - 2.0**-15) if pcm else 0.0
                        samples = part[:, c] * scales[c]
                        ok = np.isfinite(samples)
                        finite[c] += int(np.count_nonzero(ok))
                        if unit_of(name) == 'Pa':
                            _refuse_implausible(path, name, samples, ok, (index + lo) / fs, fs)
                        analyzer.chunk(
                            Chunk(name, unit_of(name), fs, index + lo, (index + lo) / fs, samples, full_scale)
                        )
                index += len(data)
                if progress is not None and info.frames:
                    progress(min(1.0, index / info.frames))
    except DetectorError:
        raise
    except Exception as exc:
        msg = f'{path}: read failed after {index} samples: {exc}'
        raise DetectorError(msg) from exc
    for c, name in enumerate(names):
        if finite[c] == 0:
            msg = f'{path}: channel {name!r} has no finite sample ({index} samples, all NaN or inf): nothing to analyse'
            raise DetectorError(msg)
    return analyzer.finish()


def refuse_unanalysable(path: Path, sample_rate_hz: float, frames: int, settings: DetectorSettings) -> None:
    """Refuse a file the detector cannot analyse: shorter than one STFT window, or squeal band above Nyquist."""
    window = round(settings.window_length_s * sample_rate_hz)
    if frames < window:
        msg = (
            f'{path}: too short to analyse: {frames} samples ({frames / sample_rate_hz:.3f} s) is less than one '
            f'STFT window of window_length_s = {settings.window_length_s:g} s ({window} samples)'
        )
        raise DetectorError(msg)
    nyquist = sample_rate_hz / 2.0
    if settings.squeal_f_min_hz >= nyquist:
        msg = (
            f'{path}: sample rate {sample_rate_hz:g} Hz: the squeal band from squeal_f_min_hz = '
            f'{settings.squeal_f_min_hz:g} Hz lies above its Nyquist frequency {nyquist:g} Hz'
        )
        raise DetectorError(msg)


def _refuse_implausible(
    path: Path, channel: str, samples: np.ndarray, finite: np.ndarray, t0_s: float, sample_rate_hz: float
) -> None:
    if not finite.any():
        return
    magnitude = np.abs(np.where(finite, samples, 0.0))
    i = int(np.argmax(magnitude))
    peak = float(magnitude[i])
    if peak > MAX_PLAUSIBLE_PA:
        level = 20.0 * math.log10(peak / math.sqrt(2.0) / P_REF_PA)
        msg = (
            f'{path}: channel {channel!r} at {t0_s + i / sample_rate_hz:.3f} s: a sample of {peak:.3g} Pa '
            f'(the peak of a {level:.0f} dB SPL tone) is above {MAX_SPL_DB:g} dB SPL, the loudest sound air '
            'carries: wrong scale or sensitivity?'
        )
        raise DetectorError(msg)


def wav_truncation(path: Path) -> tuple[int, int] | None:
    """(frames the WAV header declares, frames the file holds) when its data chunk is cut short, else None.

    libsndfile reads a cut WAV without a word, as if it were complete; the RIFF header says how long it was.
    A data size of 0 or 0xFFFFFFFF (a writer that never went back to fill it in) declares nothing.
    """
    if path.suffix.lower() != '.wav':
        return None
    size = path.stat().st_size
    with path.open('rb') as f:
        head = f.read(12)
        if len(head) < 12 or head[:4] != b'RIFF' or head[8:12] != b'WAVE':
            return None
        block_align = 0
        while True:
            chunk = f.read(8)
            if len(chunk) < 8:
                return None
            cid, length = chunk[:4], int.from_bytes(chunk[4:], 'little')
            if cid == b'fmt ':
                fmt = f.read(length + (length & 1))
                block_align = int.from_bytes(fmt[12:14], 'little') if len(fmt) >= 14 else 0
                continue
            if cid == b'data':
                if not block_align or length in (0, 0xFFFFFFFF):
                    return None
                present = max(0, size - f.tell())
                if present >= length:
                    return None
                return length // block_align, present // block_align
            f.seek(length + (length & 1), 1)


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


def uncalibrated_pcm(paths: Sequence[Path], sensitivity_mv_per_pa: float | None) -> list[Path]:
    """The integer WAV/FLAC files among paths that no sensitivity scales (given or stated in the file).

    Their samples would be read as pascals with a full scale of 1 Pa (91 dB SPL): squeals are then missed.
    """
    if sensitivity_mv_per_pa is not None:
        return []
    return [
        p
        for p in paths
        if is_audio_file(p) and p.is_file() and is_integer_pcm(p) and file_sensitivity_mv_per_pa(p) is None
    ]
