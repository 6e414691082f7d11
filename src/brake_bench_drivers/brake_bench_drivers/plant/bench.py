"""The simulated brake squeal bench: actuators, disc thermal model, truth-driven squeal, sensors."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from brake_bench_drivers.errors import DriverError
from brake_bench_drivers.plant.acoustics import Acoustics
from brake_bench_drivers.plant.actuators import PressureActuator, SpeedDrive
from brake_bench_drivers.plant.config import PlantConfig
from brake_bench_drivers.plant.squeal import LimitCycles
from brake_bench_drivers.plant.thermal import DiscThermal
from brake_bench_drivers.plant.truth import TruthModel, load_truth

PRESSURE_SENSOR_RANGE_BAR = (0.0, 16.0)  # Keller gauge, thesis section 5.2.1


@dataclass(frozen=True)
class Tone:
    """One tracked mode of the plant at one moment (its ground truth, not a measurement)."""

    mode_index: int  # index of the mode in the truth model's list
    label: str
    frequency_hz: float
    amplitude: float  # normalised modal amplitude (1 = reference limit cycle)
    growth_per_s: float  # growth rate the truth gives now, with this application's scatter [1/s]
    spl_db: float  # fundamental SPL at the microphone [dB re 20 uPa]
    vibration_ms2: float  # fundamental back-plate acceleration amplitude [m/s^2]


@dataclass(frozen=True)
class PlantState:
    """The true state of the bench at time_s (sensor readings add noise to this)."""

    time_s: float
    pressure_bar: float
    speed_rpm: float
    disc_temperature_c: float
    pressure_setpoint_bar: float
    speed_setpoint_rpm: float
    application_index: int  # brake applications so far (a pressure setpoint rising over the threshold)
    tones: tuple[Tone, ...]  # modes above the audible threshold, loudest first


@dataclass(frozen=True)
class Block:
    """DAQ samples of one step: microphone and accelerometer in volts, and the state at its end."""

    first_sample_index: int
    sample_rate_hz: float
    start_time_s: float
    audio_v: np.ndarray
    vibration_v: np.ndarray
    state: PlantState


class SimulatedBench:
    """A seeded, deterministic plant that behaves like the thesis's bench, stepped faster than real time.

    Time runs in whole DAQ samples; the actuators, thermal model and limit cycles advance on a control
    grid (config.squeal.control_step_s) and the signals are synthesised between grid points. Stepping
    without rendering (event level) follows exactly the same dynamics as stepping with rendering.
    """

    def __init__(self, config: PlantConfig | None = None, seed: int = 0, truth: TruthModel | None = None) -> None:
        """Build the plant; the truth defaults to config.truth_path (or config/sim/truth.yaml)."""
        self.config = config or PlantConfig()
        self.seed = seed
        self.truth = truth if truth is not None else load_truth(self.config.truth_path or None)
        fs = self.config.acoustics.sample_rate_hz
        if not (math.isfinite(fs) and 1000.0 <= fs <= 204800.0):
            msg = f'acoustics.sample_rate_hz = {fs} is outside [1000, 204800] Hz'
            raise DriverError(msg)
        self.sample_rate_hz = fs
        self._control_samples = max(1, round(self.config.squeal.control_step_s * fs))
        self._control_dt = self._control_samples / fs
        self._truth_every = max(1, round(self.config.squeal.truth_update_s / self._control_dt))
        rng_app, rng_sensor, rng_audio = (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(3))
        self._rng_app, self._rng_sensor = rng_app, rng_sensor
        self.pressure = PressureActuator(self.config.actuators)
        self.speed = SpeedDrive(self.config.actuators)
        self.thermal = DiscThermal(self.config.thermal)
        first = self.truth.modes(0.0, 0.0, self.thermal.temperature_c)
        self.n_modes = len(first)
        self.labels = tuple(m.label for m in first)
        self._disc_participation = np.array([m.disc_participation for m in first])
        self._occurrence = np.array([m.occurrence_probability for m in first])
        self.cycles = LimitCycles(self.config.squeal, self.n_modes)
        self.acoustics = Acoustics(self.config.acoustics, rng_audio, self.n_modes)
        self._truth_cache: dict[tuple[int, int, int], tuple[np.ndarray, np.ndarray]] = {}
        self._truth_growth = np.zeros(self.n_modes)
        self._truth_frequency = np.array([m.frequency_hz for m in first])
        self._frequency_offset = np.zeros(self.n_modes)
        self._growth_factor = np.ones(self.n_modes)
        self._active = np.ones(self.n_modes, dtype=bool)
        self.application_index = 0
        self.sample_index = 0
        self._grid_k = 0
        self._grid_amplitude = [self.cycles.amplitude.copy()]
        self._grid_frequency = [self._truth_frequency.copy()]
        self._grid_first_k = 0
        self._revolution_phase = 0.0
        self._was_rubbing = False

    # -- commands -------------------------------------------------------------------------------------
    def set_setpoints(self, pressure_bar: float | None = None, speed_rpm: float | None = None) -> None:
        """Command the actuators (what the setpoint frames carry); None leaves a setpoint unchanged."""
        if pressure_bar is not None:
            threshold = self.config.squeal.application_threshold_bar
            if self.pressure.setpoint_bar < threshold <= pressure_bar:
                self._new_application()
            self.pressure.setpoint_bar = max(0.0, float(pressure_bar))
        if speed_rpm is not None:
            self.speed.setpoint_rpm = max(0.0, float(speed_rpm))

    def _new_application(self) -> None:
        """Draw this brake application's scatter: mode frequency offsets, growth factors, which modes occur."""
        c = self.config.squeal
        self.application_index += 1
        self._frequency_offset = self._rng_app.normal(0.0, c.frequency_scatter_hz, self.n_modes)
        self._growth_factor = np.exp(self._rng_app.normal(0.0, c.growth_scatter, self.n_modes))
        self._active = self._rng_app.uniform(size=self.n_modes) < self._occurrence

    # -- time -----------------------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        """Plant time [s] (DAQ samples so far / sample rate)."""
        return self.sample_index / self.sample_rate_hz

    def _growth_now(self) -> np.ndarray:
        growth = self._truth_growth * self._growth_factor
        return np.where(self._active, growth, np.minimum(growth, -self.config.squeal.min_decay_per_s))

    def _ask_truth(self) -> None:
        c = self.config.squeal
        key = (
            round(self.pressure.pressure_bar / c.truth_pressure_step_bar),
            round(self.speed.speed_rpm / c.truth_speed_step_rpm),
            round(self.thermal.temperature_c / c.truth_temperature_step_c),
        )
        cached = self._truth_cache.get(key)
        if cached is None:  # ask at the cell's centre, so the answer does not depend on the history
            modes = self.truth.modes(
                key[0] * c.truth_pressure_step_bar, key[1] * c.truth_speed_step_rpm, key[2] * c.truth_temperature_step_c
            )
            if len(modes) != self.n_modes:
                msg = f'truth model {self.truth.name} returned {len(modes)} modes, expected {self.n_modes}'
                raise DriverError(msg)
            cached = (np.array([m.growth_per_s for m in modes]), np.array([m.frequency_hz for m in modes]))
            if len(self._truth_cache) > 50000:
                self._truth_cache.clear()
            self._truth_cache[key] = cached
        self._truth_growth, self._truth_frequency = cached

    def _advance_grid(self) -> None:
        """One control step: actuators, thermal, truth, limit cycles."""
        dt = self._control_dt
        p = self.pressure.step(dt)
        v = self.speed.step(dt)
        self.thermal.step(dt, p, v)
        self._revolution_phase = (self._revolution_phase + 2.0 * math.pi * v / 60.0 * dt) % (2.0 * math.pi)
        rubbing = p > 0.05 and v > 0.1
        if rubbing and (self._grid_k % self._truth_every == 0 or not self._was_rubbing):
            self._ask_truth()  # only a rubbing brake can squeal: no truth needed while released
        self._was_rubbing = rubbing
        growth = self._growth_now() if rubbing else np.full(self.n_modes, -self.config.squeal.min_decay_per_s)
        self.cycles.step(growth, dt)
        self._grid_k += 1
        self._grid_amplitude.append(self.cycles.amplitude.copy())
        self._grid_frequency.append(self._truth_frequency + self._frequency_offset)

    def step(self, dt_s: float, render: bool = True) -> Block:
        """Advance by dt (rounded to whole samples); with render, synthesise the DAQ volts of the step."""
        n = round(dt_s * self.sample_rate_hz)
        if n < 1:
            msg = f'step dt_s = {dt_s} is shorter than one sample at {self.sample_rate_hz} Hz'
            raise DriverError(msg)
        n0 = self.sample_index
        n1 = n0 + n
        cs = self._control_samples
        while self._grid_k * cs < n1:
            self._advance_grid()
        if render:
            k_lo = n0 // cs
            lo = k_lo - self._grid_first_k
            amp = np.array(self._grid_amplitude[lo:])
            freq = np.array(self._grid_frequency[lo:])
            grid_pos = (k_lo + np.arange(amp.shape[0])) * cs
            audio, vib = self.acoustics.render(
                np.arange(n0, n1, dtype=np.float64),
                grid_pos.astype(np.float64),
                amp,
                freq,
                self._disc_participation,
                self.acoustics.braking_factor(self.pressure.pressure_bar, self.speed.speed_rpm),
            )
        else:
            audio = vib = np.zeros(0)
        keep_from = n1 // cs - self._grid_first_k
        if keep_from > 0:
            del self._grid_amplitude[:keep_from]
            del self._grid_frequency[:keep_from]
            self._grid_first_k += keep_from
        self.sample_index = n1
        return Block(n0, self.sample_rate_hz, n0 / self.sample_rate_hz, audio, vib, self.state)

    # -- observation ------------------------------------------------------------------------------------
    @property
    def state(self) -> PlantState:
        """The true state now, with the tones above the audible threshold, loudest first."""
        tones = []
        growth = self._growth_now()
        freq = self._truth_frequency + self._frequency_offset
        audible = self.config.squeal.audible_spl_db
        for k, a in enumerate(self.cycles.amplitude):
            spl = self.acoustics.mode_spl_db(float(a), float(self._disc_participation[k]))
            vib = self.config.acoustics.vibration_ms2_at_limit * float(a)
            if spl >= audible or vib >= 0.1 * self.config.acoustics.vibration_ms2_at_limit:
                tones.append(Tone(k, self.labels[k], float(freq[k]), float(a), float(growth[k]), spl, vib))
        tones.sort(key=lambda t: -t.spl_db)
        return PlantState(
            self.time_s,
            self.pressure.pressure_bar,
            self.speed.speed_rpm,
            self.thermal.temperature_c,
            self.pressure.setpoint_bar,
            self.speed.setpoint_rpm,
            self.application_index,
            tuple(tones),
        )

    def unstable_modes(self) -> tuple[tuple[str, float, float], ...]:
        """(label, frequency [Hz], growth [1/s]) of the modes the truth calls unstable now, this application."""
        growth = self._growth_now()
        freq = self._truth_frequency + self._frequency_offset
        return tuple((self.labels[k], float(freq[k]), float(growth[k])) for k in np.flatnonzero(growth > 0.0))

    def read_pressure_bar(self) -> float:
        """The pressure gauge's reading [bar]: noise plus the ripple squeal puts into the brake fluid."""
        s = self.config.sensors
        squeal = float(np.sqrt(np.sum((self.cycles.amplitude * self._disc_participation) ** 2)))
        noise = s.pressure_noise_bar + s.squeal_pressure_ripple_bar * squeal
        value = self.pressure.pressure_bar + noise * self._rng_sensor.standard_normal()
        return float(np.clip(value, *PRESSURE_SENSOR_RANGE_BAR))

    def read_speed_rpm(self) -> float:
        """The tachometer's reading [rpm]: once-per-revolution ripple plus noise."""
        a = self.config.actuators
        v = self.speed.speed_rpm
        ripple = a.speed_ripple_rpm * math.sin(self._revolution_phase) if v > 0.5 else 0.0
        return max(0.0, v + ripple + self.config.sensors.speed_noise_rpm * self._rng_sensor.standard_normal())

    def read_disc_temperature_c(self) -> float:
        """The IR thermometer's reading [degC], its error bounded by its accuracy."""
        s = self.config.sensors
        error = float(np.clip(s.ir_noise_c * self._rng_sensor.standard_normal(), -s.ir_accuracy_c, s.ir_accuracy_c))
        return self.thermal.temperature_c + error
