"""Tests of the volts-to-units calibration."""

from __future__ import annotations

import numpy as np
import pytest

from brake_bench_drivers.calibration import ChannelCalibration, accelerometer, microphone
from brake_bench_drivers.errors import DriverError


def test_microphone_50_mv_per_pa() -> None:
    """B&K 4189: 0.05 V is 1 Pa, 10 V full scale is 200 Pa."""
    mic = microphone()
    assert mic.unit == 'Pa'
    np.testing.assert_allclose(mic.to_units(np.array([0.05, -0.1, 0.0])), [1.0, -2.0, 0.0], rtol=1e-6)
    assert mic.full_scale == pytest.approx(200.0)


def test_accelerometer_100_mv_per_g() -> None:
    """B&K 4506: 0.1 V is 1 g = 9.80665 m/s^2."""
    acc = accelerometer()
    assert acc.unit == 'm/s^2'
    assert float(acc.to_units(np.array([0.1]))[0]) == pytest.approx(9.80665, rel=1e-6)
    assert acc.full_scale == pytest.approx(980.665)


def test_round_trip_and_nan_kept() -> None:
    """to_volts inverts to_units, and NaN stays NaN (never silently replaced)."""
    mic = microphone()
    values = np.array([0.5, np.nan, -3.0])
    back = mic.to_units(mic.to_volts(values))
    assert np.isnan(back[1])
    np.testing.assert_allclose(back[[0, 2]], [0.5, -3.0], rtol=1e-6)


def test_bad_sensitivity_names_channel_and_field() -> None:
    """A zero sensitivity is refused naming channel and field."""
    with pytest.raises(DriverError, match=r"'audio'.*sensitivity_v_per_unit = 0"):
        ChannelCalibration('audio', 'Pa', 0.0)
