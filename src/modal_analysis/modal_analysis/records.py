"""Typed values the EMA steps hand each other: hammer-test time records, FRF sets, rejected hits."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


@dataclass(frozen=True)
class Take:
    """One stretch of sampled data: a force channel and response channels (one hit or many)."""

    force: Array  # (n,) [N]
    responses: Array  # (channels, n) [m/s^2]
    name: str  # where it came from, e.g. 'disc.uff record 3' or 'disc.wav'


@dataclass(frozen=True)
class HammerRecording:
    """Impact-hammer time data: takes sharing one sample rate, driving point and response points."""

    sample_rate_hz: float
    takes: tuple[Take, ...]
    points: tuple[str, ...]  # response point of each channel, e.g. '3+Z'
    driving_point: str  # where the hammer hits, e.g. '1+Z'
    force_full_scale: float | None = None  # [N] input range of the force channel, None when unknown
    response_full_scale: tuple[float, ...] | None = None  # [m/s^2] per channel
    source: str = ''


@dataclass(frozen=True)
class Rejection:
    """A hit left out of the averages, and why."""

    hit: str  # e.g. 'disc.wav hit 4 (t = 4.010 s)'
    reason: str  # e.g. 'double hit: second impact 31 % of the peak 3.0 ms after the first'


@dataclass(frozen=True)
class FrfSet:
    """Accelerance FRFs of response points to one driving point, with coherence and the hits behind them."""

    frequency_hz: Array  # (f,)
    frf: ComplexArray  # (channels, f) [m/s^2/N]
    points: tuple[str, ...]
    driving_point: str
    coherence: Array | None = None  # (channels, f) [-], None for FRFs read from file
    estimator: str = 'H1'
    hits_used: tuple[str, ...] = ()
    rejected: tuple[Rejection, ...] = ()
    window_decay_per_s: float = 0.0  # exponential window's added decay rate, removed from the damping
    source: str = ''
    extra: dict[str, str] = field(default_factory=dict)
