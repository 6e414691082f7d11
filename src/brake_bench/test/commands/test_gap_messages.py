"""`brake-bench gap` messages: help defaults are the configuration's, a missing input is called missing."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pytest

from bench_config.text import plural
from brake_bench.cli import main
from brake_bench.commands import gap
from gap_diagnosis.diagnosis import DiagnosisConfig


def _help(option: str) -> str:
    parser = argparse.ArgumentParser()
    gap.add_arguments(parser)
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    action = next(a for a in sub.choices['diagnose']._actions if option in a.option_strings)
    return action.help or ''


@pytest.mark.parametrize(
    ('option', 'field'), [('--grid-size', 'grid_size'), ('--bootstrap', 'bootstrap'), ('--tolerance', 'tolerance_rel')]
)
def test_help_states_the_configurations_defaults(option: str, field: str) -> None:
    """The default a help text names is DiagnosisConfig's."""
    stated = re.search(r'default: ([0-9.]+)', _help(option))
    assert stated is not None
    assert float(stated.group(1)) == getattr(DiagnosisConfig(), field)


def test_a_missing_measured_path_is_called_missing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--measured naming nothing: exit 2, one line saying it does not exist, no output folder made."""
    missing = tmp_path / 'no_analysis'
    assert main(['gap', 'diagnose', '--measured', str(missing), '--out', str(tmp_path / 'gap')]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f'brake-bench gap: --measured {missing}: no such file or folder']
    assert not (tmp_path / 'gap').exists()


def test_counts_read_in_the_right_number() -> None:
    """'1 miss', '2 misses', '1 false alarm'."""
    assert plural(1, 'miss', 'misses') == '1 miss'
    assert plural(2, 'miss', 'misses') == '2 misses'
    assert plural(1, 'false alarm') == '1 false alarm'
