"""Shared fixtures of the brake_bench_drivers tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from brake_bench_drivers.codec import BenchCodec

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope='session')
def codec() -> BenchCodec:
    """The bench's DBC codec."""
    return BenchCodec(REPO / 'config' / 'can' / 'bench.dbc')
