"""Benchmark of the drivers on the simulated bench: two 51.2 kHz channels + CAN for 10 simulated minutes over DDS.

Starts `bench_drivers` (plant + CAN driver + DAQ driver in one process) as a real process, drives brake
applications through /bench/set_setpoints, receives every chunk in this process, and reports dropped chunks
(subscriber gaps, the DAQ driver's own count, plant-to-driver queue overflow) and the CPU each thread of the
drivers' process used. Also times the pure plant (rendering and event level). Not a test: prints numbers.

Usage: python bench/bench_drivers.py [--sim-minutes 10] [--rate 51200] [--rtf 2] [--quick]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import threading
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def thread_cpu_s(pid: int) -> dict[str, float]:
    """CPU seconds (user + system) per OS thread name of a process, from /proc."""
    tick = os.sysconf('SC_CLK_TCK')
    out: dict[str, float] = defaultdict(float)
    for task in Path(f'/proc/{pid}/task').iterdir():
        try:
            stat = (task / 'stat').read_text()
        except OSError:
            continue
        name = stat[stat.index('(') + 1 : stat.rindex(')')]
        fields = stat[stat.rindex(')') + 2 :].split()
        out[name] += (int(fields[11]) + int(fields[12])) / tick
    return dict(out)


def group(name: str) -> str:
    """The part of the drivers' process a thread belongs to."""
    if name == 'plant':
        return 'simulated plant (synthesis, CAN peer, /clock)'
    if name == 'daq-reader':
        return 'DAQ driver (calibration, checks, publishing chunks)'
    if name == 'can-rx':
        return 'CAN driver (frame decoding)'
    if name.startswith('python'):
        return 'executor + main (CAN driver timers/services, diagnostics)'
    return 'DDS middleware threads'


def bench_plant(rate: float) -> None:
    """Speed of the pure plant at one DAQ rate: rendering and event level, in x real time."""
    from brake_bench_drivers.plant import PlantConfig, SimulatedBench, run_application
    from brake_bench_drivers.plant.truth import load_truth

    truth = load_truth()  # the default truth (config/sim/truth.yaml): the CEA engine with effects
    bench = SimulatedBench(PlantConfig().with_sample_rate(rate), seed=0, truth=truth)
    t0 = time.perf_counter()
    r = run_application(bench, 3.9, 50.0, hold_s=10.0, render=True)
    wall = time.perf_counter() - t0
    sim = r.end_s - 0.0
    print(
        f'plant render {rate / 1000:.1f} kHz x 2 ch: {sim:.1f} s simulated in {wall:.2f} s '
        f'= {sim / wall:.0f}x real time'
    )
    bench = SimulatedBench(PlantConfig().with_sample_rate(rate), seed=0, truth=truth)
    t0 = time.perf_counter()
    n = 0
    for p in (3.0, 3.5, 3.9, 4.3, 5.0):
        for v in (90.0, 70.0, 50.0, 40.0):
            run_application(bench, p, v, hold_s=5.0)
            n += 1
    wall = time.perf_counter() - t0
    print(
        f'plant event level: {n} applications of 5 s hold in {wall:.2f} s = {wall / n * 1000:.0f} ms each '
        f'({bench.time_s / wall:.0f}x real time)'
    )


