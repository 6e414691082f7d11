"""CEA tables: sweep, file round trip with metadata, interpolation, grid distance, outside-grid flag."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from cea_predictor.conditions import OperatingConditions
from cea_predictor.engine import solve
from cea_predictor.errors import CeaError
from cea_predictor.grid import parse_axis
from cea_predictor.table import TABLE_VERSION, CeaTable, sweep

AXES = {'pressure_bar': [3.0, 4.0, 5.0], 'speed_rpm': [0.0, 100.0], 'mu': [0.3, 0.4], 'disc_temperature_c': [35.0]}


@pytest.fixture(scope='module')
def table() -> CeaTable:
    """A small engine table (12 points)."""
    return sweep(AXES)


def test_grid_point_equals_engine(table: CeaTable) -> None:
    """On a grid point the lookup returns exactly the engine's modes, with distance 0."""
    pred = table.lookup(4.0, 100.0, 35.0, 0.4)
    direct = solve(OperatingConditions(4.0, 100.0, 0.4, 35.0))
    assert pred.grid_distance == 0.0 and not pred.outside_grid
    assert [m.frequency_hz for m in pred.modes] == pytest.approx([m.frequency_hz for m in direct.modes])
    assert [m.label for m in pred.unstable] == [m.label for m in direct.unstable]


def test_interpolates_linearly_between_points(table: CeaTable) -> None:
    """Half-way in pressure each mode slot is the mean of its neighbours; distance is half a step."""
    lo, hi = table.lookup(3.0, 0.0, 35.0, 0.3), table.lookup(4.0, 0.0, 35.0, 0.3)
    mid = table.lookup(3.5, 0.0, 35.0, 0.3)
    assert mid.grid_distance == pytest.approx(0.5)
    np.testing.assert_allclose(
        [m.frequency_hz for m in mid.modes],
        0.5 * (np.array([m.frequency_hz for m in lo.modes]) + np.array([m.frequency_hz for m in hi.modes])),
    )


def test_outside_grid_is_flagged_not_extrapolated(table: CeaTable) -> None:
    """A query beyond an axis is flagged and carries no modes; its distance counts the steps beyond."""
    pred = table.lookup(6.0, 0.0, 35.0, 0.4)
    assert pred.outside_grid and pred.modes == ()
    assert pred.grid_distance == pytest.approx(1.0)
    assert table.lookup(4.0, 0.0, 50.0, 0.4).outside_grid  # temperature axis holds only 35 degC


def test_nan_mu_means_table_default(table: CeaTable) -> None:
    """A NaN mu (the QueryCea convention) uses the table's default mu 0.4."""
    assert table.lookup(4.0, 0.0, 35.0, math.nan).mu == 0.4


def test_nan_query_is_refused_naming_the_field(table: CeaTable) -> None:
    """A NaN pressure is refused, never looked up."""
    with pytest.raises(CeaError, match='pressure_bar'):
        table.lookup(math.nan, 0.0, 35.0, 0.4)


def test_file_round_trip_keeps_numbers_and_metadata(table: CeaTable, tmp_path: Path) -> None:
    """Saved and loaded: same modes, same hash; metadata carry format, version, git revision and model."""
    path = table.save(tmp_path / 't.npz')
    loaded = CeaTable.load(path)
    assert loaded.content_hash() == table.content_hash()
    assert loaded.table_id.startswith('t.npz#')
    meta = loaded.meta
    assert meta['format'] == 'brake-bench-cea-table' and meta['version'] == TABLE_VERSION
    assert meta['git_revision'] and meta['model']['parameters']['format'] == 'brake-bench-cea-model'
    assert [a['name'] for a in meta['axes']] == ['pressure_bar', 'speed_rpm', 'mu', 'disc_temperature_c']
    with np.load(path) as z:
        assert json.loads(str(z['meta']))['source'] == 'engine'


def test_wrong_version_is_refused(table: CeaTable, tmp_path: Path) -> None:
    """A table of another format version is refused with the version named."""
    path = table.save(tmp_path / 't.npz')
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(str(arrays['meta']))
    meta['version'] = 99
    arrays['meta'] = np.array(json.dumps(meta))
    np.savez(tmp_path / 'v99.npz', **arrays)
    with pytest.raises(CeaError, match='version 99'):
        CeaTable.load(tmp_path / 'v99.npz')


def test_parse_axis_forms() -> None:
    """START:STOP:STEP is inclusive; lists are read as given; bad forms are refused."""
    assert parse_axis('2:6:1') == [2.0, 3.0, 4.0, 5.0, 6.0]
    assert parse_axis('0.2, 0.4') == [0.2, 0.4]
    with pytest.raises(ValueError, match='STEP'):
        parse_axis('2:6:0')
