"""Reading a text input file (YAML, CSV) so that every way it can be wrong is one line naming the file."""

from __future__ import annotations

from pathlib import Path

from bench_config.errors import BenchError

MAX_TEXT_BYTES = 64 * 1024 * 1024
"""Largest text input read whole [bytes]: config, matrix, truth and table files are far smaller."""


def read_text(path: Path, what: str = 'file', max_bytes: int = MAX_TEXT_BYTES) -> str:
    """The UTF-8 text of `path`; BenchError naming the path when it is missing, unreadable, too big or binary."""
    try:
        size = path.stat().st_size
        if path.is_dir():
            msg = f'{path}: is a folder, expected a {what}'
            raise BenchError(msg)
        if size > max_bytes:
            msg = f'{path}: {size} bytes is more than a {what} can be ({max_bytes} bytes)'
            raise BenchError(msg)
        blob = path.read_bytes()
    except FileNotFoundError as exc:
        msg = f'{path}: no such {what}'
        raise BenchError(msg) from exc
    except OSError as exc:
        msg = f'{path}: cannot read the {what}: {exc.strerror or exc}'
        raise BenchError(msg) from exc
    try:
        return blob.decode('utf-8')
    except UnicodeDecodeError as exc:
        msg = f'{path}: not a text {what} (byte 0x{blob[exc.start]:02x} at offset {exc.start} is not UTF-8)'
        raise BenchError(msg) from exc
