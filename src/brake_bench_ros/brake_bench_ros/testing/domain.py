"""A ROS_DOMAIN_ID of its own for each test session, so parallel sessions on one machine never cross-talk."""

from __future__ import annotations

import fcntl
import os
from pathlib import Path
from typing import IO

_held: list[IO[str]] = []


def claim_domain_id(first: int = 1, last: int = 101, lock_dir: Path = Path('/tmp')) -> int:
    """Take a free domain id in [first, last], searching from one derived from the pid; held (flock) until exit."""
    start = first + os.getpid() % (last - first + 1)
    for offset in range(last - first + 1):
        domain = first + (start - first + offset) % (last - first + 1)
        handle = (lock_dir / f'brake_bench_ros_domain_{domain}.lock').open('w')
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        _held.append(handle)
        return domain
    msg = f'no free ROS_DOMAIN_ID in {first}..{last}: every one is held by another test session'
    raise RuntimeError(msg)
