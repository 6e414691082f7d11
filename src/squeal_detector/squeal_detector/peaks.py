"""Tonal peaks of STFT frames: sub-bin frequency, tone level, A-weighted level and prominence.

All frames of a block are processed at once (vectorised over frames and peaks).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from squeal_detector.aweighting import a_weighting_db
from squeal_detector.harmonics import label_harmonics
from squeal_detector.levels import LevelReference, level_db
from squeal_detector.settings import DetectorSettings
from squeal_detector.stft import StftPlan

_LEAKAGE_MARGIN_DB = 6.0
"""A weaker peak within this of a stronger peak's leakage envelope is taken for leakage and dropped."""


@dataclass
class PeakTable:
    """The peaks of a block of frames, as flat arrays sorted by frame then by descending level."""

    frame: NDArray[np.int64]
    """Index of the frame (within the block) of each peak."""
    frequency_hz: NDArray[np.float64]
    level_db: NDArray[np.float64]
    """Tone level [dB re the channel reference]: main-lobe power minus the background under it."""
    level_dba: NDArray[np.float64]
    """A-weighted tone level [dB(A)]; NaN for vibration."""
    prominence_db: NDArray[np.float64]
    """Peak bin over the mean local background [dB]."""
    harmonic_order: NDArray[np.int64]
    """1 for a fundamental, n for the n-th harmonic of a peak present in the same frame."""
    fundamental_hz: NDArray[np.float64]
    overall_db: NDArray[np.float64]
    """Per frame: overall level in the analysed band [dB re reference]."""
    overall_dba: NDArray[np.float64]
    """Per frame: overall A-weighted level in the analysed band [dB(A)]; NaN for vibration."""

    def __len__(self) -> int:
        return len(self.frame)

    def frame_slices(self, n_frames: int) -> NDArray[np.int64]:
        """Boundaries b such that the peaks of frame i are [b[i], b[i+1])."""
        return np.searchsorted(self.frame, np.arange(n_frames + 1))

    def gate_level(self) -> NDArray[np.float64]:
        """The level compared with the event thresholds: dB(A) for sound, dB for vibration."""
        return np.where(np.isnan(self.level_dba), self.level_db, self.level_dba)


