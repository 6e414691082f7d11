"""Content hashes of recordings and of the analysis settings: what says a recording was analysed already."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from pathlib import Path

from brake_bench.errors import BenchError

_BLOCK = 1 << 20


def content_hash(path: Path) -> str:
    """SHA-256 over a recording's bytes: a file, or every file below a folder (relative names included, sorted)."""
    h = hashlib.sha256()
    files = [path] if path.is_file() else sorted(p for p in path.rglob('*') if p.is_file())
    if not files:
        msg = f'{path}: no file to hash (empty folder or missing)'
        raise BenchError(msg)
    try:
        for f in files:
            if f is not path:
                h.update(str(f.relative_to(path)).encode() + b'\0')
            with f.open('rb') as fh:
                while block := fh.read(_BLOCK):
                    h.update(block)
    except OSError as exc:
        msg = f'{path}: cannot read to hash: {exc}'
        raise BenchError(msg) from exc
    return h.hexdigest()


def settings_hash(options: Mapping[str, object]) -> str:
    """SHA-256 of the analysis options (detector settings, channels, sensitivities) as canonical JSON."""
    text = json.dumps(options, sort_keys=True, separators=(',', ':'), default=str)
    return hashlib.sha256(text.encode()).hexdigest()
