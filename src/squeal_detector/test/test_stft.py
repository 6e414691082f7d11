"""Tests of the framed STFT: calibration, chunking independence, gaps, NaN and clipping."""

from __future__ import annotations

import numpy as np
import pytest

from squeal_detector.errors import DetectorError
from squeal_detector.settings import DetectorSettings
from squeal_detector.stft import (
    QUALITY_CLIPPED,
    QUALITY_GAP,
    QUALITY_NAN,
    QUALITY_OK,
    StftPlan,
    StreamingStft,
)

FS = 20000.0


@pytest.fixture
def plan() -> StftPlan:
    return StftPlan.build(DetectorSettings(), FS)


def test_plan_follows_settings(plan: StftPlan) -> None:
    """0.1 s Hamming at 20 kHz: 2000 samples, 70 % overlap = 600-sample hop, 10 Hz bins."""
    assert (plan.window_samples, plan.hop_samples) == (2000, 600)
    assert plan.delta_f == pytest.approx(10.0)
    assert plan.frequencies_hz[0] <= 200.0
    assert plan.frequencies_hz[-1] == pytest.approx(10000.0)


def test_power_is_calibrated_mean_square(plan: StftPlan) -> None:
    """A sine of amplitude 2 (mean square 2) sums to 2 over the bins of every frame."""
    t = np.arange(int(FS)) / FS
    power = plan.power(2.0 * np.sin(2 * np.pi * 3412.3 * t))
    assert power.shape == (plan.n_frames(len(t)), plan.band.stop - plan.band.start)
    np.testing.assert_allclose(power.sum(axis=1), 2.0, rtol=1e-3)


def test_batched_rows_equal_one_row_shorttimefft(plan: StftPlan) -> None:
    """The many-rows path gives the same spectra as a plain ShortTimeFFT over the same (float32) samples."""
    x = np.random.default_rng(3).standard_normal(int(FS * 7.3)).astype(np.float32)
    n = plan.n_frames(len(x))
    assert n > 64
    bare = plan.stft.stft(x, p0=0, p1=n, k_offset=plan.stft.m_num_mid)[plan.band].T
    np.testing.assert_allclose(plan.power(x), np.abs(bare) ** 2 * plan.delta_f, rtol=1e-9, atol=1e-18)


def test_frames_do_not_depend_on_chunking(plan: StftPlan) -> None:
    """Feeding in random chunk sizes gives the frames of feeding everything at once."""
    x = np.random.default_rng(4).standard_normal(int(FS * 2.1))
    whole = StreamingStft(plan).feed(x, 0)
    stream = StreamingStft(plan)
    rng = np.random.default_rng(5)
    starts, powers = [], []
    i = 0
    while i < len(x):
        n = int(rng.integers(1, 3000))
        block = stream.feed(x[i : i + n], i)
        starts.append(block.start_index)
        powers.append(block.power)
        i += n
    np.testing.assert_array_equal(np.concatenate(starts), whole.start_index)
    np.testing.assert_allclose(np.concatenate(powers), whole.power, rtol=1e-9, atol=1e-20)


def test_gap_restarts_framing_without_inventing_data(plan: StftPlan) -> None:
    """After dropped chunks no frame spans the gap, framing restarts on the grid, the first frame is GAP."""
    x = np.random.default_rng(6).standard_normal(20000)
    stream = StreamingStft(plan)
    a = stream.feed(x[:5000], 0)
    b = stream.feed(x[8000:], 8000)  # samples 5000..7999 lost
    assert stream.gaps == 1
    assert stream.dropped_samples == 3000
    assert a.start_index[-1] + plan.window_samples <= 5000
    assert b.start_index[0] >= 8000
    assert b.start_index[0] % plan.hop_samples == 0
    assert b.quality[0] == QUALITY_GAP
    assert np.all(b.quality[1:] == QUALITY_OK)
    # The frame after the gap is computed from real samples only.
    s = int(b.start_index[0])
    ref = plan.power(x[s : s + plan.window_samples])
    np.testing.assert_allclose(b.power[0], ref[0])


def test_repeated_samples_are_ignored(plan: StftPlan) -> None:
    """Samples re-sent (indices already seen) are skipped; the frames equal those of the clean stream."""
    x = np.random.default_rng(7).standard_normal(6000)
    stream = StreamingStft(plan)
    first = stream.feed(x[:4000], 0)
    again = stream.feed(x[2000:4000], 2000)  # a duplicate chunk
    assert len(again) == 0
    rest = stream.feed(x[3000:], 3000)  # overlaps 1000 samples already seen
    whole = StreamingStft(plan).feed(x, 0)
    np.testing.assert_array_equal(np.concatenate((first.start_index, rest.start_index)), whole.start_index)
    np.testing.assert_allclose(np.concatenate((first.power, rest.power)), whole.power, rtol=1e-9, atol=1e-20)


def test_nan_and_clipped_frames_are_flagged(plan: StftPlan) -> None:
    """NaN samples are zeroed and flag their frames NAN; samples at full scale flag CLIPPED; others OK."""
    x = 0.1 * np.random.default_rng(8).standard_normal(12000)
    x[3000] = np.nan
    x[9000] = 5.0
    block = StreamingStft(plan).feed(x, 0, full_scale=5.0)
    assert np.all(np.isfinite(block.power))
    for start, q in zip(block.start_index, block.quality, strict=True):
        covers_nan = start <= 3000 < start + plan.window_samples
        covers_clip = start <= 9000 < start + plan.window_samples
        expected = QUALITY_NAN if covers_nan else QUALITY_CLIPPED if covers_clip else QUALITY_OK
        assert q == expected


def test_bad_sample_rate_is_refused() -> None:
    """A zero or NaN sample rate, or one too low for the window, names the value."""
    with pytest.raises(DetectorError, match='sample_rate_hz'):
        StftPlan.build(DetectorSettings(), 0.0)
    with pytest.raises(DetectorError, match='Nyquist'):
        StftPlan.build(DetectorSettings(f_min_hz=500.0), 1000.0)
