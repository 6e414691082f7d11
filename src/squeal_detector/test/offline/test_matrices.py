"""SAE J2521-style matrices: band x level class and the 2-D squeal matrices."""

from __future__ import annotations

import math

import pytest

from squeal_detector.offline.matrices import (
    PRESSURE,
    SPEED,
    TEMPERATURE,
    Tone,
    band_level_matrix,
    dominant_frequency,
    levels_of,
    squeal_matrix,
)
from squeal_detector.offline.runs import RunRow


def _run(k: int, p: float, v: float, temp: float, setpoints: bool = True) -> RunRow:
    return RunRow(
        'rec',
        'r',
        k,
        float(k),
        float(k + 1),
        p + 0.02,
        v + 0.4,
        temp,
        0,
        math.nan,
        pressure_setpoint_bar=p if setpoints else math.nan,
        speed_setpoint_rpm=v if setpoints else math.nan,
    )


RUNS = [_run(0, 2.0, 80, 31.0), _run(1, 4.0, 80, 36.0), _run(2, 3.8, 45, 44.0), _run(3, 4.0, 45, 47.0)]
TONES = [
    Tone('rec', 'r', 1, 3520.0, 84.0),
    Tone('rec', 'r', 2, 3515.0, 91.0),
    Tone('rec', 'r', 2, 7030.0, 72.0),
    Tone('rec', 'r', 3, 3522.0, 65.0),  # below 70 dB(A): not a J2521 squeal
]


def test_band_level_matrix_counts_applications_per_band_in_the_class_of_their_loudest_tone() -> None:
    """3.5 kHz: one application at 80-90, one at 90-100; 7 kHz (6300 Hz band): one at 70-80; 2 of 4 squeal."""
    m = band_level_matrix(RUNS, TONES)
    counts = dict(zip(m.bands_hz, m.counts, strict=True))
    assert counts[3150] == (0, 1, 1, 0)
    assert counts[6300] == (1, 0, 0, 0)
    assert sum(map(sum, m.counts)) == 3
    assert (m.applications, m.applications_with_squeal) == (4, 2)
    assert m.share_with_squeal == 0.5


def test_pressure_speed_matrix_by_setpoints() -> None:
    """Rows 2.0/3.8/4.0 bar, columns 45/80 rpm; each application in its cell with share and dominant frequency."""
    m = squeal_matrix(RUNS, TONES, PRESSURE, SPEED)
    assert m.rows == (2.0, 3.8, 4.0)
    assert m.columns == (45.0, 80.0)
    cells = {(r, c): m.cells[i][j] for i, r in enumerate(m.rows) for j, c in enumerate(m.columns)}
    assert cells[(2.0, 80.0)].applications == 1 and cells[(2.0, 80.0)].share == 0.0
    assert cells[(2.0, 45.0)].applications == 0 and math.isnan(cells[(2.0, 45.0)].share)
    assert cells[(4.0, 80.0)].share == 1.0
    assert cells[(4.0, 80.0)].dominant_frequency_hz == 3520.0
    assert cells[(3.8, 45.0)].dominant_frequency_hz == pytest.approx(3515.0)
    assert cells[(4.0, 45.0)].applications_with_squeal == 0
    assert m.applications == 4


def test_without_setpoints_levels_come_from_the_measured_values() -> None:
    """Measured pressures scattered around a matrix's levels group into those levels; temperature goes in bins."""
    runs = [_run(k, p, v, 30.0 + k, setpoints=False) for k, (p, v) in enumerate([(3.3, 40), (3.31, 60), (4.3, 40)])]
    m = squeal_matrix(runs, [], PRESSURE, SPEED)
    assert m.rows == pytest.approx((3.32, 4.32), abs=0.01)
    assert len(m.columns) == 2
    t = squeal_matrix(runs, [], PRESSURE, TEMPERATURE)
    assert t.columns == (35.0,)
    assert levels_of([1.0, 1.05, 1.5, math.nan], 0.1) == pytest.approx([1.025, 1.5])


def test_dominant_frequency_is_the_median_of_the_busiest_band() -> None:
    """Two tones near 3.5 kHz outvote one at 7 kHz."""
    assert dominant_frequency([3500.0, 3520.0, 7000.0]) == 3510.0
    assert math.isnan(dominant_frequency([]))
