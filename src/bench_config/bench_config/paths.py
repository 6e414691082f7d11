"""Where the workspace's config/ folder lives: one resolution order for every package."""

from __future__ import annotations

import os
from pathlib import Path

from bench_config.errors import BenchError

ROOT_ENV = 'BRAKE_BENCH_ROOT'
"""Environment variable naming the workspace root (set by scripts/env.sh)."""


def config_dir() -> Path:
    """config/ of the workspace: $BRAKE_BENCH_ROOT/config, else the first config/ above this file, else an install's.

    The installed one is share/brake_bench/config of an ament prefix (a system install without --symlink-install).
    The colcon build here is a symlink install, so this file resolves into the source tree whose config/ it finds.
    """
    root = os.environ.get(ROOT_ENV)
    if root:
        return Path(root) / 'config'
    for parent in Path(__file__).resolve().parents:
        candidate = parent / 'config'
        if (candidate / 'bench.yaml').is_file():
            return candidate
    for prefix in filter(None, os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep)):
        candidate = Path(prefix) / 'share' / 'brake_bench' / 'config'
        if (candidate / 'bench.yaml').is_file():
            return candidate
    msg = f'cannot find the workspace config/ folder: set {ROOT_ENV} (scripts/env.sh does)'
    raise BenchError(msg)


def config_path(*parts: str) -> Path:
    """A path under config/, e.g. ``config_path('sim', 'truth.yaml')``."""
    return config_dir().joinpath(*parts)
