"""Errors of the modal_analysis package."""

from bench_config.errors import BenchError


class EmaError(BenchError):
    """An EMA-level error whose message names the file, field or value at fault."""
