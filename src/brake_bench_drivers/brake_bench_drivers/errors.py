"""Errors of the brake_bench_drivers package."""

from __future__ import annotations

from bench_config.errors import BenchError


class DriverError(BenchError):
    """A driver or simulated-bench error whose message names the field, frame, file or value at fault."""
