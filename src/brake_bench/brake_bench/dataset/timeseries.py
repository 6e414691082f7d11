"""A dataset recording's signals as arrays with their time base, read back from the recording it was made of."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from brake_bench.errors import BenchError

SIGNAL_CHUNK = 'brake_bench_msgs/msg/SignalChunk'


@dataclass(frozen=True)
class Signal:
    """One channel of a recording: its samples and the time of each [s, the recording's time base]."""

    channel: str
    unit: str
    sample_rate_hz: float
    times_s: NDArray[np.float64]
    values: NDArray[np.float64]

    @property
    def duration_s(self) -> float:
        """Span covered by the samples [s]."""
        return len(self.values) / self.sample_rate_hz if self.sample_rate_hz > 0 else 0.0


def bag_signals(path: Path) -> dict[str, Signal]:
    """Every SignalChunk channel of a bag: samples in recorded order, each chunk timed from its stamp."""
    from brake_bench.bag import read_messages

    parts: dict[str, list[tuple[NDArray[np.float64], NDArray[np.float64]]]] = {}
    meta: dict[str, tuple[str, float]] = {}
    for m in read_messages(path):
        if m.msgtype != SIGNAL_CHUNK:
            continue
        msg = m.msg
        rate = float(msg.sample_rate_hz)
        data = np.asarray(msg.data, dtype=np.float64)
        t0 = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        parts.setdefault(msg.channel, []).append((t0 + np.arange(len(data)) / rate, data))
        meta.setdefault(msg.channel, (msg.unit, rate))
    return {
        ch: Signal(
            ch,
            meta[ch][0],
            meta[ch][1],
            np.concatenate([t for t, _ in p]),
            np.concatenate([v for _, v in p]),
        )
        for ch, p in parts.items()
    }


def audio_signals(path: Path, options: dict[str, object]) -> dict[str, Signal]:
    """The channels of a WAV/FLAC file as the analysis took them (names and sensitivities from its options)."""
    import soundfile

    from squeal_detector.offline.audiofile import STANDARD_GRAVITY, unit_of

    try:
        samples, rate = soundfile.read(str(path), dtype='float64', always_2d=True)
    except Exception as exc:
        msg = f'{path}: cannot read as WAV/FLAC: {exc}'
        raise BenchError(msg) from exc
    listed = options.get('channels')
    names = [str(c) for c in (listed if isinstance(listed, list) else ['audio', 'vibration'])][: samples.shape[1]]
    times = np.arange(samples.shape[0]) / float(rate)
    out = {}
    for c, name in enumerate(names):
        unit = unit_of(name)
        sens = options.get('sensitivity_mv_per_pa' if unit == 'Pa' else 'sensitivity_mv_per_g')
        scale = 1.0
        if isinstance(sens, int | float) and math.isfinite(sens) and sens > 0:
            scale = 1000.0 / sens if unit == 'Pa' else 1000.0 * STANDARD_GRAVITY / sens
        out[name] = Signal(name, unit, float(rate), times, samples[:, c] * scale)
    return out


def recording_signals(path: Path, detector_options: str | dict[str, object] = '{}') -> dict[str, Signal]:
    """A recording's signals by channel name (bag or audio file)."""
    from squeal_detector.offline.audiofile import is_audio_file

    path = Path(path)
    if not path.exists():
        msg = f'{path}: the recording is no longer there (moved or deleted since it was analysed)'
        raise BenchError(msg)
    if is_audio_file(path):
        options = json.loads(detector_options) if isinstance(detector_options, str) else detector_options
        return audio_signals(path, options)
    return bag_signals(path)
