"""Live squeal counting: the microphone's fundamentals only, as `brake-bench analyze` counts squeals."""

from __future__ import annotations

import math

import pytest

from brake_bench.controller.squeals import is_microphone_squeal


@pytest.mark.parametrize(
    ('dba', 'order', 'counted'),
    [
        (85.0, 1, True),  # a microphone tone in its own right
        (76.0, 2, False),  # its 2nd harmonic
        (math.nan, 1, False),  # the accelerometer's event of the same squeal (no dB(A))
    ],
)
def test_only_microphone_fundamentals_count(dba: float, order: int, counted: bool) -> None:
    """Harmonics and accelerometer events are reported but not counted as squeals."""
    from brake_bench_msgs.msg import SquealEvent

    msg = SquealEvent(peak_spl_dba=dba, harmonic_order=order)
    assert is_microphone_squeal(msg) is counted
