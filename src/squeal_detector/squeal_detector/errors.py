"""Errors of the squeal_detector package."""

from __future__ import annotations

from bench_config.errors import BenchError


class DetectorError(BenchError):
    """A detector error whose message names the field, file or value at fault."""
