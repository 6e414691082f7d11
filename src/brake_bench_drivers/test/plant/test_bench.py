"""Tests of the simulated bench: determinism, sensors, squeal inside the thesis window and silence outside."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from brake_bench_drivers.calibration import microphone
from brake_bench_drivers.plant import PlantConfig, SimulatedBench, run_application
from brake_bench_drivers.plant.truth import load_truth

TRUTH = load_truth()  # the default truth (config/sim/truth.yaml)


def _bench(seed: int = 0, fs: float = 20000.0) -> SimulatedBench:
    return SimulatedBench(PlantConfig().with_sample_rate(fs), seed=seed, truth=TRUTH)


def _peak_hz(audio_pa: np.ndarray, fs: float, band: tuple[float, float] = (1000.0, 9000.0)) -> tuple[float, float]:
    """Frequency of the strongest Welch peak in the band and its prominence over the band median [dB]."""
    f, pxx = signal.welch(audio_pa, fs=fs, nperseg=4096)
    sel = (f >= band[0]) & (f <= band[1])
    k = np.argmax(pxx[sel])
    return float(f[sel][k]), float(10 * np.log10(pxx[sel][k] / np.median(pxx[sel])))


def test_same_seed_same_signals() -> None:
    """Two benches with one seed and one history give identical volts; another seed differs."""
    blocks = []
    for seed in (4, 4, 5):
        bench = _bench(seed)
        result = run_application(bench, 3.9, 50.0, hold_s=1.0, render=True)
        blocks.append(result.audio_v)
    np.testing.assert_array_equal(blocks[0], blocks[1])
    assert not np.array_equal(blocks[0], blocks[2])


def test_event_level_matches_signal_level() -> None:
    """Stepping without rendering gives the same tones as rendering (same seed and history)."""
    fast = run_application(_bench(2), 3.9, 50.0, hold_s=3.0, render=False)
    full = run_application(_bench(2), 3.9, 50.0, hold_s=3.0, render=True)
    assert [(t.label, round(t.frequency_hz, 6), round(t.peak_spl_db, 6)) for t in fast.tones] == [
        (t.label, round(t.frequency_hz, 6), round(t.peak_spl_db, 6)) for t in full.tones
    ]
    assert fast.audio_v is None


@pytest.mark.parametrize(('pressure_bar', 'speed_rpm'), [(3.5, 45.0), (3.9, 50.0), (4.2, 50.0), (4.0, 80.0)])
def test_squeals_near_3400_hz_inside_thesis_window(pressure_bar: float, speed_rpm: float) -> None:
    """Inside 3.3-4.3 bar / 40-50 rpm, and 3.5-4.0 bar up to 85 rpm, the mic shows a loud, prominent ~3.4 kHz tone."""
    result = run_application(_bench(1), pressure_bar, speed_rpm, hold_s=3.0, render=True)
    assert result.squeal
    audio_pa = microphone().to_units(result.audio_v)
    hold = audio_pa[int(1.5 * result.sample_rate_hz) : int(3.0 * result.sample_rate_hz)]
    peak, prominence = _peak_hz(hold, result.sample_rate_hz)
    assert 3250.0 < peak < 3550.0
    assert prominence > 30.0
    spl = 20 * np.log10(np.sqrt(np.mean(hold.astype(np.float64) ** 2)) / 20e-6)
    assert spl > 85.0


def test_second_harmonic_near_6800_hz() -> None:
    """A 3.4 kHz squeal carries its 2nd harmonic near 6.8 kHz."""
    result = run_application(_bench(1), 3.9, 50.0, hold_s=3.0, render=True)
    audio_pa = microphone().to_units(result.audio_v)[int(1.5 * 20000) : int(3.0 * 20000)]
    fundamental, _ = _peak_hz(audio_pa, 20000.0)
    harmonic, prominence = _peak_hz(audio_pa, 20000.0, band=(6000.0, 7600.0))
    assert harmonic == pytest.approx(2 * fundamental, abs=10.0)
    assert prominence > 20.0


@pytest.mark.parametrize(('pressure_bar', 'speed_rpm'), [(2.0, 50.0), (6.5, 50.0), (3.9, 150.0), (3.9, 20.0)])
def test_quiet_well_outside_window(pressure_bar: float, speed_rpm: float) -> None:
    """Well outside the window there is no tone during the hold: broadband only, under 75 dB."""
    result = run_application(_bench(1), pressure_bar, speed_rpm, hold_s=3.0, render=True)
    audio_pa = microphone().to_units(result.audio_v)
    hold = audio_pa[int(2.0 * 20000) : int(3.0 * 20000)].astype(np.float64)
    spl = 20 * np.log10(np.sqrt(np.mean(hold**2)) / 20e-6)
    assert spl < 75.0
    _, prominence = _peak_hz(hold, 20000.0)
    assert prominence < 15.0


def test_pressure_reading_fluctuates_more_during_squeal() -> None:
    """Caliper vibration during squeal puts ripple into the brake-line pressure reading."""

    def ripple(p: float, v: float) -> float:
        bench = _bench(3)
        run_application(bench, p, v, hold_s=2.0, release_s=0.0)
        bench.set_setpoints(pressure_bar=p)
        readings = []
        for _ in range(200):
            bench.step(0.01, render=False)
            readings.append(bench.read_pressure_bar())
        return float(np.std(readings))

    assert ripple(3.9, 50.0) > 3 * ripple(3.9, 150.0)


def test_ir_reading_error_bounded_by_accuracy() -> None:
    """The IR thermometer's error stays within +-1.5 degC."""
    bench = _bench(0)
    errors = [bench.read_disc_temperature_c() - bench.thermal.temperature_c for _ in range(2000)]
    assert max(abs(e) for e in errors) <= 1.5
    assert np.std(errors) == pytest.approx(0.5, rel=0.15)


def test_51k2_rendering_keeps_third_harmonic_under_nyquist() -> None:
    """At 51.2 kHz the DAQ also sees the 3rd harmonic near 10.2 kHz; at 20 kHz it is filtered out."""
    hi = run_application(_bench(1, 51200.0), 3.9, 50.0, hold_s=3.0, render=True)
    audio = microphone().to_units(hi.audio_v)[int(1.5 * 51200) : int(3.0 * 51200)]
    peak, prominence = _peak_hz(audio, 51200.0, band=(9500.0, 11000.0))
    assert 9900.0 < peak < 10500.0
    assert prominence > 15.0


def test_fig_5_4_high_speed_run_squeals_at_3_to_4_bar() -> None:
    """At 338 rpm (thesis Fig. 5.4) the disc mode squeals at 3.5 bar and is quiet at 4.6 bar and at 160 rpm."""

    def tones(p: float, v: float) -> list[str]:
        return [t.label for t in run_application(_bench(1), p, v, hold_s=4.0).tones]

    assert tones(3.5, 338.0) == ['disc 5ND']
    assert tones(4.6, 338.0) == []
    assert tones(3.5, 160.0) == []
