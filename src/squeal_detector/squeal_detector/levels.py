"""Levels in dB: sound pressure level re 20 uPa and vibration levels re 1 m/s^2 or 1 um/s^2."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from squeal_detector.errors import DetectorError

P_REF_PA = 20e-6
"""Reference sound pressure of SPL [Pa]."""


class ChannelKind(enum.Enum):
    """What a channel measures: sound pressure (microphone) or acceleration (accelerometer)."""

    SOUND = 'sound'
    VIBRATION = 'vibration'


@dataclass(frozen=True)
class LevelReference:
    """The reference quantity of a channel's dB levels."""

    kind: ChannelKind
    value: float
    """Reference RMS value in the channel's unit (Pa or m/s^2)."""
    label: str
    """Human-readable reference, e.g. '20 uPa', '1 m/s^2', '1 um/s^2'."""

    @property
    def a_weighted(self) -> bool:
        """Whether dB(A) applies (sound only)."""
        return self.kind is ChannelKind.SOUND


SOUND_REFERENCE = LevelReference(ChannelKind.SOUND, P_REF_PA, '20 uPa')


def vibration_reference(reference_m_s2: float) -> LevelReference:
    """The vibration level reference for 1 m/s^2 or 1 um/s^2 (ISO 1683), or any positive value."""
    if not (math.isfinite(reference_m_s2) and reference_m_s2 > 0.0):
        msg = f'vibration_reference_m_s2 must be a positive number, got {reference_m_s2!r}'
        raise DetectorError(msg)
    if reference_m_s2 == 1.0:
        label = '1 m/s^2'
    elif reference_m_s2 == 1e-6:
        label = '1 um/s^2'
    else:
        label = f'{reference_m_s2:g} m/s^2'
    return LevelReference(ChannelKind.VIBRATION, reference_m_s2, label)


def reference_for_unit(unit: str, vibration_reference_m_s2: float = 1.0) -> LevelReference:
    """The level reference of a SignalChunk unit: 'Pa' -> 20 uPa, 'm/s^2' -> the vibration reference."""
    if unit == 'Pa':
        return SOUND_REFERENCE
    if unit in ('m/s^2', 'm/s2', 'm s-2'):
        return vibration_reference(vibration_reference_m_s2)
    msg = f"unit must be 'Pa' or 'm/s^2', got {unit!r}"
    raise DetectorError(msg)


def level_db(mean_square: ArrayLike, reference: float) -> NDArray[np.float64]:
    """Level in dB of a mean-square value (power) re a reference RMS value; -inf for zero."""
    ms = np.asarray(mean_square, dtype=np.float64)
    with np.errstate(divide='ignore'):
        return 10.0 * np.log10(ms / (reference * reference))


def spl_db(rms_pa: ArrayLike) -> NDArray[np.float64]:
    """Sound pressure level in dB re 20 uPa of an RMS pressure [Pa]."""
    p = np.asarray(rms_pa, dtype=np.float64)
    with np.errstate(divide='ignore'):
        return 20.0 * np.log10(p / P_REF_PA)


def rms_from_spl(spl: ArrayLike) -> NDArray[np.float64]:
    """RMS pressure [Pa] of a sound pressure level in dB re 20 uPa."""
    return P_REF_PA * 10.0 ** (np.asarray(spl, dtype=np.float64) / 20.0)
