"""Detector settings: STFT, peak, level and squeal-event parameters with their defaults and checks."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from bench_config.settings import NodeSettings, require_positive
from squeal_detector.errors import DetectorError

WINDOWS = ('hamming', 'hann', 'blackmanharris', 'flattop')


@dataclass(frozen=True)
class DetectorSettings:
    """Every tunable of the detector; defaults follow the thesis (Hamming, 70 % overlap) and SAE J2521.

    The same settings drive the live node (ROS parameters of the same names) and the offline analysis.
    """

    window: str = 'hamming'
    """STFT window (thesis section 5.2.2: Hamming)."""
    window_length_s: float = 0.1
    """STFT window length [s]; 0.1 s gives 10 Hz bins."""
    overlap: float = 0.7
    """Share of a window that the next one overlaps (thesis: 70 %)."""
    f_min_hz: float = 200.0
    """Lowest frequency of the analysed band (peaks, overall levels) [Hz]."""
    f_max_hz: float = 20000.0
    """Highest frequency of the analysed band [Hz]; clipped to the Nyquist frequency."""
    squeal_f_min_hz: float = 1250.0
    """Lowest frequency of a squeal (SAE J2521: 1.25 kHz) [Hz]."""
    squeal_f_max_hz: float = 16000.0
    """Highest frequency of a squeal (SAE J2521: 16 kHz) [Hz]; clipped to the Nyquist frequency."""
    onset_level_dba: float = 70.0
    """A tone at or above this level starts a squeal (SAE J2521: 70 dB(A)) [dB(A)]."""
    vibration_onset_level_db: float = 40.0
    """A vibration tone at or above this level starts a vibration event [dB re vibration_reference_m_s2]."""
    vibration_reference_m_s2: float = 1.0
    """Reference of vibration levels: 1.0 (dB re 1 m/s^2) or 1e-6 (dB re 1 um/s^2, ISO 1683) [m/s^2]."""
    hysteresis_db: float = 5.0
    """An ongoing event lasts while its tone stays above the onset level minus this [dB]."""
    min_duration_s: float = 0.1
    """Shortest event counted [s]."""
    max_gap_s: float = 0.1
    """Longest data gap (dropped chunks) inside one event; a tone may vanish for this plus one window [s]."""
    min_prominence_db: float = 10.0
    """A peak must stand this far above the local background [dB]."""
    event_min_prominence_db: float = 15.0
    """A tone must stand this far above the local background to start an event (noise peaks never do) [dB]."""
    max_peaks: int = 16
    """Most peaks kept per frame (the loudest)."""
    background_block_hz: float = 320.0
    """Width of the blocks whose median is the local background [Hz]."""
    frequency_tolerance: float = 0.005
    """Relative frequency step a tone may take between frames and stay one event [-]."""
    frequency_tolerance_bins: float = 2.0
    """Frequency step in STFT bins a tone may take between frames (the larger of the two applies)."""
    harmonic_max_order: int = 5
    """Highest harmonic order labelled."""
    harmonic_tolerance: float = 0.005
    """Relative mismatch allowed between a tone and n times its fundamental [-]."""
    confirm_tolerance: float = 0.005
    """Relative frequency mismatch allowed between microphone and accelerometer tones (both prominent) [-]."""

    def __post_init__(self) -> None:
        if self.window not in WINDOWS:
            msg = f'window must be one of {WINDOWS}, got {self.window!r}'
            raise DetectorError(msg)
        positive = (
            'window_length_s',
            'f_max_hz',
            'squeal_f_max_hz',
            'min_prominence_db',
            'event_min_prominence_db',
            'background_block_hz',
            'frequency_tolerance',
            'harmonic_tolerance',
            'confirm_tolerance',
            'vibration_reference_m_s2',
            'frequency_tolerance_bins',
        )
        non_negative = ('f_min_hz', 'squeal_f_min_hz', 'hysteresis_db', 'min_duration_s', 'max_gap_s')
        for name in (*positive, *non_negative, 'onset_level_dba', 'vibration_onset_level_db', 'overlap'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
                msg = f'{name} must be a finite number, got {value!r}'
                raise DetectorError(msg)
        for name in positive:
            if getattr(self, name) <= 0.0:
                msg = f'{name} must be > 0, got {getattr(self, name)!r}'
                raise DetectorError(msg)
        for name in non_negative:
            if getattr(self, name) < 0.0:
                msg = f'{name} must be >= 0, got {getattr(self, name)!r}'
                raise DetectorError(msg)
        if not 0.0 <= self.overlap < 1.0:
            msg = f'overlap must be in [0, 1), got {self.overlap!r}'
            raise DetectorError(msg)
        if self.f_min_hz >= self.f_max_hz:
            msg = f'f_min_hz ({self.f_min_hz}) must be below f_max_hz ({self.f_max_hz})'
            raise DetectorError(msg)
        if self.squeal_f_min_hz >= self.squeal_f_max_hz:
            msg = f'squeal_f_min_hz ({self.squeal_f_min_hz}) must be below squeal_f_max_hz ({self.squeal_f_max_hz})'
            raise DetectorError(msg)
        for name in ('max_peaks', 'harmonic_max_order'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                msg = f'{name} must be an integer >= 1, got {value!r}'
                raise DetectorError(msg)

    @property
    def hop_fraction(self) -> float:
        """Hop between frames as a share of the window."""
        return 1.0 - self.overlap

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> DetectorSettings:
        """Settings from a mapping (YAML section or ROS parameters); unknown keys are refused by name."""
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(values) - names)
        if unknown:
            msg = f'unknown detector setting(s) {unknown}; known: {sorted(names)}'
            raise DetectorError(msg)
        kwargs = dict(values)
        for name in ('max_peaks', 'harmonic_max_order'):
            if name in kwargs and isinstance(kwargs[name], float) and kwargs[name].is_integer():
                kwargs[name] = int(kwargs[name])
        return cls(**kwargs)

    @classmethod
    def from_parameters(cls, params: Mapping[str, Any]) -> DetectorSettings:
        """Settings from the node's parameter section (config/bench.yaml squeal_detector), node-only keys left out."""
        return cls.from_mapping({k: v for k, v in params.items() if k not in NODE_PARAMETERS})

    def to_mapping(self) -> dict[str, Any]:
        """The settings as a plain dict (for summary.json and ROS parameter declaration)."""
        return dataclasses.asdict(self)


@dataclass(frozen=True)
class DetectorNodeSettings(NodeSettings):
    """The squeal_detector node's own tunables beside DetectorSettings: its topics and its publishing pace."""

    error = DetectorError

    ongoing_period_s: float = 0.5
    """ONGOING updates of an event at most this often [s]."""
    publish_peaks: bool = True
    """Publish /bench/squeal/peaks (one message per STFT frame)."""
    idle_end_s: float = 2.0
    """No samples for this long (wall time): open events are ended [s]."""
    audio_topic: str = '/bench/audio'
    """Microphone SignalChunk topic."""
    vibration_topic: str = '/bench/vibration'
    """Accelerometer SignalChunk topic."""

    def __post_init__(self) -> None:
        require_positive(self, ('ongoing_period_s', 'idle_end_s'), DetectorError)
        for name in ('audio_topic', 'vibration_topic'):
            if not getattr(self, name).startswith('/'):
                msg = f'parameter {name} = {getattr(self, name)!r} must be a topic name starting with /'
                raise DetectorError(msg)


NODE_PARAMETERS = (*(f.name for f in dataclasses.fields(DetectorNodeSettings)), 'use_sim_time')
"""Parameters of the squeal_detector node's section that are not detector settings."""
