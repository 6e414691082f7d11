"""STFT of a sample stream on a fixed frame grid: calibrated power spectra per frame via ShortTimeFFT.

Frame ``j`` of a stream covers samples ``[j*hop, j*hop + n)`` of the stream's running sample index, so
the live node (chunk by chunk) and the offline analysis (whole files) compute the very same frames.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.signal import ShortTimeFFT, get_window

from squeal_detector.errors import DetectorError
from squeal_detector.settings import DetectorSettings

QUALITY_OK = 0
QUALITY_NAN = 1
QUALITY_CLIPPED = 2
QUALITY_GAP = 3
"""Frame quality codes, the same as SpectrumPeaks.QUALITY_*."""

_MAX_FRAMES_PER_ROW = 64
"""Most frames per row when ShortTimeFFT runs over many rows of a long signal at once."""


@dataclass(frozen=True)
class StftPlan:
    """The STFT of one sample rate: window, hop, analysed band and the window's spectral properties."""

    sample_rate_hz: float
    window_samples: int
    hop_samples: int
    stft: ShortTimeFFT
    band: slice
    """Bins of the analysed band, with a margin of tone_half_width bins on each side where possible."""
    frequencies_hz: NDArray[np.float64]
    """Bin frequencies of the band [Hz]."""
    tone_half_width: int
    """A tone's power is summed over its peak bin +- this many bins (the window's main lobe)."""
    leakage_db: NDArray[np.float64]
    """Envelope of the window's spectral leakage [dB re main-lobe peak] at 0, 1/8, 2/8 ... bins."""
    interpolation_table: tuple[NDArray[np.float64], NDArray[np.float64]]
    """(estimated, true) sub-bin offsets that correct the log-parabolic interpolation of this window."""
    edge_db: float
    """Level drop of a frame centred half a hop before an abrupt tone onset (or after its end) [dB]:
    frames within this of the tone's level are inside the tone, which puts onset and offset on the nearest
    frame."""

    @classmethod
    def build(cls, settings: DetectorSettings, sample_rate_hz: float) -> StftPlan:
        """Plan the STFT for a sample rate; the band is clipped to the Nyquist frequency."""
        if not (math.isfinite(sample_rate_hz) and sample_rate_hz > 0.0):
            msg = f'sample_rate_hz must be a positive number, got {sample_rate_hz!r}'
            raise DetectorError(msg)
        n = round(settings.window_length_s * sample_rate_hz)
        if n < 16:
            msg = (
                f'window_length_s={settings.window_length_s} gives {n} samples at {sample_rate_hz} Hz; '
                'at least 16 are needed'
            )
            raise DetectorError(msg)
        hop = max(1, round(n * settings.hop_fraction))
        win = get_window(settings.window, n, fftbins=True)
        # phase_shift=None: only magnitudes are used, so the per-slice roll that aligns phases is skipped.
        # A float32 window keeps the FFTs in single precision (as the samples come: SignalChunk is float32),
        # about 25 % faster; its rounding floor lies some 140 dB under the loudest tone.
        stft = ShortTimeFFT(
            win.astype(np.float32), hop, sample_rate_hz, fft_mode='onesided2X', scale_to='psd', phase_shift=None
        )
        df = stft.delta_f
        nyquist = sample_rate_hz / 2.0
        f_hi = min(settings.f_max_hz, nyquist)
        if settings.f_min_hz >= f_hi:
            msg = f'f_min_hz={settings.f_min_hz} is not below the Nyquist frequency {nyquist} Hz'
            raise DetectorError(msg)
        k_half, leakage, table = _window_properties(win)
        tail = np.cumsum((win**2)[::-1])[::-1] / np.sum(win**2)
        edge_db = float(-10.0 * np.log10(tail[min(n - 1, stft.m_num_mid + hop // 2)]))
        k0 = max(0, math.floor(settings.f_min_hz / df) - k_half - 1)
        k1 = min(stft.f_pts, math.ceil(f_hi / df) + k_half + 2)
        band = slice(k0, k1)
        return cls(
            sample_rate_hz,
            n,
            hop,
            stft,
            band,
            np.asarray(stft.f[band], dtype=np.float64),
            k_half,
            leakage,
            table,
            edge_db,
        )

    @property
    def delta_f(self) -> float:
        """Bin spacing [Hz]."""
        return float(self.stft.delta_f)

    @property
    def hop_s(self) -> float:
        """Time between frames [s]."""
        return self.hop_samples / self.sample_rate_hz

    @property
    def window_s(self) -> float:
        """Window length [s]."""
        return self.window_samples / self.sample_rate_hz

    def n_frames(self, n_samples: int) -> int:
        """Number of complete frames in n_samples samples that start on a frame boundary."""
        if n_samples < self.window_samples:
            return 0
        return (n_samples - self.window_samples) // self.hop_samples + 1

    def power(self, samples: NDArray[np.floating[Any]]) -> NDArray[np.float64]:
        """Power per bin (mean square per bin, unit^2) of the band for every complete frame of samples (float32).

        samples[0] must be the first sample of a frame. Returns an array (frames, band bins).
        Long signals run through ShortTimeFFT as many rows at once (its loop runs over the frames of a
        row, each step transforming all rows), which is several times faster than one long row.
        """
        n_frames = self.n_frames(len(samples))
        n_bins = self.band.stop - self.band.start
        if n_frames == 0:
            return np.empty((0, n_bins))
        samples = np.asarray(samples, dtype=np.float32)
        hop, n = self.hop_samples, self.window_samples
        k_offset = self.stft.m_num_mid
        per_row = max(8, min(_MAX_FRAMES_PER_ROW, math.isqrt(n_frames)))
        if n_frames <= per_row:
            spec = self.stft.stft(samples, p0=0, p1=n_frames, k_offset=k_offset)[self.band]
            power = np.ascontiguousarray((spec.real * spec.real + spec.imag * spec.imag).T)
        else:
            rows = -(-n_frames // per_row)
            row_len = (per_row - 1) * hop + n
            needed = (rows - 1) * per_row * hop + row_len
            padded = (
                samples
                if len(samples) >= needed
                else np.concatenate((samples, np.zeros(needed - len(samples), dtype=np.float32)))
            )
            view = np.lib.stride_tricks.sliding_window_view(padded, row_len)[:: per_row * hop][:rows]
            spec = self.stft.stft(view, p0=0, p1=per_row, k_offset=k_offset)[:, self.band, :]
            sq = spec.real * spec.real + spec.imag * spec.imag  # (rows, bins, frames of the row)
            power = np.ascontiguousarray(sq.transpose(0, 2, 1)).reshape(rows * per_row, n_bins)[:n_frames]
        power *= self.delta_f
        return power


def _window_properties(
    win: NDArray[np.float64],
) -> tuple[int, NDArray[np.float64], tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """Main-lobe half width, leakage envelope and interpolation correction of a window, from its DTFT."""
    n = len(win)
    over = 64
    spectrum = np.abs(np.fft.rfft(win, n * over)) ** 2
    spectrum /= spectrum[0]

    def power_at(offset_bins: NDArray[np.float64]) -> NDArray[np.float64]:
        idx = np.abs(offset_bins) * over
        return np.interp(idx, np.arange(len(spectrum)), spectrum)

    # Half width: the smallest K such that bins peak-K..peak+K hold >= 99.9 % of a tone's power for any offset.
    total = float(np.sum(win**2) * n)  # Parseval: sum over all N bins of |W|^2, normalised below
    k_half = 1
    for k in range(1, 12):
        worst = 1.0
        for delta in np.linspace(-0.5, 0.5, 11):
            bins = np.arange(-k, k + 1) - delta
            worst = min(worst, float(np.sum(power_at(bins))) * (np.sum(win) ** 2) / total)
        k_half = k
        if worst >= 0.999:
            break
    # Leakage envelope: the largest leakage at or beyond each distance, on a 1/8-bin grid up to 1/8 of n.
    step = over // 8
    samples = spectrum[: (n // 2) * over : step]
    envelope = np.maximum.accumulate(samples[::-1])[::-1]
    with np.errstate(divide='ignore'):
        leakage_db = 10.0 * np.log10(np.maximum(envelope, 1e-30))
    # Log-parabolic interpolation bias, tabulated over the true offset.
    true = np.linspace(-0.5, 0.5, 401)
    a = np.log(power_at(-1.0 - true))
    b = np.log(power_at(-true))
    c = np.log(power_at(1.0 - true))
    est = 0.5 * (a - c) / (a - 2.0 * b + c)
    order = np.argsort(est)
    return k_half, leakage_db, (est[order], true[order])


@dataclass
class FrameBlock:
    """Complete frames produced by one feed: their start indices, power spectra and quality."""

    start_index: NDArray[np.int64]
    """Running sample index of each frame's first sample."""
    power: NDArray[np.float64]
    """(frames, band bins) power per bin [unit^2]."""
    quality: NDArray[np.uint8]
    """QUALITY_* per frame."""

    def __len__(self) -> int:
        return len(self.start_index)


@dataclass
class StreamingStft:
    """Turns a stream of sample blocks (with running indices) into complete STFT frames.

    A jump forward in the running index (dropped chunks) restarts framing at the next frame boundary after
    the jump, never filling the gap; the first frame after it is flagged QUALITY_GAP. Samples already seen
    are ignored; index 0 after data restarts the stream. NaN samples are zeroed and their frames flagged
    QUALITY_NAN; samples at or beyond full scale flag their frames QUALITY_CLIPPED.
    """

    plan: StftPlan
    _buffer: NDArray[np.float32] = field(default_factory=lambda: np.empty(0, dtype=np.float32))
    _flags: NDArray[np.uint8] = field(default_factory=lambda: np.empty(0, dtype=np.uint8))
    _buffer_start: int = 0
    _expected: int | None = None
    _gap_pending: bool = False
    gaps: int = 0
    """Number of forward jumps seen."""
    dropped_samples: int = 0
    """Samples missing in the stream (sum of the jumps)."""

    def feed(self, data: NDArray[np.floating], first_sample_index: int, full_scale: float = 0.0) -> FrameBlock:
        """Add a block of samples whose first one has running index first_sample_index; return new frames."""
        x = np.asarray(data, dtype=np.float32)
        hop = self.plan.hop_samples
        if self._expected is None or (first_sample_index == 0 and self._expected > 0):
            self._restart(first_sample_index, gap=False)
        elif first_sample_index > self._expected:
            self.gaps += 1
            self.dropped_samples += first_sample_index - self._expected
            self._restart(first_sample_index, gap=True)
        elif first_sample_index < self._expected:
            skip = self._expected - first_sample_index
            if skip >= len(x):
                return self._empty()
            x = x[skip:]
            first_sample_index = self._expected
        self._expected = first_sample_index + len(x)
        # Samples before the first frame boundary of a (re)started stream are not framed.
        lead = self._buffer_start - first_sample_index
        if lead > 0:
            x = x[lead:]
        flags = np.zeros(len(x), dtype=np.uint8)
        nan = np.isnan(x)
        if nan.any():
            x = np.where(nan, np.float32(0.0), x)
            flags[nan] = QUALITY_NAN
        if full_scale > 0.0:
            flags[(np.abs(x) >= full_scale) & ~nan] = QUALITY_CLIPPED
        self._buffer = np.concatenate((self._buffer, x)) if len(self._buffer) else x
        self._flags = np.concatenate((self._flags, flags)) if len(self._flags) else flags
        n_frames = self.plan.n_frames(len(self._buffer))
        if n_frames == 0:
            return self._empty()
        used = n_frames * hop
        power = self.plan.power(self._buffer[: (n_frames - 1) * hop + self.plan.window_samples])
        starts = self._buffer_start + hop * np.arange(n_frames, dtype=np.int64)
        quality = self._frame_quality(n_frames)
        if self._gap_pending:
            if quality[0] == QUALITY_OK:
                quality[0] = QUALITY_GAP
            self._gap_pending = False
        self._buffer = self._buffer[used:]
        self._flags = self._flags[used:]
        self._buffer_start += used
        return FrameBlock(starts, power, quality)

    def _frame_quality(self, n_frames: int) -> NDArray[np.uint8]:
        quality = np.zeros(n_frames, dtype=np.uint8)
        if not self._flags.any():
            return quality
        hop, n = self.plan.hop_samples, self.plan.window_samples
        for code in (QUALITY_CLIPPED, QUALITY_NAN):  # NaN wins over clipping
            counts = np.concatenate(([0], np.cumsum(self._flags == code)))
            starts = hop * np.arange(n_frames)
            hit = counts[starts + n] - counts[starts] > 0
            quality[hit] = code
        return quality

    def _restart(self, first_sample_index: int, *, gap: bool) -> None:
        hop = self.plan.hop_samples
        self._buffer = np.empty(0, dtype=np.float32)
        self._flags = np.empty(0, dtype=np.uint8)
        self._buffer_start = -(-first_sample_index // hop) * hop
        self._gap_pending = gap

    def _empty(self) -> FrameBlock:
        n_bins = self.plan.band.stop - self.plan.band.start
        return FrameBlock(np.empty(0, dtype=np.int64), np.empty((0, n_bins)), np.empty(0, dtype=np.uint8))
