"""DAQ channels from parameters: kinds, units, sensitivities, topics; bad lists refused naming the parameter."""

from __future__ import annotations

import numpy as np
import pytest

from brake_bench_drivers.channels import (
    KIND_TOPICS,
    ChannelKind,
    channels_from_parameters,
    default_channels,
    sim_volts,
)
from brake_bench_drivers.errors import DriverError
from brake_bench_ros import Topics


def test_topics_per_kind_are_the_graphs() -> None:
    """Microphones on /bench/audio and accelerometers on /bench/vibration, as the detector and recorder expect."""
    assert KIND_TOPICS[ChannelKind.MICROPHONE] == Topics.AUDIO
    assert KIND_TOPICS[ChannelKind.ACCELEROMETER] == Topics.VIBRATION


def test_parallel_lists_give_channels_with_calibrations() -> None:
    """A sensitivity per g becomes one per m/s^2; force channels keep N."""
    chans = channels_from_parameters(
        ['m1', 'a1', 'f1'],
        ['microphone', 'accelerometer', 'force'],
        [0.05, 0.1, 0.002],
        ['Pa', 'g', 'N'],
        [2, 0, 1],
        10.0,
    )
    assert [(c.name, c.topic, c.chunk_unit, c.column) for c in chans] == [
        ('m1', '/bench/audio', 'Pa', 2),
        ('a1', '/bench/vibration', 'm/s^2', 0),
        ('f1', '/bench/force', 'N', 1),
    ]
    assert chans[1].calibration().sensitivity_v_per_unit == pytest.approx(0.1 / 9.80665)
    assert chans[2].calibration().full_scale == pytest.approx(5000.0)  # 10 V / 2 mV/N
    default = default_channels(0.05, 0.1, 10.0)
    assert [(c.name, c.kind) for c in default] == [
        ('audio', ChannelKind.MICROPHONE),
        ('vibration', ChannelKind.ACCELEROMETER),
    ]


@pytest.mark.parametrize(
    ('kinds', 'sens', 'units', 'match'),
    [
        (['microphone', 'laser'], [0.05, 1.0], ['Pa', 'V'], r"channel_kinds\[1\] = 'laser' is unknown"),
        (['microphone', 'accelerometer'], [0.05, -1.0], ['Pa', 'g'], r'channel_sensitivities\[1\] = -1.0 must be'),
        (
            ['microphone', 'accelerometer'],
            [0.05, 0.1],
            ['Pa', 'Pa'],
            r"channel_units\[1\] = 'Pa': a accelerometer is in m/s\^2 or g",
        ),
        (['microphone'], [0.05, 0.1], ['Pa', 'g'], r'channel_kinds has 1 entries, channel_names has 2'),
    ],
)
def test_bad_lists_are_refused(kinds: list[str], sens: list[float], units: list[str], match: str) -> None:
    """Each bad entry is named by its parameter and index."""
    with pytest.raises(DriverError, match=match):
        channels_from_parameters(['a', 'b'], kinds, sens, units, [0, 1], 10.0)


def test_sim_volts_follow_each_channels_gain_and_sensitivity() -> None:
    """A channel 6 dB down with half the sensitivity reads a quarter of the volts of the reference one."""
    chans = channels_from_parameters(
        ['ref', 'far'], ['microphone', 'microphone'], [0.05, 0.025], ['Pa', 'Pa'], [0, 1], 10.0, [0.0, -6.0206]
    )
    pa = 10.0 * np.sin(np.linspace(0, 100, 20000))
    volts = sim_volts(chans, pa, np.zeros_like(pa), np.random.default_rng(0), noise_pa=0.0)
    assert np.max(volts[:, 0]) == pytest.approx(0.5, rel=1e-3)
    assert np.max(volts[:, 1]) == pytest.approx(0.125, rel=1e-3)
