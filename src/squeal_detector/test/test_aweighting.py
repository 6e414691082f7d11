"""Tests of the IEC 61672 A-weighting."""

from __future__ import annotations

import numpy as np
import pytest

from squeal_detector.aweighting import a_weighting_db

# IEC 61672-1:2013 Table 3, A-weighting at the exact base-ten frequencies of the nominal ones [dB].
IEC_TABLE = [
    (-15, -39.4),
    (-12, -26.2),
    (-9, -16.1),
    (-6, -8.6),
    (-3, -3.2),
    (0, 0.0),
    (3, 1.2),
    (6, 1.0),
    (9, -1.1),
    (12, -6.6),
]


@pytest.mark.parametrize(('exponent', 'expected_db'), IEC_TABLE)
def test_a_weighting_matches_iec_61672_table(exponent: int, expected_db: float) -> None:
    """The weighting reproduces the standard's table to its 0.1 dB rounding."""
    f = 1000.0 * 10.0 ** (exponent / 10.0)
    assert float(a_weighting_db(f)) == pytest.approx(expected_db, abs=0.05)


def test_a_weighting_is_zero_at_1khz_and_vectorised() -> None:
    """0 dB at 1 kHz exactly; arrays in, arrays out; -inf at 0 Hz."""
    out = a_weighting_db(np.array([0.0, 1000.0, 3400.0]))
    assert out.shape == (3,)
    assert out[0] == -np.inf
    assert out[1] == pytest.approx(0.0, abs=1e-12)
    assert 1.0 < out[2] < 1.3
