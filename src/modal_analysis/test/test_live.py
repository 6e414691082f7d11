"""The live ema core against the offline estimator on the same streamed samples; chunk joining and gaps."""

from __future__ import annotations

import re

import numpy as np
import pytest

from modal_analysis.errors import EmaError
from modal_analysis.frf import estimate
from modal_analysis.live import LiveEma, LiveSettings
from modal_analysis.sim import HammerSettings, ModalSystem, hammer_test
from modal_analysis.stream import Chunk, ChunkJoiner, recording_from_chunks

FS = 25600.0
POINTS = ('1+Z', '2+Z', '3+Z')
FORCE = 'force@1+Z'


def _stream() -> tuple[np.ndarray, np.ndarray, float, np.ndarray]:
    """Force (n,) and responses (3, n) of 6 hits in one stream, with the clip levels; hit 1 doubles, hit 4 clips."""
    shapes = np.array([[1.0, 0.8], [0.5, -0.7], [-0.4, 0.9]])
    system = ModalSystem(np.array([1800.0, 4200.0]), np.array([0.004, 0.006]), shapes, POINTS, 0)
    rec = hammer_test(system, HammerSettings(sample_rate_hz=FS, hits=6, double_hit=1, overload=4, record_s=0.5))
    force = np.concatenate([t.force for t in rec.takes])
    responses = np.concatenate([t.responses for t in rec.takes], axis=1)
    assert rec.force_full_scale is not None and rec.response_full_scale is not None
    return force, responses, rec.force_full_scale, np.array(rec.response_full_scale)


def _chunks(force: np.ndarray, responses: np.ndarray, f_fs: float, r_fs: np.ndarray, n: int = 1280) -> list[Chunk]:
    out = []
    for i in range(0, force.size, n):
        out.append(Chunk(FORCE, 'N', i, FS, f_fs, force[i : i + n].astype(np.float32).astype(np.float64)))
        for k, p in enumerate(POINTS):
            data = responses[k, i : i + n].astype(np.float32).astype(np.float64)
            out.append(Chunk(p, 'm/s^2', i, FS, float(r_fs[k]), data))
    return out


SETTINGS = LiveSettings(force_channel=FORCE, points=POINTS, trigger_n=20.0, record_s=0.45)


def test_live_frfs_equal_the_offline_estimate_of_the_same_samples() -> None:
    """Fed chunk by chunk, the live core cuts, judges and averages the hits exactly as `ema analyze` does."""
    chunks = _chunks(*_stream())
    live = LiveEma(SETTINGS, source='rec')
    verdicts = [v for c in chunks for v in live.add(c)]
    assert len(verdicts) == 6
    reasons = [v.reason for v in verdicts]
    assert reasons[1].startswith('double hit') and reasons[4].startswith('overload: force')
    assert [v.used for v in verdicts] == [True, False, True, True, False, True]
    offline = estimate(recording_from_chunks(chunks, FORCE, POINTS, '1+Z', 'rec'), SETTINGS.frf_settings())
    assert live.frfs is not None
    assert live.frfs.hits_used == offline.hits_used
    assert [(r.hit, r.reason) for r in live.frfs.rejected] == [(r.hit, r.reason) for r in offline.rejected]
    np.testing.assert_array_equal(live.frfs.frequency_hz, offline.frequency_hz)
    np.testing.assert_allclose(live.frfs.frf, offline.frf, rtol=1e-12, atol=0)
    assert live.frfs.coherence is not None and offline.coherence is not None
    np.testing.assert_allclose(live.frfs.coherence, offline.coherence, rtol=1e-12, atol=1e-15)


def test_live_core_keeps_only_a_hit_of_samples() -> None:
    """The stream buffer stays about one record long however many hits pass."""
    live = LiveEma(SETTINGS)
    for c in _chunks(*_stream()):
        live.add(c)
        assert live._force.size <= round((SETTINGS.record_s + 0.1) * FS)


