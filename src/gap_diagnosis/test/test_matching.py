from __future__ import annotations

import numpy as np
import pytest

from gap_diagnosis.comparison.matching import DEFAULT_TOLERANCE_REL, match
from gap_diagnosis.errors import GapError


def test_matches_one_to_one_nearest_within_tolerance():
    """Two predictions near one tone: only the nearer one is a hit; the other stays unmatched."""
    pi, mi = match(np.array([3514.0, 3600.0]), np.array([3590.0]))
    assert pi.tolist() == [1]
    assert mi.tolist() == [0]


def test_maximises_pairs_before_minimising_error():
    """3400 could take 3500 (nearer) but then 3560 would be lost: both pairs are kept."""
    pi, mi = match(np.array([3400.0, 3500.0]), np.array([3500.0, 3560.0]), 0.05)
    assert sorted(zip(pi.tolist(), mi.tolist(), strict=True)) == [(0, 0), (1, 1)]


def test_outside_tolerance_is_not_matched():
    """The thesis's 3514 Hz mode vs 3400 Hz tone is a hit at 5 %, not at 3 %."""
    assert match(np.array([3514.0]), np.array([3400.0]), DEFAULT_TOLERANCE_REL)[0].size == 1
    assert match(np.array([3514.0]), np.array([3400.0]), 0.03)[0].size == 0


def test_empty_sides_give_no_pairs():
    """No prediction or no tone: nothing to match."""
    assert match(np.array([]), np.array([3400.0]))[0].size == 0
    assert match(np.array([3514.0]), np.array([]))[0].size == 0


def test_bad_tolerance_is_refused_naming_it():
    """A tolerance outside (0, 1) is an error naming the value."""
    with pytest.raises(GapError, match=r'tolerance_rel=1\.5'):
        match(np.array([1.0]), np.array([1.0]), 1.5)
