"""The ema node's message conversions: a SignalChunk into the core's Chunk, FRFs into an FrfEstimate."""

from __future__ import annotations

import array

import numpy as np

from brake_bench_msgs.msg import SignalChunk
from modal_analysis.live import HitVerdict
from modal_analysis.nodes.ema import chunk_of, frf_message
from modal_analysis.records import FrfSet, Rejection


def test_chunk_of_keeps_the_samples_and_their_index() -> None:
    msg = SignalChunk(channel='2+Z', unit='m/s^2', sample_rate_hz=25600.0, first_sample_index=1280, full_scale=2e4)
    msg.data = array.array('f', np.array([0.5, -1.25, 3.0], dtype=np.float32).tobytes())
    c = chunk_of(msg)
    assert (c.channel, c.unit, c.first_sample_index, c.sample_rate_hz, c.full_scale) == (
        '2+Z',
        'm/s^2',
        1280,
        25600.0,
        2e4,
    )
    np.testing.assert_array_equal(c.data, [0.5, -1.25, 3.0])


def test_frf_message_holds_points_by_frequency_up_to_the_limit() -> None:
    f = np.array([0.0, 100.0, 200.0, 300.0])
    h = np.array([[1 + 2j, 3 + 4j, 5 + 6j, 7 + 8j], [-1j, -2j, -3j, -4j]])
    frfs = FrfSet(
        f, h, ('1+Z', '2+Z'), '1+Z', coherence=np.full((2, 4), 0.9), rejected=(Rejection('hit 2', 'double hit'),)
    )
    msg = frf_message(frfs, HitVerdict('hit 3', ''), upper_hz=200.0, hits_used=2)
    assert list(msg.frequency_hz) == [0.0, 100.0, 200.0]
    re = np.asarray(msg.frf_real).reshape(2, 3)
    im = np.asarray(msg.frf_imag).reshape(2, 3)
    np.testing.assert_array_equal(re + 1j * im, h[:, :3])
    assert np.asarray(msg.coherence).size == 6
    assert (msg.hit, msg.verdict, msg.hits_used, list(msg.rejected)) == ('hit 3', 'used', 2, ['hit 2: double hit'])
    everything = frf_message(frfs, HitVerdict('hit 4', 'overload: force'), upper_hz=0.0, hits_used=2)
    assert len(everything.frequency_hz) == 4 and everything.verdict == 'overload: force'