def test_a_lost_chunk_ends_the_take_and_is_named() -> None:
    """A gap in the sample index splits the stream into two takes; the hit across it is lost, not corrupted."""
    chunks = [c for c in _chunks(*_stream()) if c.first_sample_index != 1280 * 30]
    joiner = ChunkJoiner(FORCE, POINTS)
    for c in chunks:
        joiner.add(c)
    assert joiner.gaps and joiner.gaps[0] == f'{FORCE}: samples {1280 * 30}-{1280 * 31 - 1} missing'
    rec = recording_from_chunks(chunks, FORCE, POINTS, '1+Z', 'rec')
    assert [t.force.size for t in rec.takes] == [1280 * 30, 6 * 12800 - 1280 * 31]
    live = LiveEma(SETTINGS, source='rec')
    verdicts = [v for c in chunks for v in live.add(c)]
    offline = estimate(rec, SETTINGS.frf_settings())
    assert len(verdicts) == len(offline.hits_used) + len(offline.rejected) == 5
    assert live.frfs is not None
    np.testing.assert_allclose(live.frfs.frf, offline.frf, rtol=1e-12, atol=0)


def test_channels_that_start_apart_or_lose_one_chunk_still_join() -> None:
    """Responses heard from chunk 20 on (a node started after the DAQ) and one lost force chunk: blocks go on."""
    chunks = [
        c
        for c in _chunks(*_stream())
        if not (c.channel != FORCE and c.first_sample_index < 1280 * 20)
        and not (c.channel == FORCE and c.first_sample_index == 1280 * 40)
    ]
    joiner = ChunkJoiner(FORCE, POINTS)
    blocks = [b for c in chunks for b in joiner.add(c)]
    starts = [b.first_sample_index // 1280 for b in blocks]
    assert starts == [k for k in range(20, 60) if k != 40]
    assert f'sample {1280 * 40}: no chunk of {FORCE}' in joiner.gaps
    assert f'sample 0: no chunk of {", ".join(POINTS)}' in joiner.gaps
    rec = recording_from_chunks(chunks, FORCE, POINTS, '1+Z', 'rec')
    assert [t.force.size for t in rec.takes] == [1280 * 20, 1280 * 19]


def test_a_chunk_in_another_unit_is_refused_by_name() -> None:
    with pytest.raises(EmaError, match="channel '2\\+Z' is in 'Pa', expected 'm/s\\^2'"):
        ChunkJoiner(FORCE, POINTS).add(Chunk('2+Z', 'Pa', 0, FS, 0.0, np.zeros(4)))


@pytest.mark.parametrize(
    ('values', 'message'),
    [
        ({'points': []}, 'parameter points'),
        ({'points': ['1+Z'], 'force_channel': 'hammer'}, "force_channel = 'hammer'"),
        ({'points': ['1+Z'], 'trigger_n': -1.0}, 'trigger_n = -1.0'),
        ({'points': ['1+Z'], 'trigger_n': 'hard'}, "trigger_n = 'hard' must be a number"),
        ({'points': ['1+Z'], 'colour': 'red'}, 'unknown parameter(s) colour'),
        ({'points': ['1+Z'], 'record_s': 0.5, 'pretrigger_s': 0.6}, 'pretrigger_s = 0.6'),
        ({'points': ['1+Z'], 'exponential_end': 0.0}, 'exponential_end = 0.0'),
        ({'points': ['1+Z'], 'estimator': 'H3'}, "estimator = 'H3'"),
        ({'points': ['1+Z'], 'upper_hz': float('nan')}, 'upper_hz = nan'),
    ],
)
def test_live_settings_refuse_bad_values_by_name(values: dict, message: str) -> None:
    with pytest.raises(EmaError, match=re.escape(message)):
        LiveSettings.from_mapping(values)


def test_a_hit_with_non_finite_samples_is_rejected_by_name() -> None:
    """A NaN in a response (damaged data) rejects that hit, named; the others still average."""
    force, responses, f_fs, r_fs = _stream()
    responses = responses.copy()
    responses[1, 3 * 12800 + 500] = np.nan  # inside hit 3 (hits are 0.5 s = 12800 samples apart)
    live = LiveEma(SETTINGS, source='rec')
    verdicts = [v for c in _chunks(force, responses, f_fs, r_fs) for v in live.add(c)]
    assert verdicts[3].reason == 'damaged: response 2+Z has 1 non-finite samples'
    assert live.frfs is not None and np.all(np.isfinite(live.frfs.frf))


def test_a_chunk_without_a_sample_rate_is_refused() -> None:
    with pytest.raises(EmaError, match=re.escape("channel 'force@1+Z': sample rate 0.0 Hz is not a positive rate")):
        ChunkJoiner(FORCE, POINTS).add(Chunk(FORCE, 'N', 0, 0.0, 0.0, np.zeros(4)))
