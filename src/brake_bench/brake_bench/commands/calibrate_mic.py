"""`brake-bench calibrate-mic`: the microphone sensitivity from a recording of a sound calibrator.

A calibrator (e.g. B&K 4231: 94 dB re 20 uPa at 1 kHz) on the microphone gives a known sound pressure; the
recorded tone's RMS voltage over that pressure is the sensitivity. The recording must hold the calibrator's
tone (frequency within 2 %) steadily (0.1-s levels within 0.5 dB of each other) to be trusted. The result goes
into the bench configuration's daq_driver section (audio_sensitivity_v_per_pa) with the date and the conditions.
"""

from __future__ import annotations

import argparse
import math
import re
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from bench_config.errors import BenchError

HELP = 'Microphone sensitivity from a sound-calibrator recording, stored in the bench configuration with the date'

FREQUENCY_TOLERANCE = 0.02
"""The recorded tone may differ from the calibrator's nominal frequency by this share."""
STEADINESS_DB = 0.5
"""Spread (max - min) of the 0.1-s tone levels allowed [dB]."""
BLOCK_S = 0.1
MIN_DURATION_S = 1.0
BAND_SHARE = 0.1
"""The tone's RMS is taken from the spectrum within this share of its frequency (hum and noise left out)."""
SECTION = 'daq_driver'
KEY = 'audio_sensitivity_v_per_pa'
DATE_KEY = 'audio_calibration'


class CalibrationError(BenchError):
    """The recording cannot calibrate the microphone (wrong tone, unsteady, too short, unreadable)."""


@dataclass(frozen=True)
class Calibration:
    """What a calibrator recording gave."""

    sensitivity_v_per_pa: float
    frequency_hz: float
    """Frequency of the recorded tone [Hz]."""
    tone_rms_v: float
    level_spread_db: float
    """Max - min of the 0.1-s tone levels [dB]."""
    duration_s: float

    @property
    def sensitivity_mv_per_pa(self) -> float:
        """Sensitivity [mV/Pa]."""
        return 1000.0 * self.sensitivity_v_per_pa


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `calibrate-mic`."""
    from brake_bench.bringup import default_config_path

    parser.add_argument('file', type=Path, metavar='FILE', help='WAV/FLAC recording of the calibrator, in volts')
    parser.add_argument('--level-db', type=float, default=94.0, help='calibrator level [dB re 20 uPa] (default: 94)')
    parser.add_argument('--frequency-hz', type=float, default=1000.0, help='calibrator frequency [Hz] (default: 1000)')
    parser.add_argument('--column', type=int, default=0, help='channel of the file holding the microphone (default: 0)')
    parser.add_argument(
        '--volts-per-unit',
        type=float,
        default=1.0,
        help='volts of one unit sample (a full-scale integer sample is 1 unit; default: %(default)s)',
    )
    parser.add_argument(
        '--config',
        type=Path,
        default=default_config_path(),
        help='bench configuration to store the sensitivity in (default: %(default)s)',
    )
    parser.add_argument('--no-store', action='store_true', help='print the sensitivity only')


def _tone_rms(x: np.ndarray, fs: float, f0: float | None = None) -> tuple[float, float]:
    """(frequency [Hz], RMS [unit] within BAND_SHARE of it) of the loudest tone above 20 Hz (or near f0).

    With f0 (the 0.1-s blocks of a tone already found) the peak is searched within 3 tolerances of it.
    """
    n = len(x)
    win = np.hanning(n)
    spec = np.fft.rfft(x * win)
    power = np.abs(spec) ** 2
    freqs = np.fft.rfftfreq(n, 1.0 / fs)
    if f0 is None:
        search = freqs >= 20.0
    else:
        search = (freqs >= f0 * (1 - 3 * FREQUENCY_TOLERANCE)) & (freqs <= f0 * (1 + 3 * FREQUENCY_TOLERANCE))
    k = int(np.argmax(np.where(search, power, -1.0)))
    if 0 < k < len(power) - 1:  # parabolic interpolation of the log-power peak
        a, b, c = np.log(power[k - 1 : k + 2] + 1e-300)
        delta = 0.5 * (a - c) / (a - 2 * b + c) if (a - 2 * b + c) != 0 else 0.0
    else:
        delta = 0.0
    f = (k + delta) * fs / n
    band = np.abs(freqs - f) <= BAND_SHARE * f
    # Parseval with the window's power: sum |X|^2 over the band -> mean square of the tone.
    mean_square = 2.0 * float(np.sum(power[band])) / (n * float(np.sum(win**2)))
    return f, math.sqrt(mean_square)


def calibrate(samples_v: np.ndarray, fs: float, level_db: float, frequency_hz: float) -> Calibration:
    """The sensitivity [V/Pa] of a microphone recording a calibrator of level_db at frequency_hz."""
    x = np.asarray(samples_v, dtype=np.float64)
    duration = len(x) / fs
    if duration < MIN_DURATION_S:
        msg = f'the recording lasts {duration:.2f} s; a calibration needs at least {MIN_DURATION_S:g} s of tone'
        raise CalibrationError(msg)
    if not np.all(np.isfinite(x)):
        msg = 'the recording holds NaN or infinite samples'
        raise CalibrationError(msg)
    x = x - np.mean(x)
    f, rms = _tone_rms(x, fs)
    if abs(f - frequency_hz) > FREQUENCY_TOLERANCE * frequency_hz or rms <= 0.0:
        msg = (
            f"the loudest tone is at {f:.1f} Hz, not within {100 * FREQUENCY_TOLERANCE:g} % of the calibrator's "
            f'{frequency_hz:g} Hz (wrong file, calibrator off or not seated?)'
        )
        raise CalibrationError(msg)
    n = round(BLOCK_S * fs)
    levels = [20 * math.log10(max(_tone_rms(x[i : i + n], fs, f)[1], 1e-300)) for i in range(0, len(x) - n + 1, n)]
    spread = max(levels) - min(levels)
    if spread > STEADINESS_DB:
        msg = (
            f'the tone is not steady: its 0.1-s levels spread over {spread:.2f} dB (allowed {STEADINESS_DB:g} dB); '
            'hold the calibrator still and record again'
        )
        raise CalibrationError(msg)
    pressure_pa = 20e-6 * 10.0 ** (level_db / 20.0)
    return Calibration(rms / pressure_pa, f, rms, spread, duration)


def store(config: Path, cal: Calibration, note: str) -> None:
    """Write the sensitivity and a dated note into the config's daq_driver section, comments and layout kept."""
    import yaml

    lines = config.read_text().splitlines(keepends=True)
    section = next((i for i, line in enumerate(lines) if line.rstrip() == f'{SECTION}:'), None)
    if section is None:
        msg = f'{config}: no {SECTION}: section to store the microphone sensitivity in'
        raise CalibrationError(msg)
    end = next((i for i in range(section + 1, len(lines)) if re.match(r'^\S', lines[i])), len(lines))
    key_line = next((i for i in range(section, end) if re.match(rf'^\s+{KEY}:', lines[i])), None)
    if key_line is None:
        msg = f'{config}: {SECTION} has no {KEY} to update'
        raise CalibrationError(msg)
    m = re.match(rf'^(\s+){KEY}:\s*\S+(\s*#.*)?$', lines[key_line].rstrip('\n'))
    indent = m.group(1) if m else '    '
    lines[key_line] = f'{indent}{KEY}: {cal.sensitivity_v_per_pa:.6g}     # calibrated: see {DATE_KEY}\n'
    date_line = f'{indent}{DATE_KEY}: "{note}"\n'
    existing = next((i for i in range(section, end) if re.match(rf'^\s+{DATE_KEY}:', lines[i])), None)
    if existing is None:
        lines.insert(key_line + 1, date_line)
    else:
        lines[existing] = date_line
    text = ''.join(lines)
    check = yaml.safe_load(text)[SECTION]['ros__parameters'][KEY]
    if not math.isclose(float(check), cal.sensitivity_v_per_pa, rel_tol=1e-5):
        msg = f'{config}: the stored sensitivity reads back as {check!r}; file left unchanged'
        raise CalibrationError(msg)
    config.write_text(text)