class PeakFinder:
    """Finds the tonal peaks of power spectra planned by a StftPlan, for one channel's level reference."""

    def __init__(self, plan: StftPlan, settings: DetectorSettings, reference: LevelReference) -> None:
        self.plan = plan
        self.settings = settings
        self.reference = reference
        f = plan.frequencies_hz
        nyquist = plan.sample_rate_hz / 2.0
        f_hi = min(settings.f_max_hz, nyquist)
        k = plan.tone_half_width
        n = len(f)
        self._in_band = (f >= settings.f_min_hz) & (f <= f_hi)
        in_bins = np.nonzero(self._in_band)[0]
        self._in_band_slice = slice(int(in_bins[0]), int(in_bins[-1]) + 1)
        self._peak_ok = self._in_band.copy()
        self._peak_ok[: k + 1] = False
        self._peak_ok[n - k - 1 :] = False
        self._a_lin: NDArray[np.float64] | None = None
        if reference.a_weighted:
            gains = a_weighting_db(f)
            self._a_lin = np.where(self._in_band, 10.0 ** (np.nan_to_num(gains, neginf=-400.0) / 10.0), 0.0)
        # Background: a middle order statistic of blocks of bins (tiling the band, the last block flush with
        # its end), scaled to the mean noise power and interpolated linearly between block centres.
        block = min(max(8, round(settings.background_block_hz / plan.delta_f)), n)
        self._block = block
        self._n_full = n // block
        self._tail = n % block > 0
        self._kth = (block - 1) // 2
        # E[k-th smallest of `block` exponential samples] / mean = sum_{i=block-k}^{block} 1/i (k 0-based).
        self._to_mean = 1.0 / float(np.sum(1.0 / np.arange(block - self._kth, block + 1)))
        starts = block * np.arange(self._n_full)
        if self._tail:
            starts = np.append(starts, n - block)
        n_blocks = len(starts)
        centres = starts + (block - 1) / 2.0
        pos = np.interp(np.arange(n), centres, np.arange(n_blocks, dtype=np.float64))
        self._i0 = np.floor(pos).astype(np.int64)
        self._i1 = np.minimum(self._i0 + 1, n_blocks - 1)
        self._w1 = pos - self._i0
        self._prominence_lin = 10.0 ** (settings.min_prominence_db / 10.0)
        # Runs of bins between the same two block centres, for a cheap conservative threshold.
        cuts = np.flatnonzero(np.diff(self._i0)) + 1
        self._run_lengths = np.diff(np.concatenate(([0], cuts, [n])))
        run_starts = np.concatenate(([0], cuts))
        self._run_i0 = self._i0[run_starts]
        self._run_i1 = self._i1[run_starts]

    def block_statistics(self, power: NDArray[np.float64]) -> NDArray[np.float64]:
        """Mean noise power per bin of each block of bins (frames, blocks), from a robust order statistic."""
        frames = power.shape[0]
        block, kth = self._block, self._kth
        full = power[:, : self._n_full * block].reshape(frames, self._n_full, block)
        stat = np.partition(full, kth, axis=2)[:, :, kth]
        if self._tail:
            last = np.partition(power[:, -block:], kth, axis=1)[:, kth]
            stat = np.concatenate((stat, last[:, None]), axis=1)
        stat *= self._to_mean
        return stat

    def background(self, power: NDArray[np.float64]) -> NDArray[np.float64]:
        """Mean noise power per bin under each bin: the block statistics interpolated between block centres."""
        stat = self.block_statistics(power)
        return stat[:, self._i0] * (1.0 - self._w1) + stat[:, self._i1] * self._w1

    def find(self, power: NDArray[np.float64]) -> PeakTable:
        """The peaks of every frame of power (frames, band bins)."""
        n_frames = power.shape[0]
        ref = self.reference.value
        overall = np.sum(power[:, self._in_band_slice], axis=1)
        overall_db = level_db(overall, ref)
        overall_dba = level_db(power @ self._a_lin, ref) if self._a_lin is not None else np.full(n_frames, np.nan)
        if n_frames == 0:
            return _empty_table(overall_db, overall_dba)
        stat = self.block_statistics(power)
        # Prominent bins first (sparse): against the lower of the two neighbouring block values (a superset),
        # then exactly against the interpolated background, then local maxima, inside the peak range.
        low = np.minimum(stat[:, self._run_i0], stat[:, self._run_i1]) * self._prominence_lin
        fi, ki = np.nonzero(power > np.repeat(low, self._run_lengths, axis=1))
        ok = self._peak_ok[ki]
        fi, ki = fi[ok], ki[ok]
        w1 = self._w1[ki]
        noise = stat[fi, self._i0[ki]] * (1.0 - w1) + stat[fi, self._i1[ki]] * w1
        centre = power[fi, ki]
        ok = (centre > noise * self._prominence_lin) & (centre > power[fi, ki - 1]) & (centre >= power[fi, ki + 1])
        fi, ki, noise = fi[ok], ki[ok], noise[ok]
        # Sub-bin frequency: log-parabolic interpolation corrected for the window's bias.
        a = np.log(np.maximum(power[fi, ki - 1], 1e-300))
        b = np.log(np.maximum(power[fi, ki], 1e-300))
        c = np.log(np.maximum(power[fi, ki + 1], 1e-300))
        denom = a - 2.0 * b + c
        est = np.where(denom < 0.0, 0.5 * (a - c) / np.where(denom < 0.0, denom, -1.0), 0.0)
        est = np.clip(est, -0.5, 0.5)
        table_est, table_true = self.plan.interpolation_table
        delta = np.interp(est, table_est, table_true)
        df = self.plan.delta_f
        freq = self.plan.frequencies_hz[ki] + delta * df
        # Tone power: the main-lobe bins minus the background under them.
        k = self.plan.tone_half_width
        offsets = np.arange(-k, k + 1)
        lobe = power[fi[:, None], ki[:, None] + offsets[None, :]].sum(axis=1)
        tone = np.maximum(lobe - (2 * k + 1) * noise, power[fi, ki] * 1e-3)
        peak_db = 10.0 * np.log10(power[fi, ki])
        prominence = 10.0 * np.log10(power[fi, ki] / noise)
        keep = self._unmask(fi, freq, peak_db)
        fi, freq, tone, prominence = fi[keep], freq[keep], tone[keep], prominence[keep]
        levels = level_db(tone, ref)
        # Sort by frame then loudest first, and keep max_peaks per frame.
        order = np.lexsort((-levels, fi))
        fi, freq, levels, prominence = fi[order], freq[order], levels[order], prominence[order]
        first = np.searchsorted(fi, fi, side='left')
        rank = np.arange(len(fi)) - first
        keep = rank < self.settings.max_peaks
        fi, freq, levels, prominence = fi[keep], freq[keep], levels[keep], prominence[keep]
        levels_a = levels + a_weighting_db(freq) if self.reference.a_weighted else np.full(len(fi), np.nan)
        order_h, fund = label_harmonics(fi, freq, self.settings, df)
        return PeakTable(
            fi.astype(np.int64), freq, levels, levels_a, prominence, order_h, fund, overall_db, overall_dba
        )

    def _unmask(
        self, fi: NDArray[np.int64], freq: NDArray[np.float64], peak_db: NDArray[np.float64]
    ) -> NDArray[np.bool_]:
        """Which peaks are tones rather than the leakage (side lobes) of a stronger peak in the same frame."""
        keep = np.ones(len(fi), dtype=bool)
        counts = np.bincount(fi)
        multi = np.nonzero(counts[fi] > 1)[0]
        if len(multi) == 0:
            return keep
        sub_f, sub_freq, sub_db = fi[multi], freq[multi], peak_db[multi]
        frames, inverse = np.unique(sub_f, return_inverse=True)
        starts = np.searchsorted(sub_f, frames)
        col = np.arange(len(sub_f)) - starts[inverse]
        width = int(col.max()) + 1
        grid_f = np.full((len(frames), width), np.nan)
        grid_db = np.full((len(frames), width), -np.inf)
        grid_f[inverse, col] = sub_freq
        grid_db[inverse, col] = sub_db
        dist = np.abs(grid_f[:, :, None] - grid_f[:, None, :]) / self.plan.delta_f  # [frame, j, i]
        env = self.plan.leakage_db
        idx = np.minimum(np.nan_to_num(dist * 8.0, nan=len(env) - 1).astype(np.int64), len(env) - 1)
        limit = grid_db[:, None, :] + env[idx] + _LEAKAGE_MARGIN_DB
        stronger = grid_db[:, None, :] > grid_db[:, :, None]
        masked = np.any(stronger & (grid_db[:, :, None] < limit), axis=2)
        keep[multi] = ~masked[inverse, col]
        return keep


def _empty_table(overall_db: NDArray[np.float64], overall_dba: NDArray[np.float64]) -> PeakTable:
    e = np.empty(0)
    return PeakTable(np.empty(0, dtype=np.int64), e, e, e, e, np.empty(0, dtype=np.int64), e, overall_db, overall_dba)
