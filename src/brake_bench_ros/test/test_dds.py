"""The bench's DDS settings: applied where the operator set none, an explicit setting kept."""

from __future__ import annotations

from pathlib import Path

from brake_bench_ros.dds import PROFILE_ENV, RANGE_ENV, apply_dds_profile

CONFIG = Path(__file__).resolve().parents[3] / 'config'


def test_profile_and_range_are_set_where_unset() -> None:
    """A bare environment (install/setup.bash only) gets the localhost profile and the LOCALHOST range."""
    env: dict[str, str] = {}
    profile = apply_dds_profile(env)
    assert profile == str(CONFIG / 'dds' / 'bench_localhost.xml') == env[PROFILE_ENV]
    assert env[RANGE_ENV] == 'LOCALHOST'
    text = Path(profile).read_text()
    assert '<address>127.0.0.1</address>' in text and '<type>SHM</type>' in text
    assert '<useBuiltinTransports>false</useBuiltinTransports>' in text
    assert 'FILTER_DIFFERENT_HOST' in text


def test_an_explicit_operator_setting_wins() -> None:
    """FASTRTPS_DEFAULT_PROFILES_FILE or a discovery range set by the operator is left as it is."""
    env = {PROFILE_ENV: '/etc/bench/viewer.xml', RANGE_ENV: 'SUBNET'}
    assert apply_dds_profile(env) == '/etc/bench/viewer.xml'
    assert env == {PROFILE_ENV: '/etc/bench/viewer.xml', RANGE_ENV: 'SUBNET'}


def test_viewer_profile_opens_one_lan_address_only(tmp_path: Path) -> None:
    """The viewer side's profile whitelists the given LAN address; loopback, 0.0.0.0 and non-addresses are refused."""
    import pytest

    from bench_config.errors import BenchError
    from brake_bench_ros.viewer_relay import parse_topics, viewer_profile

    text = viewer_profile('192.168.10.5', tmp_path).read_text()
    assert '<address>192.168.10.5</address>' in text
    assert 'SHM' not in text.split('-->')[-1] and '127.0.0.1' not in text
    for bad in ('', '127.0.0.1', '0.0.0.0', 'eth0', '239.255.0.1'):
        with pytest.raises(BenchError, match='parameter viewer_address'):
            viewer_profile(bad, tmp_path)
    assert parse_topics(['/diagnostics=diagnostic_msgs/msg/DiagnosticArray']) == [
        ('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray')
    ]
    with pytest.raises(BenchError, match='is not installed'):
        parse_topics(['/x=no_such_pkg/msg/Nothing'])
