"""Errors of the brake_bench_drivers package."""

from __future__ import annotations


class DriverError(Exception):
    """A driver or simulated-bench error whose message names the field, frame, file or value at fault."""
