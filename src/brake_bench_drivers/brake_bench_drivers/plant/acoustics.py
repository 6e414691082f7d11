"""Microphone and accelerometer signals synthesised from the modal amplitudes, over broadband noise, in volts."""

from __future__ import annotations

import math

import numpy as np
from scipy import signal

from brake_bench_drivers.calibration import STANDARD_GRAVITY_M_S2
from brake_bench_drivers.plant.config import AcousticsConfig

P_REF_PA = 20e-6
AUDIBLE_FLOOR = 3e-4  # modal amplitudes below this are not synthesised (far under the ambient noise)


def spl_to_peak_pa(spl_db: float) -> float:
    """Peak pressure [Pa] of a sine of the given SPL [dB re 20 uPa]."""
    return math.sqrt(2.0) * P_REF_PA * 10.0 ** (spl_db / 20.0)


class _ColouredNoise:
    """Unit-rms Gaussian noise through a Butterworth low-pass, continuous across blocks."""

    def __init__(self, rng: np.random.Generator, cutoff_hz: float, sample_rate_hz: float) -> None:
        self._rng = rng
        wn = min(cutoff_hz / (sample_rate_hz / 2.0), 0.99)
        self._b, self._a = signal.butter(2, wn)
        impulse = signal.lfilter(self._b, self._a, np.r_[1.0, np.zeros(4095)])
        self._gain = 1.0 / math.sqrt(float(np.sum(impulse**2)))
        self._zi = np.zeros(max(len(self._a), len(self._b)) - 1)

    def draw(self, n: int) -> np.ndarray:
        white = self._rng.standard_normal(n)
        out, self._zi = signal.lfilter(self._b, self._a, white, zi=self._zi)
        return out * self._gain


class Acoustics:
    """The sound at the microphone and the back-plate acceleration, rendered in DAQ volts."""

    def __init__(self, config: AcousticsConfig, rng: np.random.Generator, n_modes: int) -> None:
        """Set up noise filters and per-mode phases for a DAQ sampling at config.sample_rate_hz."""
        self.config = config
        self.sample_rate_hz = config.sample_rate_hz
        self._rng = rng
        self._mic_noise = _ColouredNoise(rng, config.friction_noise_cutoff_hz, self.sample_rate_hz)
        self._vib_noise = _ColouredNoise(rng, config.friction_noise_cutoff_hz, self.sample_rate_hz)
        self._phase = rng.uniform(0.0, 2.0 * math.pi, n_modes)
        self._mic_peak_pa = spl_to_peak_pa(config.squeal_spl_db_at_limit)

    def braking_factor(self, pressure_bar: float, speed_rpm: float) -> float:
        """Broadband friction-noise power relative to braking at 4 bar and 50 rpm (0 when not rubbing)."""
        return float(np.clip(speed_rpm / 50.0, 0.0, 4.0) * np.clip(pressure_bar / 4.0, 0.0, 2.0))

    def mode_spl_db(self, amplitude: float, disc_participation: float) -> float:
        """SPL [dB re 20 uPa] of a mode's fundamental at the microphone."""
        pa = self._mic_peak_pa * amplitude * max(disc_participation, 1e-6) ** self.config.radiation_exponent
        return 20.0 * math.log10(max(pa / math.sqrt(2.0), 1e-12) / P_REF_PA)

    def render(
        self,
        sample_pos: np.ndarray,
        grid_pos: np.ndarray,
        amplitude: np.ndarray,
        frequency_hz: np.ndarray,
        disc_participation: np.ndarray,
        braking_factor: float,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Volts of microphone and accelerometer at sample positions, amplitudes interpolated on the control grid.

        Args:
            sample_pos: sample indices of the block (n,).
            grid_pos: sample indices of the control grid points spanning the block (g,).
            amplitude: modal amplitudes at the grid points (g, m).
            frequency_hz: modal frequencies at the grid points (g, m).
            disc_participation: disc share of each mode (m,), sets how well it radiates.
            braking_factor: broadband friction-noise power factor for this block.
        """
        c = self.config
        fs = self.sample_rate_hz
        n = sample_pos.size
        mic = np.zeros(n)
        vib = np.zeros(n)
        radiation = np.clip(disc_participation, 1e-6, 1.0) ** c.radiation_exponent
        for k in np.flatnonzero(amplitude.max(axis=0) > AUDIBLE_FLOOR):
            a = np.interp(sample_pos, grid_pos, amplitude[:, k])
            f = np.interp(sample_pos, grid_pos, frequency_hz[:, k])
            phase = self._phase[k] + 2.0 * math.pi * np.cumsum(f) / fs
            self._phase[k] = float(phase[-1] % (2.0 * math.pi))
            wave = np.zeros(n)
            if f.max() < c.anti_alias_fraction * fs:
                wave += a * np.sin(phase)
            for order, relative in c.harmonics:
                if order * f.max() < c.anti_alias_fraction * fs:
                    wave += relative * a**order * np.sin(order * phase)
            mic += self._mic_peak_pa * radiation[k] * wave
            vib += c.vibration_ms2_at_limit * wave
        # advance the phases of the silent modes too, so a tone's phase never depends on when it was heard
        for k in np.flatnonzero(amplitude.max(axis=0) <= AUDIBLE_FLOOR):
            self._phase[k] = float(
                (self._phase[k] + 2.0 * math.pi * float(frequency_hz[0, k]) * n / fs) % (2.0 * math.pi)
            )
        ambient_pa = P_REF_PA * 10.0 ** (c.ambient_spl_db / 20.0)
        mic += ambient_pa * self._rng.standard_normal(n)
        if braking_factor > 0.0:
            friction_pa = P_REF_PA * 10.0 ** (c.friction_noise_spl_db / 20.0) * math.sqrt(braking_factor)
            mic += friction_pa * self._mic_noise.draw(n)
            vib += c.vibration_noise_ms2 * math.sqrt(braking_factor) * self._vib_noise.draw(n)
        else:
            self._mic_noise.draw(n)
            self._vib_noise.draw(n)
        vib += c.sensor_noise_ms2 * self._rng.standard_normal(n)
        mic_v = np.clip(mic * c.microphone_v_per_pa, -c.input_range_v, c.input_range_v)
        vib_v = np.clip(vib / STANDARD_GRAVITY_M_S2 * c.accelerometer_v_per_g, -c.input_range_v, c.input_range_v)
        return mic_v, vib_v
