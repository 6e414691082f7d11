"""Configuration of the simulated bench: actuators, thermal model, sensors, acoustics and squeal dynamics."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import yaml

from brake_bench_drivers.calibration import B_AND_K_4189_V_PER_PA, B_AND_K_4506_V_PER_G
from brake_bench_drivers.errors import DriverError


@dataclass(frozen=True)
class ActuatorConfig:
    """Pneumatic/hydraulic pressure lag and inverter speed ramp."""

    pressure_time_constant_s: float = 0.30  # first-order lag of pneumatic cylinder + master cylinder
    pressure_rate_bar_per_s: float = 4.0  # valve flow limit
    speed_ramp_rpm_per_s: float = 40.0  # inverter ramp
    speed_ripple_rpm: float = 0.3  # motor/prop-shaft speed ripple amplitude (1 per revolution)


@dataclass(frozen=True)
class ThermalConfig:
    """Lumped disc thermal model: friction power in, convection out toward room temperature."""

    room_temperature_c: float = 22.0
    initial_temperature_c: float = 30.0
    heat_capacity_j_per_k: float = 3700.0  # ~8 kg grey cast iron disc x 460 J/(kg K)
    convection_w_per_k: float = 4.0  # still-air convection and radiation
    convection_w_per_k_per_rad_s: float = 0.8  # forced convection grows with disc speed
    piston_area_m2: float = 2.55e-3  # 57 mm caliper piston
    effective_radius_m: float = 0.12
    mu: float = 0.4
    heat_into_disc: float = 0.9  # share of friction power the disc absorbs


@dataclass(frozen=True)
class SensorConfig:
    """Noise of the CAN sensors."""

    pressure_noise_bar: float = 0.004  # Keller gauge noise (1 sigma)
    squeal_pressure_ripple_bar: float = 0.05  # caliper vibration into the brake fluid at full limit cycle (1 sigma)
    speed_noise_rpm: float = 0.15  # tachometer noise (1 sigma)
    ir_noise_c: float = 0.5  # IR thermometer noise (1 sigma), clipped to the accuracy
    ir_accuracy_c: float = 1.5  # IR thermometer accuracy (+-)


@dataclass(frozen=True)
class AcousticsConfig:
    """Microphone and accelerometer: sampling, sensitivities, squeal and background levels."""

    sample_rate_hz: float = 20000.0
    microphone_v_per_pa: float = B_AND_K_4189_V_PER_PA
    accelerometer_v_per_g: float = B_AND_K_4506_V_PER_G
    input_range_v: float = 10.0
    squeal_spl_db_at_limit: float = 98.0  # fundamental SPL at the mic for amplitude 1, disc participation 1
    vibration_ms2_at_limit: float = 250.0  # back-plate acceleration amplitude for amplitude 1 [m/s^2]
    radiation_exponent: float = 1.0  # mic pressure ~ disc_participation ** exponent (the disc radiates)
    harmonics: tuple[tuple[int, float], ...] = ((2, 0.25), (3, 0.05))  # (order, amplitude at limit relative)
    anti_alias_fraction: float = 0.45  # tones above this fraction of fs are removed by the DAQ filter
    ambient_spl_db: float = 35.0  # semi-anechoic room, broadband
    friction_noise_spl_db: float = 62.0  # broadband friction noise while braking at 50 rpm
    friction_noise_cutoff_hz: float = 8000.0
    vibration_noise_ms2: float = 0.5  # broadband back-plate vibration while braking at 50 rpm (rms)
    sensor_noise_ms2: float = 0.01  # accelerometer electrical noise (rms)


@dataclass(frozen=True)
class SquealConfig:
    """Limit-cycle dynamics of the unstable modes and per-application scatter."""

    control_step_s: float = 0.005  # step of the amplitude dynamics (grid of the synthesis)
    truth_update_s: float = 0.02  # how often the truth model is asked (operating point moves slowly)
    truth_pressure_step_bar: float = 0.01  # operating points closer than these steps share one truth answer
    truth_speed_step_rpm: float = 0.5
    truth_temperature_step_c: float = 0.5
    seed_amplitude: float = 1e-4  # amplitude broadband friction excitation keeps every mode at
    growth_reference_per_s: float = 30.0  # limit amplitude = sqrt(growth / reference), capped at max_amplitude
    max_amplitude: float = 1.4
    min_decay_per_s: float = 8.0  # a stable mode decays at least this fast
    application_threshold_bar: float = 0.5  # a pressure setpoint crossing this starts a new brake application
    frequency_scatter_hz: float = 40.0  # per-application frequency offset of each mode (pad scatter, 1 sigma)
    growth_scatter: float = 0.25  # per-application log-normal scatter of growth rates (sigma of ln)
    audible_spl_db: float = 70.0  # tone SPL above which the plant's ground truth counts a squeal


@dataclass(frozen=True)
class PlantConfig:
    """The whole simulated bench, without its truth model."""

    actuators: ActuatorConfig = field(default_factory=ActuatorConfig)
    thermal: ThermalConfig = field(default_factory=ThermalConfig)
    sensors: SensorConfig = field(default_factory=SensorConfig)
    acoustics: AcousticsConfig = field(default_factory=AcousticsConfig)
    squeal: SquealConfig = field(default_factory=SquealConfig)
    truth_path: str = ''  # YAML of the truth model ('' = config/sim/truth.yaml)

    def with_sample_rate(self, sample_rate_hz: float) -> PlantConfig:
        """A copy sampling the DAQ at another rate [Hz]."""
        return dataclasses.replace(self, acoustics=dataclasses.replace(self.acoustics, sample_rate_hz=sample_rate_hz))


if TYPE_CHECKING:
    from _typeshed import DataclassInstance

T = TypeVar('T', bound='DataclassInstance')


def _build(cls: type[T], data: dict[str, Any], where: str) -> T:
    """A dataclass from a mapping, refusing unknown keys and non-finite numbers by name."""
    if not isinstance(data, dict):
        msg = f'{where}: expected a mapping, got {data!r}'
        raise DriverError(msg)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    kwargs: dict[str, Any] = {}
    for key, value in data.items():
        if key not in fields:
            msg = f'{where}.{key}: unknown key (known: {", ".join(sorted(fields))})'
            raise DriverError(msg)
        default = getattr(cls(), key)
        if dataclasses.is_dataclass(default) and not isinstance(default, type):
            kwargs[key] = _build(type(default), value, f'{where}.{key}')
        elif key == 'harmonics':
            kwargs[key] = tuple((int(order), float(rel)) for order, rel in value)
        elif isinstance(default, float):
            try:
                number = float(value)
            except (TypeError, ValueError) as exc:
                msg = f'{where}.{key} = {value!r} is not a number'
                raise DriverError(msg) from exc
            if not math.isfinite(number):
                msg = f'{where}.{key} = {value!r} is not finite'
                raise DriverError(msg)
            kwargs[key] = number
        else:
            kwargs[key] = value
    return cls(**kwargs)


def plant_config_from_mapping(data: dict[str, Any]) -> PlantConfig:
    """A PlantConfig from a mapping (sections actuators/thermal/sensors/acoustics/squeal), defaults elsewhere."""
    return _build(PlantConfig, data, 'plant')


def load_plant_config(path: str | Path) -> PlantConfig:
    """Load the simulated bench's configuration from YAML (key `plant:`)."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as exc:
        msg = f'cannot read plant configuration {path}: {exc}'
        raise DriverError(msg) from exc
    return plant_config_from_mapping(data.get('plant', {}))