def bench_dds(sim_minutes: float, rate: float, rtf: float, clock_period_s: float = 0.02) -> None:
    """Stream both channels and CAN through DDS for sim_minutes of simulated time."""
    from brake_bench_ros.testing import NodeLauncher, claim_domain_id, write_params_file

    os.environ['ROS_DOMAIN_ID'] = str(claim_domain_id())
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import MultiThreadedExecutor
    from rclpy.node import Node

    from brake_bench_msgs.msg import OperatingPoint, SignalChunk
    from brake_bench_msgs.srv import SetSetpoints
    from brake_bench_ros import QOS_EVENTS, QOS_SIGNAL

    work = Path(tempfile.mkdtemp(prefix='bench_drivers_'))
    params = write_params_file(
        work / 'params.yaml',
        {
            'bench_drivers': {
                'seed': 0,
                'real_time_factor': rtf,
                'publish_clock': True,
                'clock_period_s': clock_period_s,
            },
            'can_driver': {'backend': 'sim'},
            'daq_driver': {'backend': 'sim', 'sample_rate_hz': rate, 'chunk_duration_s': 0.05},
        },
    )
    launcher = NodeLauncher(work)
    rclpy.init()
    node = Node('bench_drivers_benchmark')
    stats: dict[str, dict[str, float]] = {
        c: {'n': 0, 'gaps': 0, 'lost': 0, 'next': -1, 'first_t': -1.0, 'last_t': 0.0} for c in ('audio', 'vibration')
    }
    lock = threading.Lock()

    def on_chunk(msg: SignalChunk) -> None:
        s = stats[msg.channel]
        t = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        with lock:
            if s['next'] >= 0 and msg.first_sample_index != s['next']:
                s['gaps'] += 1
                s.setdefault('where', []).append(round(t - s['first_t'], 2))  # type: ignore[attr-defined]
                s['lost'] += (msg.first_sample_index - s['next']) / len(msg.data)
            s['next'] = msg.first_sample_index + len(msg.data)
            s['n'] += 1
            s['first_t'] = t if s['first_t'] < 0 else s['first_t']
            s['last_t'] = t

    ops = {'n': 0, 'stale': 0}

    def on_op(msg: OperatingPoint) -> None:
        ops['n'] += 1
        ops['stale'] += int(msg.stale)

    diag: dict[str, dict[str, str]] = {}

    def on_diag(msg: DiagnosticArray) -> None:
        for st in msg.status:
            diag[st.name] = {kv.key: kv.value for kv in st.values} | {'_message': st.message}

    node.create_subscription(SignalChunk, '/bench/audio', on_chunk, QOS_SIGNAL)
    node.create_subscription(SignalChunk, '/bench/vibration', on_chunk, QOS_SIGNAL)
    node.create_subscription(OperatingPoint, '/bench/operating_point', on_op, QOS_EVENTS)
    node.create_subscription(DiagnosticArray, '/diagnostics', on_diag, QOS_EVENTS)
    client = node.create_client(SetSetpoints, '/bench/set_setpoints')
    executor = MultiThreadedExecutor(num_threads=2)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    proc = launcher.start('brake_bench_drivers.nodes.bench_drivers', 'bench_drivers', params_file=params)
    try:
        if not client.wait_for_service(timeout_sec=60.0):
            raise SystemExit('bench_drivers did not come up: ' + proc.log_text())
        cpu0 = thread_cpu_s(proc.popen.pid)
        wall0 = time.monotonic()
        sim_s = sim_minutes * 60.0
        # a campaign of applications: 10 s hold, 5 s release, cycling pressures and speeds
        steps = [(p, v) for v in (90.0, 70.0, 50.0, 40.0) for p in (3.0, 3.5, 3.9, 4.3, 5.0)]
        k = 0
        while True:
            with lock:
                sim_now = max(stats['audio']['last_t'] - stats['audio']['first_t'], 0.0)
            if sim_now >= sim_s:
                break
            phase = sim_now % 15.0
            p, v = steps[(int(sim_now // 15.0)) % len(steps)]
            client.call_async(SetSetpoints.Request(pressure_bar=p if phase < 10.0 else 0.0, speed_rpm=v))
            k += 1
            time.sleep(0.5)
            if time.monotonic() - wall0 > 3 * sim_s / max(rtf, 0.1) + 120:
                print('warning: benchmark slower than expected, stopping early')
                break
        wall = time.monotonic() - wall0
        cpu1 = thread_cpu_s(proc.popen.pid)
        time.sleep(1.5)  # let the last diagnostics arrive
    finally:
        launcher.close()
        executor.shutdown(timeout_sec=2.0)
        spinner.join(timeout=2.0)
        node.destroy_node()
        rclpy.try_shutdown()
    sim_done = stats['audio']['last_t'] - stats['audio']['first_t']
    print(
        f'DDS: {sim_done / 60:.2f} min simulated in {wall:.1f} s wall (real-time factor {sim_done / wall:.2f}, '
        f'requested {rtf:g}); 2 channels at {rate:g} Hz, chunks of 0.05 s ({round(rate * 0.05)} samples)'
    )
    expected = sim_done / 0.05 + 1
    for ch, s in stats.items():
        print(
            f'  {ch}: {int(s["n"])} chunks received of {expected:.0f} expected, {int(s["gaps"])} gaps, '
            f'{s["lost"]:.0f} chunks lost at the subscriber'
            + (f' (gaps at simulated s {s["where"][:10]})' if s.get('where') else '')
        )
        d = diag.get(f'daq_driver: {ch}', {})
        print(
            f'  {ch}: DAQ driver counted dropped_total={d.get("dropped_total", "?")}, '
            f'rate {d.get("rate_chunks_per_s", "?")} chunks/s (sim time), last state: {d.get("_message", "?")}'
        )
    for q in ('pressure', 'speed', 'temperature'):
        d = diag.get(f'can_driver: {q}', {})
        print(
            f'  CAN {q}: {d.get("received_frames", "?")} frames, rate {d.get("rate_frames_per_s", "?")}/s '
            f'(sim time), dropped_total={d.get("dropped_total", "?")}'
        )
    print(
        f'  operating points received: {ops["n"]} ({ops["n"] / max(sim_done, 1e-9):.1f} per simulated s), '
        f'{ops["stale"]} flagged stale (default staleness limits: 10 frame cycles)'
    )
    plant = diag.get('bench_drivers: plant (ground truth)', {})
    print(
        f'  plant -> DAQ driver queue overflows (chunks dropped before the driver): '
        f'{plant.get("daq_queue_overflows", "?")}'
    )
    groups: dict[str, float] = defaultdict(float)
    for name, t in cpu1.items():
        groups[group(name)] += t - cpu0.get(name, 0.0)
    total = sum(groups.values())
    print(
        f'CPU of the bench_drivers process over {wall:.0f} s wall: {total / wall * 100:.0f} % of one core '
        f'({total / (sim_done / 60):.1f} CPU s per simulated minute)'
    )
    for g, t in sorted(groups.items(), key=lambda kv: -kv[1]):
        print(f'  {g}: {t / wall * 100:.1f} % of one core ({t / sim_done * 100:.1f} % per simulated second)')


def main(argv: list[str]) -> int:
    """Run the plant timings and the DDS streaming benchmark."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--sim-minutes', type=float, default=10.0)
    parser.add_argument('--rate', type=float, default=51200.0)
    parser.add_argument('--rtf', type=float, default=2.0, help='real-time factor of the plant (0 = unpaced)')
    parser.add_argument('--clock-period-s', type=float, default=0.02, help='/clock period [simulated s]')
    parser.add_argument('--quick', action='store_true', help='1 simulated minute')
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    bench_plant(20000.0)
    bench_plant(args.rate)
    bench_dds(1.0 if args.quick else args.sim_minutes, args.rate, args.rtf, args.clock_period_s)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
