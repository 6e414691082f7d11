"""bench_recorder: records every configured bench topic to split rosbag2 (MCAP) bags through rosbags.

Thin node over brake_bench.recording. Subscriptions are raw (CDR bytes straight into the bag, no deserialize
round trip) with deep reliable queues; the callbacks only enqueue, one writer thread writes. Topics named
with their type are subscribed at once, the rest (prefixes, untyped names) as they appear on the graph.
/bench/status is also read to keep the run/step index (recording.yaml) that analysis splits a campaign by.
"""

from __future__ import annotations

import os
import threading
import time
from pathlib import Path
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from brake_bench.errors import BenchError
from brake_bench.recording.runlog import RunLog, write_index
from brake_bench.recording.settings import RecorderSettings
from brake_bench.recording.splitter import SplitInfo, SplitRecorder
from brake_bench.recording.topics import parse_selection
from brake_bench_msgs.msg import BenchStatus
from brake_bench_ros import Topics, run_node
from brake_bench_ros.message_types import message_class
from brake_bench_ros.parameters import declare_settings

STATUS_TOPIC = Topics.STATUS


def default_output() -> Path:
    """recordings/bench_<date>_<time> under the workspace (BRAKE_BENCH_ROOT) or the working directory."""
    root = os.environ.get('BRAKE_BENCH_ROOT')
    return (Path(root) if root else Path.cwd()) / 'recordings' / time.strftime('bench_%Y%m%d_%H%M%S')


