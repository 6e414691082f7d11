"""Bench actuators: brake-line pressure through the pneumatic/hydraulic lag, disc speed through the inverter ramp."""

from __future__ import annotations

import math

from brake_bench_drivers.plant.config import ActuatorConfig


class PressureActuator:
    """Pneumatic cylinder on a hydraulic master cylinder: a first-order lag with a flow (rate) limit."""

    def __init__(self, config: ActuatorConfig) -> None:
        """Start released (0 bar)."""
        self.config = config
        self.setpoint_bar = 0.0
        self.pressure_bar = 0.0

    def step(self, dt_s: float) -> float:
        """Advance dt and return the brake-line pressure [bar]."""
        tau = max(self.config.pressure_time_constant_s, 1e-6)
        target = self.pressure_bar + (self.setpoint_bar - self.pressure_bar) * (1.0 - math.exp(-dt_s / tau))
        limit = self.config.pressure_rate_bar_per_s * dt_s
        self.pressure_bar += max(-limit, min(limit, target - self.pressure_bar))
        return self.pressure_bar


class SpeedDrive:
    """AC motor on an inverter: speed ramps toward its setpoint at a fixed rate."""

    def __init__(self, config: ActuatorConfig) -> None:
        """Start at rest."""
        self.config = config
        self.setpoint_rpm = 0.0
        self.speed_rpm = 0.0

    def step(self, dt_s: float) -> float:
        """Advance dt and return the disc speed [rpm]."""
        limit = self.config.speed_ramp_rpm_per_s * dt_s
        self.speed_rpm += max(-limit, min(limit, self.setpoint_rpm - self.speed_rpm))
        return self.speed_rpm
