"""Tests of the detector settings."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from squeal_detector.errors import DetectorError
from squeal_detector.settings import DetectorSettings


def test_defaults_follow_thesis_and_j2521() -> None:
    """Hamming, 70 % overlap, 70 dB(A) in 1.25-16 kHz."""
    s = DetectorSettings()
    assert s.window == 'hamming'
    assert s.overlap == pytest.approx(0.7)
    assert (s.squeal_f_min_hz, s.squeal_f_max_hz, s.onset_level_dba) == (1250.0, 16000.0, 70.0)


@pytest.mark.parametrize(
    ('field', 'value'),
    [
        ('overlap', 1.0),
        ('window_length_s', 0.0),
        ('window', 'boxcar'),
        ('hysteresis_db', -1.0),
        ('onset_level_dba', math.nan),
        ('max_peaks', 0),
        ('f_min_hz', 30000.0),
    ],
)
def test_bad_settings_name_the_field(field: str, value: object) -> None:
    """Every bad value is refused with the field's name in the message."""
    with pytest.raises(DetectorError, match=field):
        DetectorSettings(**{field: value})


def test_from_mapping_refuses_unknown_keys_and_round_trips() -> None:
    """Unknown keys are named; to_mapping/from_mapping round-trip; integral floats become ints."""
    with pytest.raises(DetectorError, match='windw'):
        DetectorSettings.from_mapping({'windw': 'hann'})
    s = DetectorSettings(window='hann', onset_level_dba=65.0)
    assert DetectorSettings.from_mapping(s.to_mapping()) == s
    assert DetectorSettings.from_mapping({'max_peaks': 8.0}).max_peaks == 8


def test_config_section_holds_the_defaults() -> None:
    """config/bench.yaml's squeal_detector section is valid and equals the defaults (the docs quote both)."""
    import yaml

    root = Path(__file__).resolve().parents[3]
    params = yaml.safe_load((root / 'config' / 'bench.yaml').read_text())['squeal_detector']['ros__parameters']
    assert DetectorSettings.from_parameters(params) == DetectorSettings()
