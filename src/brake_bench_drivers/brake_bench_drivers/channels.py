"""The DAQ's channels: any number, each with a name, a kind, a sensitivity and a unit.

Chunks are published on one SignalChunk topic per kind (/bench/audio for microphones, /bench/vibration for
accelerometers, /bench/force, /bench/signal for other), the channel named inside each chunk: subscribers keep a
fixed set of topics whatever the channel count, and a kind's consumers (the detector reads microphones and
accelerometers) get all its channels from one subscription.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from brake_bench_drivers.calibration import STANDARD_GRAVITY_M_S2, ChannelCalibration
from brake_bench_drivers.errors import DriverError


class ChannelKind(StrEnum):
    """What a DAQ channel measures."""

    MICROPHONE = 'microphone'
    ACCELEROMETER = 'accelerometer'
    FORCE = 'force'
    OTHER = 'other'


KIND_TOPICS = {
    ChannelKind.MICROPHONE: '/bench/audio',
    ChannelKind.ACCELEROMETER: '/bench/vibration',
    ChannelKind.FORCE: '/bench/force',
    ChannelKind.OTHER: '/bench/signal',
}
"""The SignalChunk topic of each kind (the names of brake_bench_ros.Topics where it has them)."""
_CHUNK_UNITS = {ChannelKind.MICROPHONE: ('Pa',), ChannelKind.ACCELEROMETER: ('m/s^2', 'g'), ChannelKind.FORCE: ('N',)}


@dataclass(frozen=True)
class DaqChannel:
    """One DAQ channel: its name, kind, sensitivity [V per unit] and unit, at a device column."""

    name: str
    kind: ChannelKind
    sensitivity_v_per_unit: float
    unit: str
    """Unit of the sensitivity: Pa (microphone), g or m/s^2 (accelerometer), N (force), any (other)."""
    column: int
    input_range_v: float = 10.0
    sim_gain_db: float = 0.0
    """Simulated bench only: level of this sensor against the plant's reference sensor of its kind [dB]."""

    @property
    def chunk_unit(self) -> str:
        """Unit of the published samples: accelerometers in m/s^2 whatever the sensitivity's unit."""
        return 'm/s^2' if self.kind is ChannelKind.ACCELEROMETER else self.unit

    @property
    def topic(self) -> str:
        """The SignalChunk topic this channel is published on."""
        return KIND_TOPICS[self.kind]

    def calibration(self) -> ChannelCalibration:
        """Volts to the chunk unit (a sensitivity per g becomes one per m/s^2)."""
        per_unit = self.sensitivity_v_per_unit
        if self.kind is ChannelKind.ACCELEROMETER and self.unit == 'g':
            per_unit /= STANDARD_GRAVITY_M_S2
        return ChannelCalibration(self.name, self.chunk_unit, per_unit, self.input_range_v)


def default_channels(
    audio_v_per_pa: float, vibration_v_per_g: float, input_range_v: float, columns: Sequence[int] = (0, 1)
) -> list[DaqChannel]:
    """The two-channel bench: microphone 'audio' and accelerometer 'vibration'."""
    return [
        DaqChannel('audio', ChannelKind.MICROPHONE, audio_v_per_pa, 'Pa', int(columns[0]), input_range_v),
        DaqChannel('vibration', ChannelKind.ACCELEROMETER, vibration_v_per_g, 'g', int(columns[1]), input_range_v),
    ]


def channels_from_parameters(
    names: Sequence[str],
    kinds: Sequence[str],
    sensitivities: Sequence[float],
    units: Sequence[str],
    columns: Sequence[int],
    input_range_v: float,
    sim_gains_db: Sequence[float] = (),
) -> list[DaqChannel]:
    """Channels from the daq_driver's parallel list parameters; DriverError names the parameter and value."""
    n = len(names)
    for pname, values in (
        ('channel_kinds', kinds),
        ('channel_sensitivities', sensitivities),
        ('channel_units', units),
        ('input_channels', columns),
    ):
        if len(values) != n:
            msg = f'parameter {pname} has {len(values)} entries, channel_names has {n}'
            raise DriverError(msg)
    if sim_gains_db and len(sim_gains_db) != n:
        msg = f'parameter channel_sim_gains_db has {len(sim_gains_db)} entries, channel_names has {n}'
        raise DriverError(msg)
    if len(set(names)) != n or any(not name for name in names):
        msg = f'parameter channel_names = {list(names)} must be {n} distinct non-empty names'
        raise DriverError(msg)
    out = []
    for k in range(n):
        try:
            kind = ChannelKind(kinds[k])
        except ValueError as exc:
            known = ', '.join(c.value for c in ChannelKind)
            msg = f'parameter channel_kinds[{k}] = {kinds[k]!r} is unknown (known: {known})'
            raise DriverError(msg) from exc
        allowed = _CHUNK_UNITS.get(kind)
        if allowed is not None and units[k] not in allowed:
            msg = f'parameter channel_units[{k}] = {units[k]!r}: a {kind.value} is in {" or ".join(allowed)}'
            raise DriverError(msg)
        s = float(sensitivities[k])
        if not (math.isfinite(s) and s > 0.0):
            msg = f'parameter channel_sensitivities[{k}] = {s} must be a positive number of V per {units[k]}'
            raise DriverError(msg)
        if int(columns[k]) < 0:
            msg = f'parameter input_channels[{k}] = {columns[k]} must be a device column >= 0'
            raise DriverError(msg)
        gain = float(sim_gains_db[k]) if sim_gains_db else 0.0
        out.append(DaqChannel(names[k], kind, s, units[k], int(columns[k]), input_range_v, gain))
    return out


def sim_volts(
    channels: Sequence[DaqChannel],
    microphone_pa: np.ndarray,
    acceleration_ms2: np.ndarray,
    rng: np.random.Generator,
    *,
    noise_pa: float = 20e-6 * 10 ** (35.0 / 20.0),
    noise_ms2: float = 0.5,
) -> np.ndarray:
    """The simulated DAQ input of every channel (n, len(channels)) from the plant's reference sensors.

    Each microphone (accelerometer) hears the plant's microphone (back-plate acceleration) at its sim_gain_db
    plus noise of its own (35 dB SPL ambient; 0.5 m/s^2), through its own sensitivity, saturating at the range.
    Force and other channels carry their noise only.
    """
    n = len(microphone_pa)
    out = np.empty((n, len(channels)))
    for k, ch in enumerate(channels):
        gain = 10.0 ** (ch.sim_gain_db / 20.0)
        if ch.kind is ChannelKind.MICROPHONE:
            units = gain * microphone_pa + noise_pa * rng.standard_normal(n)
        elif ch.kind is ChannelKind.ACCELEROMETER:
            units = gain * acceleration_ms2 + noise_ms2 * rng.standard_normal(n)
        else:
            units = 1e-3 * rng.standard_normal(n)
        volts = ch.calibration().to_volts(units)
        out[:, k] = np.clip(volts, -ch.input_range_v, ch.input_range_v)
    return out
