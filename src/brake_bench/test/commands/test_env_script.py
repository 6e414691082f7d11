"""`source scripts/env.sh` gives the README's `brake-bench` command, from any directory."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path


def test_sourcing_env_puts_brake_bench_on_the_path(repo_root: Path, tmp_path: Path) -> None:
    """After sourcing, `brake-bench --help` runs (in a shell that had no venv on its PATH)."""
    env = {k: v for k, v in os.environ.items() if k not in ('VIRTUAL_ENV', 'BRAKE_BENCH_ROOT')}
    env['PATH'] = '/usr/local/bin:/usr/bin:/bin'
    proc = subprocess.run(
        ['bash', '-c', f'source {repo_root}/scripts/env.sh && brake-bench --help'],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith('usage: brake-bench')
