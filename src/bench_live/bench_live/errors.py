"""Errors of the live view: bad bridge settings, a port that cannot be bound."""

from bench_config.errors import BenchError


class LiveError(BenchError):
    """A live-view setting or resource at fault; the message names the field and the value."""
