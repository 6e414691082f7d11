"""DAQ channel calibration: volts to physical units from sensor sensitivities."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from brake_bench_drivers.errors import DriverError

STANDARD_GRAVITY_M_S2 = 9.80665
"""Standard gravity g [m/s^2], the unit of accelerometer sensitivities quoted per g."""

B_AND_K_4189_V_PER_PA = 0.050
"""B&K 4189 1/2-inch free-field microphone: 50 mV/Pa."""

B_AND_K_4506_V_PER_G = 0.100
"""B&K 4506 piezo accelerometer: 100 mV/g."""


@dataclass(frozen=True)
class ChannelCalibration:
    """One DAQ channel: its name, physical unit, sensitivity and the DAQ input range."""

    channel: str
    unit: str
    sensitivity_v_per_unit: float
    input_range_v: float = 10.0

    def __post_init__(self) -> None:
        """Refuse a non-positive or non-finite sensitivity or range."""
        for field, value in (
            ('sensitivity_v_per_unit', self.sensitivity_v_per_unit),
            ('input_range_v', self.input_range_v),
        ):
            if not (math.isfinite(value) and value > 0.0):
                msg = f'channel {self.channel!r}: {field} = {value} must be a positive number'
                raise DriverError(msg)

    @property
    def full_scale(self) -> float:
        """The largest measurable magnitude in the physical unit (DAQ range / sensitivity)."""
        return self.input_range_v / self.sensitivity_v_per_unit

    def to_units(self, volts: np.ndarray) -> np.ndarray:
        """Calibrated samples (float32) in the channel's unit; NaN stays NaN."""
        return (np.asarray(volts, dtype=np.float64) / self.sensitivity_v_per_unit).astype(np.float32)

    def to_volts(self, values: np.ndarray) -> np.ndarray:
        """The DAQ input voltage for samples in the physical unit (the simulated sensor's output)."""
        return np.asarray(values, dtype=np.float64) * self.sensitivity_v_per_unit


def microphone(
    sensitivity_v_per_pa: float = B_AND_K_4189_V_PER_PA, input_range_v: float = 10.0, channel: str = 'audio'
) -> ChannelCalibration:
    """Calibration of a microphone channel in Pa (default B&K 4189, 50 mV/Pa)."""
    return ChannelCalibration(channel, 'Pa', sensitivity_v_per_pa, input_range_v)


def accelerometer(
    sensitivity_v_per_g: float = B_AND_K_4506_V_PER_G, input_range_v: float = 10.0, channel: str = 'vibration'
) -> ChannelCalibration:
    """Calibration of an accelerometer channel in m/s^2 (default B&K 4506, 100 mV/g)."""
    return ChannelCalibration(channel, 'm/s^2', sensitivity_v_per_g / STANDARD_GRAVITY_M_S2, input_range_v)
