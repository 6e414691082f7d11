"""Errors of the brake_bench package: the workspace's one error base, re-exported."""

from bench_config.errors import BenchError, BenchFailedError

__all__ = ['BenchError', 'BenchFailedError']
