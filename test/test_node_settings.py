"""config/bench.yaml gives every node settings its dataclass accepts: each section's keys are its fields."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest
import yaml

from bench_live.settings import BridgeSettings
from brake_bench.controller.settings import ControllerSettings
from brake_bench.recording.settings import PlayerSettings, RecorderSettings
from brake_bench_drivers.settings import CanDriverSettings, DaqDriverSettings, SimulationSettings
from brake_bench_ros.viewer_relay import RelaySettings
from cea_predictor.settings import PredictorSettings
from squeal_detector.settings import NODE_PARAMETERS, DetectorNodeSettings, DetectorSettings

SETTINGS: dict[str, Any] = {
    'bench_controller': ControllerSettings,
    'bench_recorder': RecorderSettings,
    'can_driver': CanDriverSettings,
    'daq_driver': DaqDriverSettings,
    'bench_drivers': SimulationSettings,
    'cea_predictor': PredictorSettings,
    'bench_live_bridge': BridgeSettings,
    'bench_viewer_relay': RelaySettings,
}


def _sections(repo_root: Path) -> dict[str, dict[str, Any]]:
    data = yaml.safe_load((repo_root / 'config' / 'bench.yaml').read_text())
    return {name: section['ros__parameters'] for name, section in data.items()}


@pytest.mark.parametrize('node', sorted(SETTINGS))
def test_the_bench_file_builds_each_node_settings(repo_root: Path, node: str) -> None:
    section = _sections(repo_root)[node]
    settings = SETTINGS[node].from_mapping(section)
    for key, value in section.items():
        got = getattr(settings, key)
        if isinstance(value, float) and math.isnan(value):
            assert math.isnan(got), key
        else:
            assert (list(got) if isinstance(got, tuple) else got) == value, key


def test_the_player_needs_a_bag_and_takes_the_rest_from_the_file(repo_root: Path) -> None:
    section = _sections(repo_root)['bench_player']
    settings = PlayerSettings.from_mapping({**section, 'bag': '/data/run'})
    assert settings.waited_topics() == ['/bench/audio']
    assert settings.excluded_topics()[0] == '/clock'


def test_the_detector_section_is_split_between_its_two_settings(repo_root: Path) -> None:
    section = _sections(repo_root)['squeal_detector']
    detector = DetectorSettings.from_parameters(section)
    node = DetectorNodeSettings.from_mapping({k: v for k, v in section.items() if k in NODE_PARAMETERS})
    assert detector.onset_level_dba == 70.0
    assert node.ongoing_period_s == 0.5
    assert node.idle_end_s == 2.0
