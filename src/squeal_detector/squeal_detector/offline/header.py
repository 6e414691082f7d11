"""The test header of a report: what was tested, on which bench, when, and with which software."""

from __future__ import annotations

import subprocess
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any, ClassVar

NOT_RECORDED = 'not recorded'


@dataclass(frozen=True)
class TestHeader:
    """The facts a squeal report starts with (each one 'not recorded' when the inputs do not say)."""

    __test__ = False  # not a pytest test class despite its name

    brake_model: str = NOT_RECORDED
    """Brake model file (the CEA model the predictions come from)."""
    pad_set: str = NOT_RECORDED
    matrix: str = NOT_RECORDED
    bench: str = NOT_RECORDED
    """Bench configuration file."""
    recorded: str = NOT_RECORDED
    """Date of the recording (UTC)."""
    analysed: str = NOT_RECORDED
    """Date of the analysis (UTC)."""
    software_revision: str = NOT_RECORDED
    ambient_temperature_c: str = NOT_RECORDED
    ambient_humidity_percent: str = NOT_RECORDED

    LABELS: ClassVar[dict[str, str]] = {
        'brake_model': 'brake / model file',
        'pad_set': 'pad set',
        'matrix': 'test matrix',
        'bench': 'bench configuration',
        'recorded': 'recorded (UTC)',
        'analysed': 'analysed (UTC)',
        'software_revision': 'software revision',
        'ambient_temperature_c': 'ambient temperature [degC]',
        'ambient_humidity_percent': 'ambient humidity [%]',
    }

    def rows(self) -> list[tuple[str, str]]:
        """(label, value) in display order."""
        return [(self.LABELS[f.name], getattr(self, f.name)) for f in fields(self)]

    def to_dict(self) -> dict[str, str]:
        """For summary.json."""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TestHeader:
        """From summary.json (unknown keys ignored, missing ones not recorded)."""
        names = {f.name for f in fields(cls)}
        return cls(**{k: str(v) for k, v in data.items() if k in names and v not in (None, '')})


def software_revision(start: Path | None = None) -> str:
    """The git revision of the workspace this code runs from (with '+changes' when dirty), or 'unknown'."""
    here = (start or Path(__file__)).resolve().parent
    try:
        rev = subprocess.run(
            ['git', 'describe', '--always', '--dirty=+changes'],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return 'unknown'
    return rev or 'unknown'


def utc_date(epoch_s: float) -> str:
    """An instant as 'YYYY-MM-DD HH:MM:SS' UTC."""
    import datetime

    return datetime.datetime.fromtimestamp(epoch_s, tz=datetime.UTC).strftime('%Y-%m-%d %H:%M:%S')


def recording_date(t0_s: float, path: Path) -> str:
    """When a recording was made: its first stamp when that is a wall-clock time, else its file's time."""
    if t0_s > 946684800.0:  # after 2000-01-01: a wall clock, not sim time counted from zero
        return utc_date(t0_s)
    try:
        files = [path] if path.is_file() else [p for p in path.rglob('*') if p.is_file()]
        return utc_date(min(p.stat().st_mtime for p in files)) + ' (file time)'
    except (OSError, ValueError):
        return NOT_RECORDED


def parse_header_items(items: list[str]) -> dict[str, str]:
    """KEY=VALUE items (e.g. pad_set=B, ambient_temperature_c=21.5) into header fields; ValueError names a bad one."""
    names = {f.name for f in fields(TestHeader)}
    out = {}
    for item in items:
        key, sep, value = item.partition('=')
        key = key.strip()
        if not sep or key not in names:
            msg = f'--header {item!r}: expected KEY=VALUE with KEY one of {", ".join(sorted(names))}'
            raise ValueError(msg)
        out[key] = value.strip()
    return out
