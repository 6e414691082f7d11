"""Simulated impact-hammer tests by modal synthesis: force pulses, responses with noise, a double hit, an overload.

The responses are the exact discrete convolution of the sampled force with the accelerance of a modal model
(real, mass-normalised shapes), so an analysis of them has a known answer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from modal_analysis.records import Array, ComplexArray, HammerRecording, Take


@dataclass(frozen=True)
class ModalSystem:
    """The truth of a simulated test: modes at the measured points."""

    frequencies_hz: Array  # (modes,)
    damping_ratios: Array  # (modes,)
    shapes: Array  # (points, modes) mass-normalised [1/sqrt(kg)]
    points: tuple[str, ...]
    driving_index: int  # which point the hammer hits

    def accelerance(self, frequency_hz: Array) -> ComplexArray:
        """H (points, f) [m/s^2/N] from the driving point to every point."""
        w = 2.0 * np.pi * np.asarray(frequency_hz)[None, :]
        wr = 2.0 * np.pi * self.frequencies_hz[:, None]
        den = wr**2 - w**2 + 2j * self.damping_ratios[:, None] * wr * w  # (modes, f)
        res = self.shapes * self.shapes[self.driving_index][None, :]  # (points, modes)
        return -(w**2) * (res @ (1.0 / den))


@dataclass(frozen=True)
class HammerSettings:
    """How the simulated test is run."""

    sample_rate_hz: float = 25600.0  # 0-12.8 kHz span, as the thesis's EMA
    record_s: float = 1.0
    hits: int = 8
    pretrigger_s: float = 0.01
    pulse_s: float = 1.0e-4  # half-sine contact time of a steel tip
    force_peak_n: float = 200.0
    noise: float = 3e-4  # noise standard deviation relative to each channel's peak
    double_hit: int | None = 2  # index of the hit with a second impact
    overload: int | None = 5  # index of the hit struck too hard (clipped at the input range)
    seed: int = 1


def _pulse(n: int, start: float, fs: float, s: HammerSettings, peak: float) -> Array:
    t = np.arange(n) / fs - start
    return np.where((t >= 0) & (t <= s.pulse_s), peak * np.sin(np.pi * np.clip(t, 0, s.pulse_s) / s.pulse_s), 0.0)


def hammer_test(system: ModalSystem, s: HammerSettings | None = None, name: str = 'sim') -> HammerRecording:
    """One take per hit (as UFF 58 time records hold them), force and responses clipped at the input ranges."""
    s = s or HammerSettings()
    fs = s.sample_rate_hz
    n = round(s.record_s * fs)
    n_long = 4 * n  # linear convolution: the decayed tail does not wrap into the record
    freq = np.fft.rfftfreq(n_long, 1.0 / fs).astype(np.float64)
    H = system.accelerance(freq)
    rng = np.random.default_rng(s.seed)
    raw = []
    for k in range(s.hits):
        jitter = rng.uniform(-0.2, 0.2) / fs
        peak = s.force_peak_n * rng.uniform(0.9, 1.1) * (3.0 if k == s.overload else 1.0)
        f = _pulse(n_long, s.pretrigger_s + jitter, fs, s, peak)
        if k == s.double_hit:
            f = f + _pulse(n_long, s.pretrigger_s + 0.003, fs, s, 0.35 * peak)
        x = np.fft.irfft(H * np.fft.rfft(f)[None, :], n_long, axis=1)
        raw.append((f[:n], x[:, :n]))
    normal = [r for k, r in enumerate(raw) if k != s.overload]
    f_scale = 2.0 * max(float(np.abs(f).max()) for f, _ in normal)
    x_scale = 2.0 * np.max([np.abs(x).max(axis=1) for _, x in normal], axis=0)
    takes = []
    for k, (f_clean, x_clean) in enumerate(raw):
        f = np.clip(f_clean + rng.normal(0.0, s.noise * s.force_peak_n, f_clean.shape), -f_scale, f_scale)
        x = x_clean + rng.normal(0.0, 1.0, x_clean.shape) * (s.noise * x_scale / 2.0)[:, None]
        x = np.clip(x, -x_scale[:, None], x_scale[:, None])
        takes.append(Take(f, x, f'{name} record {k + 1}'))
    return HammerRecording(
        sample_rate_hz=fs,
        takes=tuple(takes),
        points=system.points,
        driving_point=system.points[system.driving_index],
        force_full_scale=f_scale,
        response_full_scale=tuple(float(v) for v in x_scale),
        source=name,
    )
