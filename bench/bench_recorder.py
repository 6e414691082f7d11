"""Recorder throughput: MB/s the split MCAP writer sustains, against the bench's data rate; and over DDS.

1. Core: SplitRecorder (one writer thread, split bags) fed as fast as possible with SignalChunk CDR messages
   of the bench's size (50 ms chunks at 20 kHz and at 51.2 kHz).
2. Node: the bench_recorder process subscribed over DDS while this process publishes chunks as fast as it can
   for a few seconds; every chunk must be in the bag (counted), and the rate is what DDS + node sustained.
The bench's own data rate is two float32 channels (microphone, accelerometer) plus the small topics.
"""

from __future__ import annotations

import array
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from rclpy.serialization import serialize_message

from brake_bench.bag import read_messages
from brake_bench.recording.splitter import SplitRecorder
from brake_bench_msgs.msg import SignalChunk

CHUNK_TYPE = 'brake_bench_msgs/msg/SignalChunk'


def chunk(index: int, n: int, rate_hz: float) -> SignalChunk:
    """A SignalChunk of n noise samples."""
    msg = SignalChunk(channel='audio', unit='Pa', sample_rate_hz=rate_hz, first_sample_index=index, full_scale=200.0)
    msg.data = array.array('f', np.random.default_rng(index).normal(0, 1, n).astype(np.float32).tobytes())
    return msg


def bench_rate_mb_s(rate_hz: float, channels: int = 2) -> float:
    """The bench's signal data rate [MB/s]: float32 samples on each channel."""
    return rate_hz * 4 * channels / 1e6


def core(rate_hz: float, seconds: float = 3.0) -> None:
    """Feed the split writer as fast as possible for `seconds`; print MB/s written and the margin to the bench."""
    n = int(rate_hz * 0.05)
    payloads = [serialize_message(chunk(i * n, n, rate_hz)) for i in range(50)]
    with tempfile.TemporaryDirectory() as tmp:
        rec = SplitRecorder(Path(tmp) / 'rec', split_s=1.0)
        t0 = time.perf_counter()
        i = 0
        while time.perf_counter() - t0 < seconds:
            rec.put('/bench/audio', CHUNK_TYPE, i, payloads[i % 50])
            i += 1
            if rec.queue_depth > 2000:  # sustained means the writer keeps up: wait for it
                time.sleep(0.001)
        rec.close()
        wall = time.perf_counter() - t0
        mb = rec.stats.bytes_written / 1e6
        need = bench_rate_mb_s(rate_hz)
        print(
            f'core writer, {n}-sample chunks ({rate_hz / 1000:g} kHz, {len(payloads[0])} B): '
            f'{mb / wall:.1f} MB/s sustained ({rec.stats.written / wall:.0f} chunks/s, {len(rec.splits)} splits) '
            f'vs bench {need:.2f} MB/s (2 channels): {mb / wall / need:.0f}x margin'
        )


def node(
    rate_hz: float = 20000.0, seconds: float = 3.0, paces: tuple[float, ...] = (100.0, 400.0, 1000.0, 2000.0, 4000.0)
) -> None:
    """Publish chunks over DDS to a bench_recorder process at increasing paces; print what arrived, and MB/s."""
    import rclpy
    from rclpy.node import Node
    from rclpy.qos import QoSProfile

    n = int(rate_hz * 0.05)
    need_chunks = 2 * rate_hz / n  # the bench: two channels of 50 ms chunks
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / 'rec'
        env = dict(os.environ, ROS_DOMAIN_ID=str(150 + os.getpid() % 80), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
        proc = subprocess.Popen(
            [
                sys.executable,
                '-m',
                'brake_bench.nodes.recorder',
                '--ros-args',
                '-r',
                '__node:=bench_recorder',
                '-p',
                f'output:={out}',
                '-p',
                'split_s:=2.0',
                '-p',
                f'topics:=[/bench/audio={CHUNK_TYPE}]',
            ],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        rclpy.init(domain_id=int(env['ROS_DOMAIN_ID']))
        sent: dict[int, int] = {}
        walls: dict[int, float] = {}
        try:
            pub_node = Node('bench_recorder_load')
            pub = pub_node.create_publisher(SignalChunk, '/bench/audio', QoSProfile(depth=1000))
            deadline = time.monotonic() + 30
            while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
                time.sleep(0.05)
            time.sleep(0.5)
            msgs = [chunk(i * n, n, rate_hz) for i in range(50)]
            size = len(serialize_message(msgs[0]))
            for k, pace in enumerate(paces):
                base = (k + 1) * 10**9
                t0 = time.perf_counter()
                count = 0
                while (now := time.perf_counter() - t0) < seconds:
                    if count < now * pace:
                        m = msgs[count % 50]
                        m.first_sample_index = base + count * n
                        pub.publish(m)
                        count += 1
                    else:
                        time.sleep(0.0005)
                sent[k], walls[k] = count, time.perf_counter() - t0
                time.sleep(1.0)
            time.sleep(2.0)
        finally:
            proc.send_signal(signal.SIGINT)
            proc.wait(timeout=30)
            rclpy.try_shutdown()
        got = np.array([m.msg.first_sample_index for m in read_messages(out, ['/bench/audio'])], dtype=np.int64)
        for k, pace in enumerate(paces):
            phase = got[(got >= (k + 1) * 10**9) & (got < (k + 2) * 10**9)]
            lost = sent[k] - phase.size
            mb_s = phase.size * size / walls[k] / 1e6
            print(
                f'recorder node over DDS at {pace:5.0f} chunks/s ({pace / need_chunks:4.0f}x the bench): '
                f'sent {sent[k]}, recorded {phase.size}, lost {lost}: {mb_s:5.1f} MB/s'
            )


def main() -> None:
    """Run both measurements."""
    print(
        f'bench data rate: 2 channels x 20 kHz x float32 = {bench_rate_mb_s(20000):.2f} MB/s; '
        f'at 51.2 kHz {bench_rate_mb_s(51200):.2f} MB/s (plus < 0.05 MB/s of peaks, status, diagnostics)'
    )
    core(20000.0)
    core(51200.0)
    node(20000.0)


if __name__ == '__main__':
    main()
