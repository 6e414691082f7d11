"""Benchmark of the live view's core: the rolling spectrogram's cost per second of audio and per image.

One 20 kHz channel (a 3.5 kHz tone in noise), fed in 50 ms chunks as the bridge receives them, with the default
bridge settings (0.1 s Hann window, 50 ms hop, 256 rows over 0-10 kHz, 10 s history, a new image every 0.5 s):
CPU seconds per second of audio for feeding, milliseconds per image, and the image's size. Not a test: prints
numbers (best of N, one thread).

Usage: python bench/bench_live_view.py [--seconds 60] [--repeats 5]
"""

from __future__ import annotations

import argparse
import os
import time

for _var in ('OMP_NUM_THREADS', 'OPENBLAS_NUM_THREADS', 'MKL_NUM_THREADS'):
    os.environ.setdefault(_var, '1')  # one core

import numpy as np  # noqa: E402 - after the thread limits

from bench_live.settings import BridgeSettings  # noqa: E402
from bench_live.spectrogram import RollingSpectrogram  # noqa: E402

FS = 20000.0
CHUNK = 1000


def run(seconds: float) -> tuple[float, float, int]:
    """Feed `seconds` of audio; returns (CPU s per audio s of feeding, ms per image, image bytes)."""
    settings = BridgeSettings()
    rng = np.random.default_rng(0)
    n = round(seconds * FS)
    t = np.arange(n) / FS
    audio = (0.5 * np.sin(2 * np.pi * 3500.0 * t) + 0.01 * rng.standard_normal(n)).astype(np.float32)
    spec = RollingSpectrogram(settings, FS, 20e-6, '20 uPa')
    feed_s = image_s = 0.0
    images = 0
    size = 0
    next_image = 0.0
    for k in range(0, n, CHUNK):
        c0 = time.process_time()
        spec.feed(audio[k : k + CHUNK], k, k / FS)
        c1 = time.process_time()
        feed_s += c1 - c0
        if k / FS >= next_image:
            next_image += settings.image_period_s
            image = spec.image([3528.0])
            image_s += time.process_time() - c1
            images += 1
            size = len(image.rgb)
    return feed_s / seconds, 1e3 * image_s / images, size


def main() -> None:
    """Print the best of N runs."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--seconds', type=float, default=60.0)
    parser.add_argument('--repeats', type=int, default=5)
    args = parser.parse_args()
    results = [run(args.seconds) for _ in range(args.repeats)]
    feed = min(r[0] for r in results)
    image = min(r[1] for r in results)
    print(f'rolling spectrogram, 20 kHz, {args.seconds:g} s of audio, best of {args.repeats}:')
    print(f'  feeding: {1e3 * feed:.1f} ms CPU per second of audio ({100 * feed:.2f} % of one core)')
    kib = results[0][2] / 1024
    print(f'  one image: {image:.2f} ms CPU, {kib:.0f} KiB rgb8 (2 per second: {2 * kib:.0f} KiB/s)')


if __name__ == '__main__':
    main()