class BenchRecorder(Node):
    """Writes configured topics to split MCAP bags; publishes its own health on /diagnostics."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('bench_recorder', **kwargs)
        s = declare_settings(self, RecorderSettings)
        self.settings = s
        self.selection = parse_selection(*s.selection())
        self.out_dir = Path(s.output).expanduser() if s.output else default_output()
        self.metadata = {
            'brake_bench.recording': self.out_dir.name,
            'brake_bench.recorder': 'bench_recorder',
            'brake_bench.started_utc': time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime()),
            'brake_bench.use_sim_time': str(self.get_parameter('use_sim_time').value).lower(),
        }
        self.runlog = RunLog()
        self._lock = threading.Lock()
        self.topics: dict[str, str] = {}
        self._last_ns = 0
        self._pending: list[tuple[str, str, bytes]] = []
        self.recorder = SplitRecorder(
            self.out_dir, split_s=s.split_s, split_bytes=s.split_bytes, metadata=self.metadata, on_split=self._on_split
        )
        self.depth = s.queue_depth
        self.create_subscription(BenchStatus, STATUS_TOPIC, self._on_status, QoSProfile(depth=100))
        self.diag_pub = self.create_publisher(DiagnosticArray, Topics.DIAGNOSTICS, QoSProfile(depth=10))
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._discover()
        self.create_timer(s.discovery_period_s, self._discover, clock=steady)
        self.create_timer(1.0, self._report, clock=steady)
        self._started = time.monotonic()
        self.get_logger().info(
            f'recording to {self.out_dir} (split every {s.split_s:g} s); topics: '
            f'{", ".join(sorted(self.topics)) or "none yet"}; '
            f'prefixes {", ".join(self.selection.prefixes) or "none"}'
        )

    # ----------------------------------------------------------------- subscriptions
    def _discover(self) -> None:
        wanted = self.selection.subscribable(self.get_topic_names_and_types())
        for topic, msgtype in sorted(wanted.items()):
            if topic in self.topics:
                continue
            try:
                cls = message_class(msgtype)
            except BenchError as exc:
                self.get_logger().error(f'not recording {topic}: {exc}')
                self.topics[topic] = msgtype  # do not retry every period
                continue
            qos = self._qos_for(topic)
            self.create_subscription(cls, topic, self._callback(topic, msgtype), qos, raw=True)
            self.topics[topic] = msgtype
            self.get_logger().info(f'recording {topic} [{msgtype}] ({qos.reliability.name.lower()})')

    def _qos_for(self, topic: str) -> QoSProfile:
        """Reliable unless a publisher offers only best effort (then best effort, which matches both).

        Durability is volatile, which matches volatile and transient-local publishers alike; a reliable
        subscription with a deep history is what keeps the recording free of drops at bench rates.
        """
        infos = self.get_publishers_info_by_topic(topic)
        best_effort = topic == '/clock' or any(
            i.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT for i in infos
        )
        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST,
            depth=self.depth,
            reliability=ReliabilityPolicy.BEST_EFFORT if best_effort else ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.VOLATILE,
        )

    def _callback(self, topic: str, msgtype: str) -> Any:
        def on_message(data: bytes) -> None:
            self._put(topic, msgtype, data)

        return on_message

    def _put(self, topic: str, msgtype: str, data: bytes) -> None:
        """Stamp with the receive time on the node clock (sim time in simulation), strictly increasing.

        With sim time, messages that arrive before the first /clock are held and stamped with the first
        clock value, so that no message carries time 0.
        """
        now = self.get_clock().now().nanoseconds
        if now == 0:
            self._pending.append((topic, msgtype, data))
            return
        for item in self._pending:
            self._last_ns = max(now, self._last_ns + 1)
            self.recorder.put(item[0], item[1], self._last_ns, item[2])
        self._pending = []
        # Strictly increasing: sim time moves in /clock steps, so many messages share one receive time, and
        # readers do not keep the order of equal timestamps; +1 ns keeps the bag's order the arrival order.
        self._last_ns = max(now, self._last_ns + 1)
        self.recorder.put(topic, msgtype, self._last_ns, data)

    def _on_status(self, msg: BenchStatus) -> None:
        with self._lock:
            self.runlog.update_from_status(msg)

    # ----------------------------------------------------------------- index and health
    def _write_index(self, complete: bool) -> None:
        with self._lock:
            steps = [*self.runlog.steps]
            splits = [*self.recorder.splits]
        write_index(
            self.out_dir,
            metadata=self.metadata,
            splits=splits,
            steps=steps,
            topics={t: ty for t, ty in self.topics.items()},
            complete=complete,
        )

    def _on_split(self, _info: SplitInfo) -> None:
        self._write_index(complete=False)

    def _report(self) -> None:
        stats = self.recorder.stats
        elapsed = max(time.monotonic() - self._started, 1e-9)
        status = DiagnosticStatus(name='bench_recorder: writer', hardware_id=str(self.out_dir))
        if self.recorder.error is not None:
            status.level, status.message = DiagnosticStatus.ERROR, f'bag writer failed: {self.recorder.error}'
        else:
            status.level = DiagnosticStatus.OK
            status.message = (
                f'{stats.written} messages, {stats.bytes_written / 1e6:.1f} MB in '
                f'{stats.splits_closed} closed splits, queue {self.recorder.queue_depth}'
            )
        status.values = [
            KeyValue(key='messages_written', value=str(stats.written)),
            KeyValue(key='bytes_written', value=str(stats.bytes_written)),
            KeyValue(key='mean_rate_mb_per_s', value=f'{stats.bytes_written / elapsed / 1e6:.3f}'),
            KeyValue(key='queue_depth', value=str(self.recorder.queue_depth)),
            KeyValue(key='peak_queue_depth', value=str(stats.peak_queue)),
            KeyValue(key='topics', value=str(len(self.topics))),
        ]
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self.diag_pub.publish(array)
        if self.recorder.error is not None:
            self.get_logger().error(status.message)

    def close(self) -> None:
        """Flush the queue, close the last split and write the final index."""
        for topic, msgtype, data in self._pending:  # no clock ever came: keep them, at time 0
            self.recorder.put(topic, msgtype, 0, data)
        self._pending = []
        splits = self.recorder.close()
        self._write_index(complete=True)
        stats = self.recorder.stats
        self.get_logger().info(
            f'recording closed: {self.out_dir}: {stats.written} messages, '
            f'{stats.bytes_written / 1e6:.1f} MB in {len(splits)} splits '
            f'(peak queue {stats.peak_queue})'
        )


def main(args: list[str] | None = None) -> None:
    """Record until SIGINT/SIGTERM, then close the bag complete."""
    raise SystemExit(run_node(BenchRecorder, args, name='bench_recorder'))


if __name__ == '__main__':
    main()
