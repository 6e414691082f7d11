"""Errors of the cea_predictor package."""

from bench_config.errors import BenchError


class CeaError(BenchError):
    """A CEA-level error whose message names the field, file or value at fault."""
