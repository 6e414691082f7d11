"""Benchmark of the squeal detector: accuracy on known tones, offline speed, and the live node's latency and CPU.

Offline: one 20 kHz channel (a 60 s float WAV with squeals in noise) analysed by the same path as
`brake-bench analyze` (file reading included), as a multiple of real time and as a ratio to a bare
`scipy.signal.ShortTimeFFT.stft` of the same signal in the same run (best of N, one thread).
Live: the detector node as a real process over DDS, fed one 20 kHz channel in real time by this process;
latency from the publication of the chunk that completes a frame (its last sample is stamped 'now') to the
arrival of that frame's SpectrumPeaks, and the node's CPU share over the run. Not a test: prints numbers.

Usage: python bench/bench_detector.py [--seconds 60] [--live-seconds 20] [--repeats 5] [--no-live]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

for _var in ('OMP_NUM_THREADS', 'OPENBLAS_NUM_THREADS', 'MKL_NUM_THREADS'):
    os.environ.setdefault(_var, '1')  # one core

import numpy as np  # noqa: E402 - after the thread limits

ROOT = Path(__file__).resolve().parents[1]
FS = 20000.0


def accuracy(trials: int = 200, seed: int = 7) -> dict[str, float]:
    """Worst frequency and SPL errors, and onset/offset errors, over random tones in broadband noise."""
    from squeal_detector.detector import detect_samples
    from squeal_detector.settings import DetectorSettings
    from squeal_detector.stft import StftPlan
    from squeal_detector.synthetic import Tone, synthesize

    rng = np.random.default_rng(seed)
    hop = StftPlan.build(DetectorSettings(), FS).hop_s
    f_err, l_err, on_err, off_err = [], [], [], []
    missed = 0
    for k in range(trials):
        f0 = float(rng.uniform(1300.0, 9500.0))
        spl = float(rng.uniform(72.0, 100.0))
        noise = float(rng.uniform(40.0, min(60.0, spl - 10.0)))
        start = float(rng.uniform(0.3, 0.8))
        end = start + float(rng.uniform(0.5, 1.5))
        x = synthesize(2.6, FS, [Tone(f0, spl, start, end)], noise_spl_db=noise, seed=k)
        events = detect_samples(x, FS).events
        if len(events) != 1:
            missed += 1
            continue
        e = events[0]
        f_err.append(abs(e.frequency_hz - f0) / f0)
        l_err.append(abs(e.peak_spl_db - spl))
        on_err.append(abs(e.start_s - start) / hop)
        off_err.append(abs(e.end_s - end) / hop)
    return {
        'trials': trials,
        'not_exactly_one_event': missed,
        'max_freq_error_pct': 100 * max(f_err),
        'median_freq_error_pct': 100 * statistics.median(f_err),
        'max_spl_error_db': max(l_err),
        'median_spl_error_db': statistics.median(l_err),
        'max_onset_error_hops': max(on_err),
        'max_offset_error_hops': max(off_err),
    }


def peak_accuracy(trials: int = 100, seed: int = 11) -> dict[str, float]:
    """Worst frequency and SPL errors of the per-frame peaks of tones of 60-100 dB in broadband noise."""
    from squeal_detector.levels import SOUND_REFERENCE
    from squeal_detector.peaks import PeakFinder
    from squeal_detector.settings import DetectorSettings
    from squeal_detector.stft import StftPlan
    from squeal_detector.synthetic import Tone, synthesize

    rng = np.random.default_rng(seed)
    s = DetectorSettings()
    plan = StftPlan.build(s, FS)
    finder = PeakFinder(plan, s, SOUND_REFERENCE)
    f_err, l_err, frames = [], [], 0
    for k in range(trials):
        f0 = float(rng.uniform(1300.0, 9500.0))
        spl = float(rng.uniform(60.0, 100.0))
        noise = float(rng.uniform(40.0, min(60.0, spl - 5.0)))
        x = synthesize(1.0, FS, [Tone(f0, spl)], noise_spl_db=noise, seed=k)
        table = finder.find(plan.power(x))
        top = table.frame_slices(plan.n_frames(len(x)))[:-1]
        frames += len(top)
        f_err.append(float(np.max(np.abs(table.frequency_hz[top] - f0) / f0)))
        l_err.append(float(np.max(np.abs(table.level_db[top] - spl))))
    return {'trials': trials, 'frames': frames, 'max_freq_error_pct': 100 * max(f_err), 'max_spl_error_db': max(l_err)}


def _signal(seconds: float) -> np.ndarray:
    from squeal_detector.synthetic import Tone, synthesize

    tones = []
    for t in np.arange(2.0, seconds - 5.0, 10.0):
        tones += [
            Tone(3400.0, 85.0, t, t + 4.0),
            Tone(6800.0, 74.0, t, t + 4.0),
            Tone(3600.0, 80.0, t + 5.0, t + 8.0, drift_to_hz=3400.0),
        ]
    return synthesize(seconds, FS, tones, noise_spl_db=50.0)


def offline(seconds: float, repeats: int) -> dict[str, float]:
    """Offline analysis speed of one 20 kHz channel (file reading included) vs a bare ShortTimeFFT."""
    from scipy.signal import ShortTimeFFT, get_window

    from squeal_detector.detector import Chunk, Detector
    from squeal_detector.offline.audiofile import analyze_audio_file, write_audio_file
    from squeal_detector.settings import DetectorSettings

    x = _signal(seconds)
    s = DetectorSettings()
    n = round(s.window_length_s * FS)
    hop = round(n * (1 - s.overlap))
    bare = ShortTimeFFT(get_window(s.window, n), hop, FS, fft_mode='onesided2X', scale_to='psd')
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / 'one_channel.wav'
        write_audio_file(path, x, FS)
        t_bare, t_full, t_core = [], [], []
        cpu_bare, cpu_full, cpu_core = [], [], []
        events = 0
        import soundfile

        def timed(fn: object, wall: list[float], cpu: list[float]) -> object:
            t0, c0 = time.perf_counter(), time.process_time()
            out = fn()
            wall.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
            return out

        def core() -> None:
            data, _ = soundfile.read(str(path), dtype='float64')
            det = Detector(s, ongoing_period_s=float('inf'))
            det.feed(Chunk('audio', 'Pa', FS, 0, 0.0, data))
            det.finish()

        for _ in range(repeats):
            timed(lambda: bare.stft(x), t_bare, cpu_bare)
            a = timed(lambda: analyze_audio_file(path), t_full, cpu_full)
            events = len(a.sound_events)
            timed(core, t_core, cpu_core)
    b, f, c = min(t_bare), min(t_full), min(t_core)
    cb, cf, cc = min(cpu_bare), min(cpu_full), min(cpu_core)
    return {
        'cpu_analysis_x_real_time': seconds / cf,
        'cpu_detector_x_real_time': seconds / cc,
        'cpu_bare_x_real_time': seconds / cb,
        'cpu_analysis_over_bare': cf / cb,
        'cpu_detector_over_bare': cc / cb,
        'signal_s': seconds,
        'events': events,
        'bare_shorttimefft_s': b,
        'analysis_s': f,
        'detector_s': c,
        'analysis_x_real_time': seconds / f,
        'detector_x_real_time': seconds / c,
        'bare_x_real_time': seconds / b,
        'analysis_over_bare': f / b,
        'detector_over_bare': c / b,
    }


def _cpu_s(pid: int) -> float:
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def live(seconds: float, chunk_s: float = 0.05) -> dict[str, float]:
    """Latency chunk -> peaks and CPU share of the detector node fed one 20 kHz channel in real time."""
    from brake_bench_ros.testing import claim_domain_id

    os.environ['ROS_DOMAIN_ID'] = str(claim_domain_id())
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    import array
    import subprocess

    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node

    from brake_bench_msgs.msg import SignalChunk, SpectrumPeaks
    from brake_bench_ros import QOS_EVENTS, QOS_SIGNAL, Topics
    from squeal_detector.nodes.detector import from_time, to_time

    proc = subprocess.Popen(
        [sys.executable, '-m', 'squeal_detector.nodes.detector', '--ros-args', '-r', '__node:=squeal_detector'],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    rclpy.init()
    node = Node('bench_detector_probe')
    pub = node.create_publisher(SignalChunk, Topics.AUDIO, QOS_SIGNAL)
    received: list[tuple[float, float]] = []  # (arrival wall time, frame centre stamp)
    node.create_subscription(
        SpectrumPeaks, Topics.PEAKS, lambda m: received.append((time.time(), from_time(m.header.stamp))), QOS_EVENTS
    )
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    spin = threading.Thread(target=ex.spin, daemon=True)
    spin.start()
    deadline = time.monotonic() + 30.0
    while node.count_subscribers(Topics.AUDIO) == 0 or node.count_publishers(Topics.PEAKS) == 0:
        if time.monotonic() > deadline:
            raise RuntimeError('detector node did not come up within 30 s')
        time.sleep(0.05)
    time.sleep(1.0)
    x = _signal(max(seconds, 10.0)).astype(np.float32)
    n = round(chunk_s * FS)
    published: dict[int, float] = {}  # chunk index -> wall time of publication
    t_start = time.time()
    # Stream time: sample i is at t_start + i / FS, so a chunk's last sample is 'now' when it is published.
    cpu0, wall0 = _cpu_s(proc.pid), time.monotonic()
    total = int(seconds * FS) // n
    for k in range(total):
        i = k * n
        due = t_start + (i + n) / FS
        delay = due - time.time()
        if delay > 0:
            time.sleep(delay)
        msg = SignalChunk(channel='audio', unit='Pa', sample_rate_hz=FS, first_sample_index=i, full_scale=0.0)
        msg.header.stamp = to_time(t_start + i / FS)
        msg.data = array.array('f', x[i % (len(x) - n) : i % (len(x) - n) + n].tobytes())
        published[k] = time.time()
        pub.publish(msg)
    time.sleep(1.0)
    cpu1, wall1 = _cpu_s(proc.pid), time.monotonic()
    window = 0.1
    lat = []
    for arrival, centre in received:
        end_index = round((centre - t_start) * FS + window * FS / 2)  # one past the frame's last sample
        k = (end_index - 1) // n
        if k in published:
            lat.append(arrival - published[k])
    proc.terminate()
    proc.wait(10)
    ex.shutdown(timeout_sec=2.0)
    spin.join(timeout=5.0)
    node.destroy_node()
    rclpy.try_shutdown()
    lat_ms = np.asarray(lat) * 1000.0
    return {
        'seconds': seconds,
        'chunks': total,
        'peaks_messages': len(received),
        'latency_median_ms': float(np.median(lat_ms)),
        'latency_p95_ms': float(np.percentile(lat_ms, 95)),
        'latency_max_ms': float(np.max(lat_ms)),
        'node_cpu_share_pct': 100 * (cpu1 - cpu0) / (wall1 - wall0),
    }


def main(argv: list[str] | None = None) -> int:
    """Run the benchmarks and print their numbers."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--seconds', type=float, default=60.0, help='offline signal length [s]')
    parser.add_argument('--live-seconds', type=float, default=20.0, help='live run length [s]')
    parser.add_argument('--repeats', type=int, default=5)
    parser.add_argument('--trials', type=int, default=200, help='accuracy trials')
    parser.add_argument('--no-live', action='store_true')
    args = parser.parse_args(argv)
    print('## Squeal detector')
    print(f'load average at start: {os.getloadavg()[0]:.1f} (2-core machine shared with others: best of N is reported)')
    acc = accuracy(args.trials)
    print(
        f'accuracy over {acc["trials"]} random tones (1.3-9.5 kHz, 72-100 dB, in 40-60 dB noise): '
        f'frequency error max {acc["max_freq_error_pct"]:.4f} % (median {acc["median_freq_error_pct"]:.5f} %), '
        f'SPL error max {acc["max_spl_error_db"]:.3f} dB (median {acc["median_spl_error_db"]:.3f} dB), '
        f'onset error max {acc["max_onset_error_hops"]:.2f} hop, offset error max '
        f'{acc["max_offset_error_hops"]:.2f} hop; {acc["not_exactly_one_event"]} trials without exactly one event'
    )
    pk = peak_accuracy()
    print(
        f'peaks of {pk["trials"]} random tones (1.3-9.5 kHz, 60-100 dB, in 40-60 dB broadband noise, at least 5 dB '
        f'under the tone), every frame ({pk["frames"]}): frequency error max {pk["max_freq_error_pct"]:.4f} %, '
        f'SPL error max {pk["max_spl_error_db"]:.3f} dB'
    )
    off = offline(args.seconds, args.repeats)
    print(
        f'offline, one 20 kHz channel, {off["signal_s"]:.0f} s float WAV ({off["events"]} events), best of '
        f'{args.repeats}: analysis (file read, STFT, peaks, events, spectrogram) {off["analysis_s"] * 1000:.0f} ms '
        f'= {off["analysis_x_real_time"]:.0f}x real time; detector alone (read + detect) '
        f'{off["detector_s"] * 1000:.0f} ms = {off["detector_x_real_time"]:.0f}x; bare ShortTimeFFT.stft '
        f'{off["bare_shorttimefft_s"] * 1000:.0f} ms = {off["bare_x_real_time"]:.0f}x; '
        f'analysis / bare STFT = {off["analysis_over_bare"]:.2f}, detector / bare STFT = '
        f'{off["detector_over_bare"]:.2f}'
    )
    print(
        f'  the same in CPU time of this process (less sensitive to other processes on the machine): analysis '
        f'{off["cpu_analysis_x_real_time"]:.0f}x, detector {off["cpu_detector_x_real_time"]:.0f}x, bare STFT '
        f'{off["cpu_bare_x_real_time"]:.0f}x real time; analysis / bare = {off["cpu_analysis_over_bare"]:.2f}, '
        f'detector / bare = {off["cpu_detector_over_bare"]:.2f}'
    )
    if not args.no_live:
        lv = live(args.live_seconds)
        print(
            f'live node, one 20 kHz channel in 50 ms chunks for {lv["seconds"]:.0f} s over DDS: latency chunk -> '
            f'peaks median {lv["latency_median_ms"]:.1f} ms, p95 {lv["latency_p95_ms"]:.1f} ms, max '
            f'{lv["latency_max_ms"]:.1f} ms ({lv["peaks_messages"]} frames); node CPU '
            f'{lv["node_cpu_share_pct"]:.1f} % of one core'
        )
    return 0


if __name__ == '__main__':
    sys.exit(main())
