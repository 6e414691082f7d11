"""Tests of the extendable report."""

from __future__ import annotations

from pathlib import Path

import pytest

from squeal_detector.errors import DetectorError
from squeal_detector.offline.report import ReportSection, append_section, find_report, markdown_table, write_report


def test_write_then_append_sections(tmp_path: Path) -> None:
    """A report written with one section gets another appended, images linked relative to its folder."""
    path = write_report(tmp_path, 'Campaign', [ReportSection('Squeals', 'two squeals', ['a.png'])], intro='hello')
    assert find_report(tmp_path) == path
    append_section(path, ReportSection('CEA prediction', 'unstable mode at 3514 Hz'))
    text = path.read_text()
    assert text.startswith('# Campaign\n\nhello')
    assert text.index('## Squeals') < text.index('## CEA prediction')
    assert '![a](a.png)' in text


def test_missing_report_is_named(tmp_path: Path) -> None:
    """Appending to, or finding, a report that does not exist names the folder."""
    with pytest.raises(DetectorError, match=r'report\.md'):
        find_report(tmp_path)
    with pytest.raises(DetectorError, match='brake-bench analyze'):
        append_section(tmp_path / 'report.md', ReportSection('x'))


def test_markdown_table_cells() -> None:
    """NaN and None are empty cells, floats rounded, pipes escaped."""
    t = markdown_table(['a', 'b', 'c'], [[float('nan'), 3412.345, 'x|y'], [None, 0.123456, 4]])
    assert t.splitlines()[2] == '|  | 3412.3 | x/y |'
    assert t.splitlines()[3] == '|  | 0.12 | 4 |'
