"""Measurements of docs/results/2026-12-17-reports.md: calibrate-mic recovery and export --wav re-analysis.

Usage: `source scripts/env.sh && python scripts/measure_reports.py OUT_DIR`.
"""

import csv
import math
import sys
from pathlib import Path

import numpy as np

from brake_bench.cli import main
from brake_bench.commands.calibrate_mic import calibrate
from brake_bench.testing.recordings import Application, write_campaign_bag
from squeal_detector.offline.audiofile import analyze_audio_file

root = Path(sys.argv[1])
root.mkdir(parents=True, exist_ok=True)
# calibration
fs = 48000.0
t = np.arange(round(5 * fs)) / fs
rng = np.random.default_rng(1)
for sens in (0.04731, 0.050, 0.0123):
    v = (
        sens * math.sqrt(2) * 20e-6 * 10 ** (94 / 20) * np.sin(2 * np.pi * 1000 * t)
        + 2e-3 * np.sin(2 * np.pi * 50 * t)
        + 2e-5 * rng.standard_normal(t.size)
    )
    v = np.round(v * 2**23) / 2**23  # 24-bit
    c = calibrate(v, fs, 94.0, 1000.0)
    print(
        f'calibration: true {sens * 1000:.2f} mV/Pa -> {c.sensitivity_mv_per_pa:.4f} mV/Pa '
        f'({20 * math.log10(c.sensitivity_v_per_pa / sens):+.4f} dB), spread {c.level_spread_db:.3f} dB'
    )
# export
apps = [
    Application(0.0, 4.0, 3.8, 45.0, [(3400.0, 85.0, 0.9, 3.8)]),
    Application(4.0, 7.0, 2.0, 80.0),
    Application(7.0, 11.0, 4.2, 80.0, [(2450.0, 80.0, 7.7, 10.2), (5130.0, 76.0, 8.1, 9.6)]),
]
bag = root / 'bag'
write_campaign_bag(bag, apps, first_sample_index=12345)
main(['analyze', str(bag), '--out', str(root / 'a'), '--quiet', '--no-plots'])
orig = list(csv.DictReader((root / 'a' / 'events.csv').open()))
for flac in (False, True):
    out = root / ('flac' if flac else 'wav')
    main(['export', str(bag), '--wav', '--out', str(out)] + (['--flac'] if flac else []))
    df, dl = 0.0, 0.0
    for r in csv.DictReader((out / 'export.csv').open()):
        if r['kind'] != 'event':
            continue
        found = analyze_audio_file(out / r['file'], channels=('audio',)).sound_events
        o = next(o for o in orig if abs(float(o['frequency_hz']) - float(r['frequency_hz'])) < 1)
        e = next(x for x in found if abs(x.frequency_hz - float(o['frequency_hz'])) < 1)
        # compare with the unrounded re-analysis of the bag via export.csv values (2 decimals)
        df = max(df, abs(e.frequency_hz / float(r['frequency_hz']) - 1))
        dl = max(dl, abs(e.peak_spl_dba - float(r['peak_spl_dba'])))
    print(
        f'export {"FLAC" if flac else "WAV"}: max frequency deviation {100 * df:.5f} %, max level deviation {dl:.3f} dB'
    )
