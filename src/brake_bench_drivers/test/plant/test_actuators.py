"""Tests of the pressure lag, the speed ramp and the disc thermal model."""

from __future__ import annotations

import math

import pytest

from brake_bench_drivers.plant.actuators import PressureActuator, SpeedDrive
from brake_bench_drivers.plant.config import ActuatorConfig, ThermalConfig
from brake_bench_drivers.plant.thermal import DiscThermal


def test_pressure_follows_setpoint_with_lag_and_rate_limit() -> None:
    """4 bar is reached through the lag: rate-limited at first, within 1 % after 2 s."""
    act = PressureActuator(ActuatorConfig(pressure_time_constant_s=0.3, pressure_rate_bar_per_s=4.0))
    act.setpoint_bar = 4.0
    act.step(0.1)
    assert act.pressure_bar == pytest.approx(0.4)  # 4 bar/s rate limit
    for _ in range(190):
        act.step(0.01)
    assert act.pressure_bar == pytest.approx(4.0, rel=0.01)
    assert act.pressure_bar <= 4.0


def test_speed_ramps_at_inverter_rate() -> None:
    """0 -> 50 rpm at 40 rpm/s takes 1.25 s."""
    drive = SpeedDrive(ActuatorConfig(speed_ramp_rpm_per_s=40.0))
    drive.setpoint_rpm = 50.0
    drive.step(1.0)
    assert drive.speed_rpm == pytest.approx(40.0)
    drive.step(1.0)
    assert drive.speed_rpm == pytest.approx(50.0)


def test_friction_power() -> None:
    """2 mu p A r omega: 4 bar, 50 rpm with the default brake is about 513 W."""
    th = DiscThermal(ThermalConfig())
    expected = 2 * 0.4 * 4e5 * 2.55e-3 * 0.12 * 50 * 2 * math.pi / 60
    assert th.friction_power_w(4.0, 50.0) == pytest.approx(expected)


def test_disc_heats_while_braking_and_cools_toward_room() -> None:
    """Braking warms the disc; released, it cools toward room temperature, never below."""
    cfg = ThermalConfig(initial_temperature_c=30.0, room_temperature_c=22.0)
    th = DiscThermal(cfg)
    th.step(60.0, 4.0, 50.0)
    hot = th.temperature_c
    assert hot > 35.0
    th.step(3000.0, 0.0, 0.0)
    assert cfg.room_temperature_c < th.temperature_c < hot
    th.step(1e6, 0.0, 0.0)
    assert th.temperature_c == pytest.approx(22.0, abs=0.01)