def run(args: argparse.Namespace) -> int:
    """Calibrate and store; a recording that cannot calibrate raises CalibrationError (one line, exit 2)."""
    import soundfile

    path: Path = args.file
    if not path.is_file():
        msg = f'{path}: no such file'
        raise CalibrationError(msg)
    if not (math.isfinite(args.level_db) and math.isfinite(args.frequency_hz) and args.frequency_hz > 0):
        msg = f'--level-db {args.level_db} / --frequency-hz {args.frequency_hz}: not a calibrator'
        raise CalibrationError(msg)
    try:
        data, fs = soundfile.read(str(path), dtype='float64', always_2d=True)
    except Exception as exc:
        msg = f'{path}: cannot read as WAV/FLAC: {exc}'
        raise CalibrationError(msg) from None
    if not 0 <= args.column < data.shape[1]:
        msg = f'--column {args.column}: {path} has {data.shape[1]} channel(s)'
        raise CalibrationError(msg)
    try:
        cal = calibrate(data[:, args.column] * args.volts_per_unit, float(fs), args.level_db, args.frequency_hz)
    except CalibrationError as exc:
        raise CalibrationError(f'{path}: {exc}') from None
    note = (
        f'{time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime())} UTC, {args.level_db:g} dB at '
        f'{args.frequency_hz:g} Hz, tone {cal.frequency_hz:.1f} Hz steady within {cal.level_spread_db:.2f} dB, '
        f'file {path.name}'
    )
    print(
        f'{path}: sensitivity {cal.sensitivity_mv_per_pa:.3f} mV/Pa '
        f'({20 * math.log10(cal.sensitivity_v_per_pa):.2f} dB re 1 V/Pa), tone {cal.frequency_hz:.1f} Hz, '
        f'{cal.tone_rms_v * 1000:.3f} mV RMS, steady within {cal.level_spread_db:.2f} dB over {cal.duration_s:.1f} s'
    )
    if not args.no_store:
        store(args.config, cal, note)
        print(f'stored in {args.config} ({SECTION}.{KEY}, {DATE_KEY})')
    return 0
