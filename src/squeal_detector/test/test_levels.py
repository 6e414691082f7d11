"""Tests of the dB level helpers and references."""

from __future__ import annotations

import numpy as np
import pytest

from squeal_detector.errors import DetectorError
from squeal_detector.levels import (
    SOUND_REFERENCE,
    ChannelKind,
    level_db,
    reference_for_unit,
    rms_from_spl,
    spl_db,
    vibration_reference,
)


def test_spl_of_one_pascal_is_94_db() -> None:
    """1 Pa RMS is 93.98 dB re 20 uPa, and rms_from_spl inverts spl_db."""
    assert float(spl_db(1.0)) == pytest.approx(93.979, abs=1e-3)
    assert float(rms_from_spl(spl_db(0.37))) == pytest.approx(0.37)


def test_level_db_of_mean_square() -> None:
    """A mean square of ref^2 * 100 is 20 dB; zero power is -inf."""
    assert float(level_db(100.0 * 1e-12, 1e-6)) == pytest.approx(20.0)
    assert level_db(0.0, 1.0) == -np.inf


def test_references_by_unit() -> None:
    """Pa -> 20 uPa (A-weighted); m/s^2 -> the vibration reference, labelled."""
    assert reference_for_unit('Pa') is SOUND_REFERENCE
    assert SOUND_REFERENCE.a_weighted
    vib = reference_for_unit('m/s^2', 1e-6)
    assert vib.kind is ChannelKind.VIBRATION
    assert vib.label == '1 um/s^2'
    assert not vib.a_weighted
    assert vibration_reference(1.0).label == '1 m/s^2'


def test_bad_unit_and_reference_are_refused_by_name() -> None:
    """A unit other than Pa or m/s^2, or a non-positive reference, names the value."""
    with pytest.raises(DetectorError, match="'V'"):
        reference_for_unit('V')
    with pytest.raises(DetectorError, match='vibration_reference_m_s2'):
        vibration_reference(0.0)
