"""The rolling spectrogram: calibrated rows, the fixed colour scale, gaps, and the marks beside the tones."""

from __future__ import annotations

import numpy as np
import pytest

from bench_live.settings import BridgeSettings
from bench_live.spectrogram import (
    EMPTY_RGB,
    MARK_RGB,
    MARK_STRIP_PX,
    RollingSpectrogram,
    colour_index,
    colour_table,
)

FS = 20000.0
P_REF = 20e-6


def tone(seconds: float, frequency_hz: float, rms_pa: float, start: int = 0) -> np.ndarray:
    t = (np.arange(round(seconds * FS)) + start) / FS
    return (np.sqrt(2.0) * rms_pa * np.sin(2 * np.pi * frequency_hz * t)).astype(np.float32)


def make(**overrides: object) -> RollingSpectrogram:
    return RollingSpectrogram(BridgeSettings(**overrides), FS, P_REF, '20 uPa')


def test_a_1_pa_tone_reads_94_db_in_its_row_and_the_colour_of_94_db() -> None:
    spec = make(history_s=2.0, hop_s=0.05, image_rows=200, f_max_hz=10000.0, db_min=20.0, db_max=100.0)
    signal = tone(1.0, 3000.0, 1.0)  # 3000 Hz sits on a 10 Hz bin
    for k in range(0, len(signal), 1000):  # 50 ms chunks
        spec.feed(signal[k : k + 1000], k, k / FS)
    row = spec.row_of(3000.0)
    assert row is not None
    levels = spec.ordered()[::-1]
    newest = levels[:, -1]
    assert newest[row] == pytest.approx(20 * np.log10(1.0 / P_REF), abs=0.05)  # 93.98 dB
    assert np.nanmax(np.delete(newest, [row - 1, row, row + 1])) < 40.0  # Hann sidelobes far below
    image = spec.image()
    assert (image.width, image.height) == (spec.columns + MARK_STRIP_PX, 200)
    expected = tuple(colour_table('inferno')[colour_index(np.array([93.98]), 20.0, 100.0)[0]])
    assert image.pixel(row, spec.columns - 1) == expected
    assert image.t_end_s == pytest.approx((len(signal) - 2000) / FS + 0.05, abs=1e-9)  # newest frame centre


def test_the_scale_is_fixed_not_fitted_so_two_levels_keep_their_colours() -> None:
    quiet, loud = make(history_s=1.0), make(history_s=1.0)
    quiet.feed(tone(0.5, 3000.0, 0.03), 0, 0.0)  # 63.5 dB
    loud.feed(tone(0.5, 3000.0, 2.0), 0, 0.0)  # 100 dB
    row = quiet.row_of(3000.0)
    q, lo = quiet.image().pixel(row, quiet.columns - 1), loud.image().pixel(row, loud.columns - 1)
    table = colour_table('inferno')
    assert q == tuple(table[colour_index(np.array([20 * np.log10(0.03 / P_REF)]), 20.0, 100.0)[0]])
    assert lo == tuple(table[255])
    assert q != lo


def test_levels_outside_the_scale_clip_to_its_ends() -> None:
    idx = colour_index(np.array([-50.0, 20.0, 60.0, 100.0, 180.0, np.nan]), 20.0, 100.0)
    assert idx.tolist() == [0, 0, 128, 255, 255, 0]


def test_dropped_chunks_leave_empty_columns_for_the_time_lost() -> None:
    spec = make(history_s=2.0, hop_s=0.05)
    first = tone(0.5, 2000.0, 1.0)
    spec.feed(first, 0, 0.0)
    filled = int(np.sum(~np.isnan(spec.ordered()[0])))
    gap = round(0.5 * FS)
    spec.feed(tone(0.2, 2000.0, 1.0, start=len(first) + gap), len(first) + gap, (len(first) + gap) / FS)
    column_has_data = ~np.isnan(spec.ordered()[0])
    assert int(np.sum(column_has_data)) == filled + 3  # the 0.2 s after the gap: (4000 - 2000) / 1000 + 1
    assert column_has_data[-(3 + 10) :].tolist() == [False] * 10 + [True] * 3  # 0.5 s lost / 0.05 s hop
    assert column_has_data[-(3 + 11)]
    assert spec.image().pixel(0, spec.columns - 4) == EMPTY_RGB


def test_marked_frequencies_are_drawn_in_the_strip_beside_the_tones() -> None:
    spec = make(history_s=1.0, image_rows=100, f_max_hz=10000.0)
    spec.feed(tone(0.3, 3500.0, 1.0), 0, 0.0)
    image = spec.image([3528.0, 12000.0])  # the second lies above the drawn band
    assert image.marks_hz == (3528.0,)
    row = spec.row_of(3528.0)
    strip = spec.columns + MARK_STRIP_PX // 2
    assert image.pixel(row, strip) == MARK_RGB
    assert image.pixel(0, strip) != MARK_RGB
    assert spec.row_of(12000.0) is None


def test_the_band_is_clipped_to_nyquist() -> None:
    spec = RollingSpectrogram(BridgeSettings(f_max_hz=20000.0), 16000.0, P_REF, '20 uPa')
    assert spec.f_max_hz == 8000.0
