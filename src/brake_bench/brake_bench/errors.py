"""Errors of the brake_bench package: the workspace's one error base, re-exported."""

from bench_config.errors import BenchError

__all__ = ['BenchError']
