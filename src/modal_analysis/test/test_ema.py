"""EMA core: FRF estimation against scipy.signal, hit rejection, LSCF modes of a simulated test, file round trips."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.signal

from modal_analysis import uff, wav
from modal_analysis.analysis import analyze
from modal_analysis.errors import EmaError
from modal_analysis.frf import FrfSettings, cut_hits, estimate, judge, windows
from modal_analysis.mac import mac_matrix
from modal_analysis.outputs import read_modes_csv, write_all
from modal_analysis.poles import StabilitySettings, identify
from modal_analysis.sim import HammerSettings, ModalSystem, hammer_test

ANGLES = np.linspace(0.0, 2.0 * np.pi, 12, endpoint=False)
ND = (2, 3, 4, 5)
FREQS = np.array([932.0, 1784.0, 2630.0, 3676.0])  # thesis Table 3.1 ND modes
DAMPING = np.array([0.002, 0.0015, 0.0012, 0.001])


def disc_like() -> ModalSystem:
    shapes = np.stack([np.cos(n * ANGLES) for n in ND], axis=1) / np.sqrt(1.9)
    return ModalSystem(FREQS, DAMPING, shapes, tuple(f'{i + 1}+Z' for i in range(ANGLES.size)), 0)


@pytest.fixture(scope='module')
def recording():
    return hammer_test(disc_like(), HammerSettings(hits=6, double_hit=1, overload=4, record_s=0.5))


def test_h1_matches_scipy_csd_welch(recording) -> None:
    s = FrfSettings(exponential_end=1.0)
    frfs = estimate(recording, s)
    fs = recording.sample_rate_hz
    hits = [h for h in cut_hits(recording, s) if judge(h, recording, s, fs) is None]
    assert len(hits) == len(frfs.hits_used) == 4
    n = hits[0].force.size
    s_ff = np.zeros(n // 2 + 1)
    s_fx = np.zeros((len(recording.points), n // 2 + 1), dtype=complex)
    for h in hits:
        fw, _, _ = windows(n, h.trigger, s, fs)
        f = h.force * fw
        kw = {'fs': fs, 'window': 'boxcar', 'nperseg': n, 'noverlap': 0, 'detrend': False}
        s_ff += scipy.signal.welch(f, **kw)[1]
        for i in range(len(recording.points)):
            s_fx[i] += scipy.signal.csd(f, h.responses[i], **kw)[1]
    h1 = s_fx / s_ff[None, :]
    band = (frfs.frequency_hz > 100) & (frfs.frequency_hz < 10000)
    err = np.abs(frfs.frf[:, band] - h1[:, band]) / np.abs(h1[:, band]).max(axis=1, keepdims=True)
    assert err.max() < 1e-6


def test_double_hit_and_overload_rejected_by_name(recording) -> None:
    frfs = estimate(recording)
    reasons = {r.hit: r.reason for r in frfs.rejected}
    assert sorted(reasons) == ['sim record 2 hit at t = 0.010 s', 'sim record 5 hit at t = 0.010 s']
    assert reasons['sim record 2 hit at t = 0.010 s'].startswith('double hit')
    assert reasons['sim record 5 hit at t = 0.010 s'].startswith('overload')


def test_modes_of_simulated_test(recording) -> None:
    frfs = estimate(recording)
    assert float(np.min(frfs.coherence[0, (frfs.frequency_hz > 500) & (frfs.frequency_hz < 4000)])) > 0.5
    res = identify(frfs, StabilitySettings(lower_hz=500, upper_hz=4500, max_order=40))
    f = np.array([m.frequency_hz for m in res.modes])
    z = np.array([m.damping_ratio for m in res.modes])
    assert f.size == FREQS.size
    np.testing.assert_allclose(f, FREQS, rtol=1e-3)
    np.testing.assert_allclose(z, DAMPING, rtol=0.1)  # exponential window's decay removed
    mac = mac_matrix(np.array([m.shape for m in res.modes]).T, disc_like().shapes)
    assert np.all(np.diag(mac) > 0.99)
    assert np.all(mac[~np.eye(4, dtype=bool)] < 0.1)
    assert all(m.complexity < 0.05 for m in res.modes)


def test_uff_wav_csv_round_trips_give_the_same_frfs(recording, tmp_path: Path) -> None:
    ref = estimate(recording, FrfSettings(record_s=0.49))
    uff.write_time(recording, tmp_path / 'disc.uff')
    from_uff = estimate(uff.read(tmp_path / 'disc.uff'), FrfSettings(record_s=0.49))
    np.testing.assert_allclose(from_uff.frf, ref.frf, rtol=1e-9, atol=1e-12)
    wav.write_audio(recording, tmp_path / 'disc.wav')
    from_wav = estimate(wav.read_audio(tmp_path / 'disc.wav'), FrfSettings(record_s=0.49))
    assert len(from_wav.rejected) == 2
    assert from_wav.rejected[1].reason.startswith('overload: force reaches the input range')
    band = (ref.frequency_hz > 500) & (ref.frequency_hz < 4000)
    rel = np.abs(from_wav.frf[:, band] - ref.frf[:, band]) / np.abs(ref.frf[:, band]).max()
    assert rel.max() < 1e-3  # the WAV holds float32 samples
    take = recording.takes[0]
    t = np.arange(take.force.size) / recording.sample_rate_hz
    head = 'time_s,force@1+Z,' + ','.join(recording.points)
    np.savetxt(
        tmp_path / 'hit.csv',
        np.column_stack([t, take.force, take.responses.T]),
        delimiter=',',
        header=head,
        comments='',
    )
    from_csv = estimate(wav.read_csv(tmp_path / 'hit.csv'))
    assert from_csv.points == recording.points and len(from_csv.hits_used) == 1
    uff.write_frfs(ref, tmp_path / 'frf.uff')
    back = uff.read(tmp_path / 'frf.uff')
    np.testing.assert_allclose(back.frf, ref.frf)


def test_analyze_writes_outputs_and_modes_csv_reads_back(recording, tmp_path: Path) -> None:
    uff.write_time(recording, tmp_path / 'disc.uff')
    a = analyze([tmp_path / 'disc.uff'], stability=StabilitySettings(lower_hz=500, upper_hz=4500, max_order=40))
    files = write_all(a, tmp_path / 'out')
    assert all(f.is_file() and f.stat().st_size > 0 for f in files)
    table = read_modes_csv(tmp_path / 'out' / 'modes.csv')
    np.testing.assert_allclose(table.frequencies_hz, FREQS, rtol=1e-3)
    assert table.points == recording.points and table.shapes.shape == (12, 4)
    report = (tmp_path / 'out' / 'report.md').read_text()
    assert 'double hit' in report and 'overload' in report


def test_bad_inputs_are_refused_with_the_file_named(tmp_path: Path) -> None:
    (tmp_path / 'x.uff').write_text('not a uff file\n')
    with pytest.raises(EmaError, match=r'x\.uff'):
        analyze([tmp_path / 'x.uff'])
    with pytest.raises(EmaError, match=r'unknown input type'):
        (tmp_path / 'x.txt').write_text('1')
        analyze([tmp_path / 'x.txt'])
    (tmp_path / 'h.csv').write_text('t,f\n0,1\n')
    with pytest.raises(EmaError, match=r'header must be time_s'):
        analyze([tmp_path / 'h.csv'])
