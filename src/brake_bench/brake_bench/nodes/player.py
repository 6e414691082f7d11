"""bench_player: republishes a recording into a running graph with /clock, at real time or a chosen rate.

The detector and predictor (run with use_sim_time) then process old data as if it were live. Messages go
out as the recorded CDR bytes (no deserialize round trip), paced on the steady clock by their bag time; /clock
follows bag time. Recorded detector/predictor outputs are not republished by default, so the nodes under test
produce them afresh.
"""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any

import rclpy
from rcl_interfaces.msg import ParameterDescriptor, ParameterType
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rosbags.highlevel import AnyReader
from rosgraph_msgs.msg import Clock

from brake_bench.bag import bag_paths, bench_typestore
from brake_bench.errors import BenchError
from brake_bench.nodes.recorder import message_class

DEFAULT_EXCLUDE = [
    '/clock',
    '/bench/squeal/peaks',
    '/bench/squeal/events',
    '/bench/cea/prediction',
    '/rosout',
    '/parameter_events',
]


class BenchPlayer(Node):
    """Plays one recording (a bag or a folder of split bags) once, then reports done."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('bench_player', **kwargs)
        array = ParameterDescriptor(type=ParameterType.PARAMETER_STRING_ARRAY)
        self.bag = Path(str(self.declare_parameter('bag', '').value)).expanduser()
        self.rate = float(self.declare_parameter('rate', 1.0).value)
        topics = [t for t in self.declare_parameter('topics', [''], array).value or [] if t]
        exclude = [t for t in self.declare_parameter('exclude_topics', DEFAULT_EXCLUDE, array).value or [] if t]
        self.publish_clock = bool(self.declare_parameter('publish_clock', True).value)
        self.clock_period_s = float(self.declare_parameter('clock_period_s', 0.01).value)
        wait_topics = [t for t in self.declare_parameter('wait_for_subscribers', [''], array).value or [] if t]
        self.wait_timeout_s = float(self.declare_parameter('wait_timeout_s', 20.0).value)
        self.linger_s = float(self.declare_parameter('linger_s', 1.0).value)
        if not str(self.bag) or str(self.bag) == '.':
            msg = 'parameter bag: give the recording to play (a bag folder or a folder of split bags)'
            raise BenchError(msg)
        if not self.rate > 0.0:
            msg = f'parameter rate must be > 0 (1.0 = real time), got {self.rate!r}'
            raise BenchError(msg)
        self.paths = bag_paths(self.bag)
        self.reader = AnyReader(self.paths, default_typestore=bench_typestore())
        self.reader.open()
        self.connections = [
            c for c in self.reader.connections if (not topics or c.topic in topics) and c.topic not in exclude
        ]
        if not self.connections:
            msg = f'{self.bag}: none of its topics is selected for playback (topics={topics}, exclude={exclude})'
            raise BenchError(msg)
        qos = QoSProfile(depth=1000)
        self.pubs: dict[str, Any] = {}
        for conn in self.connections:
            if conn.topic not in self.pubs:
                self.pubs[conn.topic] = self.create_publisher(message_class(conn.msgtype), conn.topic, qos)
        self.clock_pub = self.create_publisher(Clock, '/clock', QoSProfile(depth=10)) if self.publish_clock else None
        self.wait_topics = [t for t in wait_topics if t in self.pubs]
        self.done = threading.Event()
        self.published = 0
        self.error: BaseException | None = None
        duration = (self.reader.end_time - self.reader.start_time) * 1e-9
        self.get_logger().info(
            f'playing {self.bag} ({len(self.paths)} bag(s), {duration:.1f} s, '
            f'{sum(c.msgcount for c in self.connections)} messages on {len(self.pubs)} topics) at {self.rate:g}x'
        )
        self._thread = threading.Thread(target=self._play, name='bag-player', daemon=True)
        self._thread.start()

    def _wait_for_subscribers(self) -> None:
        deadline = time.monotonic() + self.wait_timeout_s
        for topic in self.wait_topics:
            while self.pubs[topic].get_subscription_count() == 0:
                if time.monotonic() > deadline:
                    self.get_logger().warning(
                        f'no subscriber on {topic} after {self.wait_timeout_s:g} s; playing anyway'
                    )
                    return
                time.sleep(0.05)

    def _send_clock(self, stamp_ns: int) -> None:
        if self.clock_pub is not None:
            msg = Clock()
            msg.clock.sec, msg.clock.nanosec = divmod(int(stamp_ns), 1_000_000_000)
            self.clock_pub.publish(msg)

    def _play(self) -> None:
        try:
            self._wait_for_subscribers()
            start_ns = self.reader.start_time
            self._send_clock(start_ns)
            time.sleep(0.2)  # let /clock reach the nodes before the first message
            t0 = time.monotonic()
            last_clock_wall = 0.0
            for conn, stamp_ns, raw in self.reader.messages(connections=self.connections):
                target = t0 + (stamp_ns - start_ns) * 1e-9 / self.rate
                while True:
                    now = time.monotonic()
                    if now - last_clock_wall >= self.clock_period_s:
                        bag_now = start_ns + int((now - t0) * self.rate * 1e9)
                        self._send_clock(min(bag_now, stamp_ns))
                        last_clock_wall = now
                    if now >= target:
                        break
                    time.sleep(min(target - now, self.clock_period_s))
                self.pubs[conn.topic].publish(bytes(raw))
                self.published += 1
            self._send_clock(self.reader.end_time)
            time.sleep(self.linger_s)  # reliable delivery of the last messages
            self.get_logger().info(f'playback done: {self.published} messages')
        except BaseException as exc:
            self.error = exc
            self.get_logger().error(f'playback failed: {exc}')
        finally:
            self.done.set()

    def close(self) -> None:
        """Close the bag reader."""
        self.reader.close()


def main(args: list[str] | None = None) -> None:
    """Play the recording once and exit (0 when all was published)."""
    rclpy.init(args=args)
    node = None
    code = 0
    try:
        node = BenchPlayer()
        while rclpy.ok() and not node.done.is_set():
            rclpy.spin_once(node, timeout_sec=0.1)
        code = 1 if node.error is not None else 0
    except (KeyboardInterrupt, ExternalShutdownException):
        code = 130
    except BenchError as exc:
        print(f'bench_player: {exc}', flush=True)
        code = 2
    finally:
        if node is not None:
            node.close()
            node.destroy_node()
        rclpy.try_shutdown()
    raise SystemExit(code)


if __name__ == '__main__':
    main()
