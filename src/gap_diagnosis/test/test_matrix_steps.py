"""Campaign matrices for the event-level simulation are read by the bench's own matrix parser."""

from __future__ import annotations

from pathlib import Path

import pytest

from gap_diagnosis.errors import GapError
from gap_diagnosis.simulation.campaign import MatrixStep, load_matrix


def test_a_grid_keeps_its_own_repeats_and_runs_in_the_bench_order(tmp_path: Path) -> None:
    """grid.repeats overrides the file's repeats, as the bench controller reads it; speed decreasing per pressure."""
    f = tmp_path / 'm.yaml'
    f.write_text(
        'name: m\nrepeats: 5\ngrid:\n  pressures_bar: [2.0, 4.0]\n  speeds_rpm: [30, 120]\n'
        '  temperatures_c: [40]\n  repeats: 3\n'
    )
    assert load_matrix(f) == [
        MatrixStep(2.0, 120.0, 40.0, 3),
        MatrixStep(2.0, 30.0, 40.0, 3),
        MatrixStep(4.0, 120.0, 40.0, 3),
        MatrixStep(4.0, 30.0, 40.0, 3),
    ]


@pytest.mark.parametrize(
    ('text', 'needle'),
    [
        ('name: m\nsteps:\n  - {speed_rpm: 60, pressure_bar: 3.0, repeats: 2}\n  - {speed_rpm: 60}\n', 'steps[1]'),
        ('name: m\nsteps:\n  - {speed_rpm: 60, ramp: [[0, 0.0], [5, 5.0]]}\n', 'steps[0].ramp is a pressure ramp'),
        ('name: m\ngrid: {pressures_bar: [3.0], speeds_rpm: [60], temperatures: [40]}\n', 'temperatures'),
    ],
)
def test_a_bad_matrix_is_refused_naming_the_file_and_field(tmp_path: Path, text: str, needle: str) -> None:
    """A missing field, a ramp or an unknown key: a GapError naming the file and the field."""
    f = tmp_path / 'bad.yaml'
    f.write_text(text)
    with pytest.raises(GapError) as err:
        load_matrix(f)
    assert str(f) in str(err.value) and needle in str(err.value), err.value
