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
