"""Every package's errors subclass the one base, so commands and the node runner catch one type."""

from __future__ import annotations

from bench_config import BenchError


def test_errors_subclass_the_one_base() -> None:
    from brake_bench.errors import BenchError as AppError
    from brake_bench_drivers.errors import DriverError
    from cea_predictor.errors import CeaError
    from squeal_detector.errors import DetectorError

    for cls in (AppError, DriverError, CeaError, DetectorError):
        assert issubclass(cls, BenchError), cls
