"""An independent campaign generator: written apart from the diagnosis, so it is not scored only on its own data.

It imports nothing of gap_diagnosis (a test holds this), only the CEA engine for the physics, and has its own
matrix, noise model, hearing model and CSV writer (the runs.csv / events.csv columns of `brake-bench analyze`):

- matrix: operating points drawn at random (pressure uniform 1.5-5.5 bar, speed log-uniform 20-150 rpm, disc
  temperature uniform 25-110 degC), not a grid;
- the true point: Student-t actuator scatter (3 degrees of freedom, 0.04 bar, 0.8 rpm), the disc heating by
  2 degC per bar over the hold; recorded: the chain's errors (offsets, speed gain) plus Laplace sensor noise;
- hearing: an unstable mode radiates 94 dB + 20 x exponent x log10(disc participation) + 8 log10(growth
  [1/s] / 10) with 3 dB Gaussian scatter, and is heard above 68 dB with probability 1 - exp(-growth / 4 1/s);
  the heard tone sits at the mode's frequency with a campaign-wide drift (uniform +-4 Hz) and a per-tone
  scatter (0.15 % rms); a spurious tone in 6 % of applications; every 40th application STOPPED;
- tones closer than 40 Hz are one (the louder), each tone one event.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import solve

RUN_HEADER = (
    'source', 'run_id', 'step_index', 'start_s', 'end_s', 'pressure_bar', 'speed_rpm', 'disc_temperature_c',
    'squeal', 'n_events', 'max_spl_dba', 'squeal_frequencies_hz', 'pressure_setpoint_bar', 'speed_setpoint_rpm',
    'outcome', 'data_lost_s',
)  # fmt: skip
EVENT_HEADER = (
    'source', 'channel', 'start_s', 'end_s', 'frequency_hz', 'peak_spl_dba', 'harmonic_order', 'run_id',
    'step_index', 'peak_spl_db', 'prominence_db', 'pressure_bar', 'speed_rpm', 'disc_temperature_c',
)  # fmt: skip
HOLD_S = 6.0
PAUSE_S = 20.0
BAND_HZ = (1250.0, 16000.0)


@dataclass(frozen=True)
class Chain:
    """The generator's measurement chain: recorded = true + offset (pressure, temperature), gain x speed."""

    pressure_offset_bar: float = 0.0
    disc_temperature_offset_c: float = 0.0
    speed_gain: float = 1.0


def generate(
    out: Path,
    effects: Mapping[str, float],
    *,
    seed: int,
    n_applications: int = 60,
    chain: Chain | None = None,
    radiation_exponent: float = 1.0,
    source: str = 'independent',
) -> Path:
    """Write runs.csv and events.csv of one campaign into `out` (created); returns `out`."""
    rng = np.random.default_rng(seed)
    chain = chain or Chain()
    out.mkdir(parents=True, exist_ok=True)
    drift = rng.uniform(-4.0, 4.0)
    run_rows: list[dict[str, object]] = []
    event_rows: list[dict[str, object]] = []
    clock = 0.0
    for k in range(n_applications):
        p_set = round(float(rng.uniform(1.5, 5.5)), 2)
        v_set = round(float(math.exp(rng.uniform(math.log(20.0), math.log(150.0)))), 1)
        t_start = float(rng.uniform(25.0, 110.0))
        p_true = max(0.3, p_set + 0.04 * float(rng.standard_t(3)))
        v_true = max(1.0, v_set + 0.8 * float(rng.standard_t(3)))
        t_true = t_start + 1.0 * p_true  # half the hold's heating: the mean over the hold
        modes = solve(OperatingConditions(pressure_bar=p_true, speed_rpm=v_true, disc_temperature_c=t_true), effects)
        tones: list[tuple[float, float]] = []
        for m in modes.unstable:
            if not BAND_HZ[0] <= m.frequency_hz <= BAND_HZ[1]:
                continue
            growth = float(m.real_part_per_s)
            dp = max(float(m.disc_participation), 1e-6)
            level = 94.0 + 20.0 * radiation_exponent * math.log10(dp) + 8.0 * math.log10(max(growth, 1e-3) / 10.0)
            level += float(rng.normal(0.0, 3.0))
            if level < 68.0 or rng.random() > 1.0 - math.exp(-max(growth, 0.0) / 4.0):
                continue
            f = float(m.frequency_hz) + drift + float(rng.normal(0.0, 0.0015 * m.frequency_hz))
            tones.append((f, min(level, 110.0)))
        if rng.random() < 0.06:
            tones.append((float(rng.uniform(1500.0, 9000.0)), float(rng.uniform(69.0, 76.0))))
        tones = _merged(tones)
        aborted = k % 40 == 39
        end = clock + (HOLD_S * 0.3 if aborted else HOLD_S)
        p_rec = p_true + chain.pressure_offset_bar + float(rng.laplace(0.0, 0.01))
        v_rec = chain.speed_gain * v_true + float(rng.laplace(0.0, 0.1))
        t_rec = t_true + chain.disc_temperature_offset_c + float(rng.laplace(0.0, 1.0))
        for f, level in tones:
            t0 = clock + float(rng.uniform(0.2, 0.4 * HOLD_S))
            t1 = min(end, t0 + float(rng.uniform(0.5, 0.5 * HOLD_S)))
            event_rows.append(
                {
                    'source': source, 'channel': 'mic', 'start_s': f'{t0:.3f}', 'end_s': f'{t1:.3f}',
                    'frequency_hz': f'{f:.1f}', 'peak_spl_dba': f'{level:.1f}', 'harmonic_order': 1,
                    'run_id': source, 'step_index': k, 'peak_spl_db': f'{level - 1.0:.1f}', 'prominence_db': '',
                    'pressure_bar': f'{p_rec:.3f}', 'speed_rpm': f'{v_rec:.2f}', 'disc_temperature_c': f'{t_rec:.2f}',
                }
            )  # fmt: skip
        run_rows.append(
            {
                'source': source, 'run_id': source, 'step_index': k, 'start_s': f'{clock:.3f}', 'end_s': f'{end:.3f}',
                'pressure_bar': f'{p_rec:.3f}', 'speed_rpm': f'{v_rec:.2f}', 'disc_temperature_c': f'{t_rec:.2f}',
                'squeal': int(bool(tones)), 'n_events': len(tones),
                'max_spl_dba': f'{max(lv for _, lv in tones):.1f}' if tones else '',
                'squeal_frequencies_hz': ';'.join(f'{f:.1f}' for f, _ in tones),
                'pressure_setpoint_bar': f'{p_set:.2f}', 'speed_setpoint_rpm': f'{v_set:.1f}',
                'outcome': 'STOPPED: operator stop' if aborted else '', 'data_lost_s': 0,
            }
        )  # fmt: skip
        clock = end + PAUSE_S
    _write(out / 'runs.csv', RUN_HEADER, run_rows)
    _write(out / 'events.csv', EVENT_HEADER, event_rows)
    return out


def _merged(tones: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Tones within 40 Hz of each other heard as one, the louder."""
    out: list[tuple[float, float]] = []
    for f, level in sorted(tones):
        if out and f - out[-1][0] < 40.0:
            if level > out[-1][1]:
                out[-1] = (f, level)
            continue
        out.append((f, level))
    return out


def _write(path: Path, header: tuple[str, ...], rows: list[dict[str, object]]) -> None:
    with path.open('w', newline='') as fh:
        w = csv.DictWriter(fh, fieldnames=list(header))
        w.writeheader()
        w.writerows(rows)
