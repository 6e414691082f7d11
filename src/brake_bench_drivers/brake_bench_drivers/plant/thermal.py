"""Disc temperature: heated by friction power, cooled by convection toward room temperature."""

from __future__ import annotations

import math

from brake_bench_drivers.plant.config import ThermalConfig

RPM_TO_RAD_S = 2.0 * math.pi / 60.0


class DiscThermal:
    """A lumped disc: C dT/dt = eta * 2 mu p A r omega - h(omega) (T - T_room)."""

    def __init__(self, config: ThermalConfig) -> None:
        """Start at the configured initial temperature."""
        self.config = config
        self.temperature_c = config.initial_temperature_c

    def friction_power_w(self, pressure_bar: float, speed_rpm: float) -> float:
        """Friction power of both pads [W]: 2 mu (p A) r omega."""
        c = self.config
        clamp_n = max(pressure_bar, 0.0) * 1e5 * c.piston_area_m2
        return 2.0 * c.mu * clamp_n * c.effective_radius_m * max(speed_rpm, 0.0) * RPM_TO_RAD_S

    def step(self, dt_s: float, pressure_bar: float, speed_rpm: float) -> float:
        """Advance dt (exact for constant inputs) and return the disc temperature [degC]."""
        c = self.config
        h = c.convection_w_per_k + c.convection_w_per_k_per_rad_s * max(speed_rpm, 0.0) * RPM_TO_RAD_S
        equilibrium = c.room_temperature_c + c.heat_into_disc * self.friction_power_w(pressure_bar, speed_rpm) / h
        self.temperature_c = equilibrium + (self.temperature_c - equilibrium) * math.exp(
            -h * dt_s / c.heat_capacity_j_per_k
        )
        return self.temperature_c
