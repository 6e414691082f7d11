"""Bridge settings: where the Foxglove server listens, what it relays, and the spectrogram's fixed scale."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from bench_live.errors import LiveError

DEFAULT_TOPICS = (
    '/bench/audio=brake_bench_msgs/msg/SignalChunk',
    '/bench/vibration=brake_bench_msgs/msg/SignalChunk',
    '/bench/operating_point=brake_bench_msgs/msg/OperatingPoint',
    '/bench/pressure=sensor_msgs/msg/FluidPressure',
    '/bench/disc_temperature=sensor_msgs/msg/Temperature',
    '/bench/status=brake_bench_msgs/msg/BenchStatus',
    '/bench/squeal/peaks=brake_bench_msgs/msg/SpectrumPeaks',
    '/bench/squeal/events=brake_bench_msgs/msg/SquealEvent',
    '/bench/cea/prediction=brake_bench_msgs/msg/CeaPrediction',
    '/diagnostics=diagnostic_msgs/msg/DiagnosticArray',
)
"""Bench topics relayed as they are (CDR with their ros2msg schema), as "topic=package/msg/Type"."""

NODE_PARAMETERS = ('use_sim_time',)
"""Parameters of the bench_live_bridge node's section that are not bridge settings."""

COLORMAPS = ('inferno', 'viridis', 'magma', 'plasma', 'gray')


@dataclass(frozen=True)
class BridgeSettings:
    """Every tunable of the Foxglove bridge; the same names are the node's ROS parameters (config/bench.yaml)."""

    host: str = '127.0.0.1'
    """Address the WebSocket server binds: 127.0.0.1 (this PC only) or the bench PC's LAN address for a laptop."""
    port: int = 8765
    """TCP port of the WebSocket server (Foxglove's default 8765; 0 = any free port, logged at start)."""
    topics: tuple[str, ...] = DEFAULT_TOPICS
    """Bench topics relayed read-only, "topic=package/msg/Type"."""
    spectrogram_topic: str = '/bench/audio'
    """SignalChunk topic whose rolling spectrogram is drawn."""
    window_length_s: float = 0.1
    """STFT window of the spectrogram [s] (0.1 s: 10 Hz bins, the detector's resolution)."""
    hop_s: float = 0.05
    """Time between spectrogram columns [s]."""
    f_min_hz: float = 0.0
    """Lowest frequency drawn [Hz]."""
    f_max_hz: float = 10000.0
    """Highest frequency drawn [Hz]; clipped to the Nyquist frequency."""
    db_min: float = 20.0
    """Level drawn as the colour scale's bottom [dB re 20 uPa (audio) or 1 m/s^2]: fixed, so views compare."""
    db_max: float = 100.0
    """Level drawn as the colour scale's top [dB]."""
    history_s: float = 10.0
    """Time span of the rolling image [s]."""
    image_rows: int = 256
    """Image height in pixels (frequency rows; each holds the loudest bin it covers)."""
    image_period_s: float = 0.5
    """A new image every this much signal time [s]."""
    colormap: str = 'inferno'
    """matplotlib colour map of the dB scale."""
    match_tolerance: float = 0.05
    """A predicted mode and a detected tone are paired within this share of the mode's frequency [-]."""
    max_events: int = 10
    """Squeal events kept for the live tables."""

    def __post_init__(self) -> None:
        if not isinstance(self.host, str) or not self.host.strip():
            msg = f'host must be an address to listen on (e.g. 127.0.0.1), got {self.host!r}'
            raise LiveError(msg)
        if isinstance(self.port, bool) or not isinstance(self.port, int) or not 0 <= self.port <= 65535:
            msg = f'port must be an integer in 0..65535, got {self.port!r}'
            raise LiveError(msg)
        for entry in self.topics:
            topic, sep, type_name = str(entry).partition('=')
            if not sep or not topic.startswith('/') or type_name.count('/') != 2:
                msg = f'topics entry must be "/topic=package/msg/Type", got {entry!r}'
                raise LiveError(msg)
        positive = ('window_length_s', 'hop_s', 'f_max_hz', 'history_s', 'image_period_s', 'match_tolerance')
        for name in (*positive, 'f_min_hz', 'db_min', 'db_max'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
                msg = f'{name} must be a finite number, got {value!r}'
                raise LiveError(msg)
        for name in positive:
            if getattr(self, name) <= 0.0:
                msg = f'{name} must be > 0, got {getattr(self, name)!r}'
                raise LiveError(msg)
        if not 0.0 <= self.f_min_hz < self.f_max_hz:
            msg = f'f_min_hz ({self.f_min_hz}) must be >= 0 and below f_max_hz ({self.f_max_hz})'
            raise LiveError(msg)
        if self.db_min >= self.db_max:
            msg = f'db_min ({self.db_min}) must be below db_max ({self.db_max})'
            raise LiveError(msg)
        for name in ('image_rows', 'max_events'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                msg = f'{name} must be an integer >= 1, got {value!r}'
                raise LiveError(msg)
        if self.spectrogram_topic not in self.relayed():
            msg = f'spectrogram_topic {self.spectrogram_topic!r} is not among the relayed topics'
            raise LiveError(msg)
        if self.colormap not in COLORMAPS:
            msg = f'colormap must be one of {COLORMAPS}, got {self.colormap!r}'
            raise LiveError(msg)

    def relayed(self) -> dict[str, str]:
        """The relayed topics as topic -> "package/msg/Type"."""
        return dict(str(e).partition('=')[::2] for e in self.topics)

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> BridgeSettings:
        """Settings from a mapping (YAML section or ROS parameters); unknown keys are refused by name."""
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(values) - names)
        if unknown:
            msg = f'unknown bridge setting(s) {unknown}; known: {sorted(names)}'
            raise LiveError(msg)
        kwargs = dict(values)
        for name in ('port', 'image_rows', 'max_events'):
            if name in kwargs and isinstance(kwargs[name], float) and kwargs[name].is_integer():
                kwargs[name] = int(kwargs[name])
        if 'topics' in kwargs:
            kwargs['topics'] = tuple(str(t) for t in kwargs['topics'] if str(t).strip())
        return cls(**kwargs)

    @classmethod
    def from_parameters(cls, params: Mapping[str, Any]) -> BridgeSettings:
        """Settings from the node's parameter section, node-only keys left out."""
        return cls.from_mapping({k: v for k, v in params.items() if k not in NODE_PARAMETERS})

    def to_mapping(self) -> dict[str, Any]:
        """The settings as ROS parameter defaults (topics as a list)."""
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        out['topics'] = list(self.topics)
        return out
