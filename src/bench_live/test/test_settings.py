"""Bridge settings: defaults, ROS parameter round trip, and one clear refusal per bad value."""

from __future__ import annotations

import pytest

from bench_config.errors import BenchError
from bench_live.errors import LiveError
from bench_live.settings import DEFAULT_TOPICS, BridgeSettings


def test_defaults_listen_on_this_pc_only_and_relay_the_bench_topics() -> None:
    s = BridgeSettings()
    assert s.host == '127.0.0.1'
    assert s.port == 8765
    assert s.relayed()['/bench/status'] == 'brake_bench_msgs/msg/BenchStatus'
    assert '/clock' not in s.relayed()
    assert len(s.relayed()) == len(DEFAULT_TOPICS)


def test_parameters_round_trip_with_yaml_floats() -> None:
    values = {**BridgeSettings().to_mapping(), 'port': 9000.0, 'image_rows': 128.0, 'host': '192.168.10.5'}
    s = BridgeSettings.from_parameters({**values, 'use_sim_time': True})
    assert (s.port, s.image_rows, s.host) == (9000, 128, '192.168.10.5')
    assert BridgeSettings.from_mapping(s.to_mapping()) == s


@pytest.mark.parametrize(
    ('field', 'value', 'message'),
    [
        ('host', '', 'host must be an address'),
        ('port', 70000, 'port must be an integer in 0..65535, got 70000'),
        ('db_min', 120.0, 'db_min (120.0) must be below db_max (100.0)'),
        ('f_min_hz', 20000.0, 'f_min_hz (20000.0) must be >= 0 and below f_max_hz'),
        ('hop_s', 0.0, 'hop_s must be > 0, got 0.0'),
        ('colormap', 'jet', 'colormap must be one of'),
        ('topics', ('/bench/audio',), 'topics entry must be "/topic=package/msg/Type"'),
        ('spectrogram_topic', '/bench/mic2', "spectrogram_topic '/bench/mic2' is not among the relayed topics"),
        ('image_rows', 0, 'image_rows must be an integer >= 1, got 0'),
    ],
)
def test_bad_values_are_refused_by_name(field: str, value: object, message: str) -> None:
    with pytest.raises(LiveError, match=message.replace('(', r'\(').replace(')', r'\)').replace('.', r'\.')):
        BridgeSettings.from_mapping({field: value})


def test_unknown_settings_are_named_and_the_error_is_the_workspace_base() -> None:
    with pytest.raises(BenchError, match=r"unknown bridge setting\(s\) \['prot'\]"):
        BridgeSettings.from_mapping({'prot': 1})


def test_the_bench_yaml_section_is_the_settings_defaults(repo_root) -> None:
    import yaml

    section = yaml.safe_load((repo_root / 'config' / 'bench.yaml').read_text())['bench_live_bridge']['ros__parameters']
    assert BridgeSettings.from_parameters(section) == BridgeSettings()
