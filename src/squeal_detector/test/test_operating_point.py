"""The operating point history: sample and hold, stamps a rounding apart count as equal, when a point is final."""

from __future__ import annotations

from squeal_detector.operating_point import UNKNOWN, OperatingPoint, OperatingPointHistory


def _history() -> OperatingPointHistory:
    h = OperatingPointHistory()
    for i, p in enumerate([3.0, 3.5, 4.0]):
        h.add(100.0 + 0.05 * i, OperatingPoint(p, 45.0, 35.0))
    return h


def test_the_latest_point_at_or_before_holds() -> None:
    """Between stamps the earlier point holds; before the first there is none; after the last, the last."""
    h = _history()
    assert h.at(99.9) is UNKNOWN
    assert h.at(100.07).pressure_bar == 3.5
    assert h.at(200.0).pressure_bar == 4.0


def test_a_frame_a_nanosecond_before_a_stamp_takes_that_stamps_point() -> None:
    """A frame time rounded 1 ns below the point's stamp is the same instant; 1 ms below is not."""
    h = _history()
    assert h.at(100.05 - 1e-9).pressure_bar == 3.5
    assert h.at(100.05 - 1e-3).pressure_bar == 3.0


def test_a_point_is_final_once_a_later_one_has_arrived() -> None:
    """known_at(t) only when a point stamped after t is in; none at all: never."""
    h = _history()
    assert h.known_at(100.07)
    assert not h.known_at(100.1)
    assert not h.known_at(100.1 - 1e-9)
    assert not OperatingPointHistory().known_at(0.0)
