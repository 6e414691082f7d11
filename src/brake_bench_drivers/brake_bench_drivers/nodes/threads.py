"""OS-level names for the drivers' threads, so per-thread CPU use shows in top -H and /proc (benchmarks)."""

from __future__ import annotations

import ctypes
import ctypes.util

_PR_SET_NAME = 15
_libc = None


def name_os_thread(name: str) -> None:
    """Set the calling thread's OS name (Linux, 15 characters); does nothing where unsupported."""
    global _libc  # noqa: PLW0603
    try:
        if _libc is None:
            _libc = ctypes.CDLL(ctypes.util.find_library('c') or 'libc.so.6', use_errno=True)
        _libc.prctl(_PR_SET_NAME, ctypes.c_char_p(name.encode()[:15]), 0, 0, 0)
    except (OSError, AttributeError):
        pass
