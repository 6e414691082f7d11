"""Errors of the brake_bench package."""


class BenchError(Exception):
    """A bench-level error whose message names the file, field or value at fault."""
