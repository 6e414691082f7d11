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


def test_an_install_without_the_source_tree_finds_the_share_config(tmp_path: Path) -> None:
    """A copy of bench_config with no config/ above it (a plain install) finds share/brake_bench/config."""
    import os
    import shutil
    import subprocess
    import sys

    import bench_config

    site = tmp_path / 'install' / 'lib' / 'site-packages'
    shutil.copytree(Path(bench_config.__file__).resolve().parent, site / 'bench_config')
    prefix = tmp_path / 'install'
    (prefix / 'share' / 'brake_bench' / 'config').mkdir(parents=True)
    (prefix / 'share' / 'brake_bench' / 'config' / 'bench.yaml').write_text('{}\n')
    env = {k: v for k, v in os.environ.items() if k != ROOT_ENV}
    env.update(PYTHONPATH=str(site), AMENT_PREFIX_PATH=os.pathsep.join([str(tmp_path / 'empty'), str(prefix)]))
    code = 'from bench_config import config_dir; print(config_dir())'
    found = subprocess.run([sys.executable, '-c', code], env=env, capture_output=True, text=True, check=True)
    assert found.stdout.strip() == str(prefix / 'share' / 'brake_bench' / 'config')
    env['AMENT_PREFIX_PATH'] = str(tmp_path / 'empty')
    missing = subprocess.run([sys.executable, '-c', code], env=env, capture_output=True, text=True, check=False)
    assert missing.returncode == 1
    assert 'cannot find the workspace config/ folder' in missing.stderr
