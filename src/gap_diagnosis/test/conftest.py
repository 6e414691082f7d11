"""Fixtures of the gap tests: the analytic toy brake (toy) and a campaign matrix."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from gap_diagnosis.simulation.campaign import grid_steps

sys.path.insert(0, str(Path(__file__).resolve().parent))
from gap_toy import MID, TOY_EFFECTS, toy_solve


@pytest.fixture
def toy():
    """(solve, effects) of the analytic toy brake."""
    return toy_solve, TOY_EFFECTS


@pytest.fixture
def toy_mid():
    """Mid-range strength of each toy effect."""
    return dict(MID)


@pytest.fixture
def toy_steps():
    """A campaign matrix spanning pressure, speed and temperature (3 x 6 x 4 cells = 72 runs)."""
    return grid_steps([2.5, 3.0, 3.3, 3.6, 4.0, 4.4], [30.0, 60.0, 100.0], [30.0, 60.0, 90.0, 120.0])
