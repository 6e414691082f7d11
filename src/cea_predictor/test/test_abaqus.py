"""Abaqus .dat complex eigenvalue import: parsing both column layouts, manifest to table, refusals."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from cea_predictor.abaqus import import_manifest, read_dat, result_from_dat
from cea_predictor.conditions import OperatingConditions
from cea_predictor.errors import CeaError
from cea_predictor.table import CeaTable

DATA = Path(__file__).parent / 'data'


def test_reads_rows_with_rad_and_cycles_columns() -> None:
    """The 6-column layout (real, imaginary, rad/time, cycles/time, damping) gives all eight rows."""
    rows = read_dat(DATA / 'brake_4bar.dat')
    assert len(rows) == 8
    assert rows[3] == (4, 41.25, 22079.0)


def test_reads_rows_without_rad_column() -> None:
    """The 5-column layout is read too."""
    rows = read_dat(DATA / 'brake_6bar.dat')
    assert [r[0] for r in rows] == list(range(1, 8))
    assert rows[4][1] == pytest.approx(7.9)


def test_result_frequencies_and_damping_are_recomputed() -> None:
    """Frequency = Im / 2 pi; damping ratio = -Re / |lambda| (not Abaqus's -2 Re / Im); unstable = Re > tol."""
    r = result_from_dat(DATA / 'brake_4bar.dat', OperatingConditions(4.0, 45.0))
    disc = min(r.modes, key=lambda m: abs(m.frequency_hz - 3514.0))
    assert disc.frequency_hz == pytest.approx(22079.0 / (2 * math.pi))
    assert disc.damping_ratio == pytest.approx(-41.25 / math.hypot(41.25, 22079.0))
    assert [round(m.frequency_hz) for m in r.unstable] == [881, 3514, 3786, 4325]
    assert all(m.label == 'abaqus' and math.isnan(m.disc_participation) for m in r.modes)


def test_manifest_builds_a_table_that_round_trips(tmp_path: Path) -> None:
    """Two .dat files on a pressure axis make a table; it saves, loads and interpolates between them."""
    table = import_manifest(DATA / 'manifest.csv')
    assert table.shape == (2, 1, 1, 1, 8)
    assert table.meta['source'] == 'abaqus'
    loaded = CeaTable.load(table.save(tmp_path / 'abaqus.npz'))
    at4 = loaded.lookup(4.0, 45.0, 35.0, 0.4)
    assert not at4.outside_grid and at4.grid_distance == 0.0
    assert len(at4.modes) == 8
    assert all(math.isnan(m.disc_participation) for m in at4.modes)  # unknown stays unknown
    mid = loaded.lookup(5.0, 45.0, 35.0, 0.4)
    assert len(mid.modes) == 7  # the 6-bar file has one mode less: that slot is not interpolated
    assert mid.modes[0].frequency_hz == pytest.approx(0.5 * (881.0 + 890.98), abs=0.05)
    assert loaded.lookup(7.0, 45.0, 35.0, 0.4).outside_grid


def test_file_without_table_is_refused(tmp_path: Path) -> None:
    """A .dat without the complex eigenvalue block is refused, naming the file."""
    bad = tmp_path / 'static.dat'
    bad.write_text('  S T E P  1  S T A T I C   A N A L Y S I S\n  1  2  3\n')
    with pytest.raises(CeaError, match=r'static\.dat'):
        read_dat(bad)


def test_manifest_with_hole_in_grid_is_refused(tmp_path: Path) -> None:
    """Points that do not fill a grid are refused with the missing point."""
    dat = (DATA / 'brake_4bar.dat').read_text()
    for name in ('a.dat', 'b.dat', 'c.dat'):
        (tmp_path / name).write_text(dat)
    (tmp_path / 'm.csv').write_text(
        'file,pressure_bar,speed_rpm,mu,disc_temperature_c\na.dat,4,45,0.4,35\nb.dat,6,45,0.4,35\nc.dat,4,80,0.4,35\n'
    )
    with pytest.raises(CeaError, match='missing'):
        import_manifest(tmp_path / 'm.csv')
