"""Tests of the node parameter checks."""

from __future__ import annotations

import pytest

from brake_bench_drivers.errors import DriverError
from brake_bench_drivers.parameters import positive


def test_parameter_must_be_positive() -> None:
    """A zero, negative or NaN rate parameter is refused naming it."""
    assert positive('publish_rate_hz', 20.0) == 20.0
    for bad in (0.0, -1.0, float('nan')):
        with pytest.raises(DriverError, match='parameter publish_rate_hz'):
            positive('publish_rate_hz', bad)
