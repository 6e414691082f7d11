"""The one resolution order of config/."""

from __future__ import annotations

from pathlib import Path

import pytest

from bench_config import config_dir, config_path
from bench_config.paths import ROOT_ENV


def test_env_root_wins(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(ROOT_ENV, str(tmp_path))
    assert config_dir() == tmp_path / 'config'
    assert config_path('sim', 'truth.yaml') == tmp_path / 'config' / 'sim' / 'truth.yaml'


def test_found_from_the_source_tree_without_env(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(ROOT_ENV, raising=False)
    found = config_dir()
    assert (found / 'bench.yaml').is_file()
    assert (found / 'matrices').is_dir()
