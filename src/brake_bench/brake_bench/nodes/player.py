"""bench_player: republishes a recording into a running graph with /clock, at real time or a chosen rate.

The detector and predictor (run with use_sim_time) then process old data as if it were live. Messages go
out as the recorded CDR bytes (no deserialize round trip), paced on the steady clock by their bag time; /clock
follows bag time. Recorded detector/predictor outputs are not republished by default, so the nodes under test
produce them afresh. The recording is read split by split: every damaged split or chunk is one warning line,
the intact rest is played, and the last line says how much was skipped.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from rclpy.node import Node
from rclpy.qos import QoSProfile
from rosgraph_msgs.msg import Clock

from brake_bench.bag import Damage, RecordingReader
from brake_bench.errors import BenchError, BenchFailedError
from brake_bench.recording.settings import PLAYER_EXCLUDE, PlayerSettings
from brake_bench_ros import run_node
from brake_bench_ros.message_types import message_class
from brake_bench_ros.parameters import declare_settings

DEFAULT_EXCLUDE = list(PLAYER_EXCLUDE)


class BenchPlayer(Node):
    """Plays one recording (a bag or a folder of split bags) once, then reports done."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('bench_player', **kwargs)
        settings = declare_settings(self, PlayerSettings)
        self.settings = settings
        self.bag = Path(settings.bag).expanduser()
        self.rate = settings.rate
        topics = settings.played_topics()
        exclude = settings.excluded_topics()
        self.publish_clock = settings.publish_clock
        self.clock_period_s = settings.clock_period_s
        wait_topics = settings.waited_topics()
        self.wait_timeout_s = settings.wait_timeout_s
        self.linger_s = settings.linger_s
        self.reader = RecordingReader(self.bag, on_damage=self._warn_damage)
        selected = {t: m for t, m in self.reader.topics.items() if (not topics or t in topics) and t not in exclude}
        qos = QoSProfile(depth=1000)
        self.pubs: dict[str, Any] = {}
        for topic, msgtype in sorted(selected.items()):
            try:
                self.pubs[topic] = self.create_publisher(message_class(msgtype), topic, qos)
            except BenchError as exc:
                self._warn_damage(Damage(topic, f'not played: {exc}', lost=False))
        if not self.pubs:
            msg = f'{self.bag}: none of its topics is selected for playback (topics={topics}, exclude={exclude})'
            raise BenchError(msg)
        self.clock_pub = self.create_publisher(Clock, '/clock', QoSProfile(depth=10)) if self.publish_clock else None
        self.wait_topics = [t for t in wait_topics if t in self.pubs]
        self.done = threading.Event()
        self.published = 0
        self.error: BaseException | None = None
        self.duration_s = (self.reader.end_ns - self.reader.start_ns) * 1e-9
        self.get_logger().info(
            f'playing {self.bag} ({len(self.reader.splits)} readable split(s), {self.duration_s:.1f} s, '
            f'{len(self.pubs)} topics) at {self.rate:g}x'
        )
        self.create_timer(0.1, self._check_failed)
        self._thread = threading.Thread(target=self._play, name='bag-player', daemon=True)
        self._thread.start()

    def _warn_damage(self, damage: Damage) -> None:
        self.get_logger().warning(f'{self.bag.name}/{damage.line()}')

    def _check_failed(self) -> None:
        """In the executor: a failed playback ends the node through run_node (exit 1, one line)."""
        if self.done.is_set() and self.error is not None:
            msg = f'{self.bag}: playback failed after {self.published} messages: {self.error}'
            raise BenchFailedError(msg)

    def skipped(self) -> str:
        """How much of the recording was not played, for the last line."""
        r = self.reader
        lost = [d for d in r.damage if d.lost]
        if not lost:
            return 'nothing skipped'
        return (
            f'skipped {len(lost)} damaged part(s): {r.chunks_dropped} chunk(s), {r.messages_lost} message(s) known '
            f'lost, {r.gap_s:.1f} s of bench time'
        )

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
            start_ns = self.reader.start_ns
            self._send_clock(start_ns)
            time.sleep(0.2)  # let /clock reach the nodes before the first message
            t0 = time.monotonic()
            last_clock_wall = 0.0
            for message in self.reader.messages(self.pubs):
                stamp_ns = message.timestamp_ns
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
                self.pubs[message.topic].publish(message.data)
                self.published += 1
            self._send_clock(self.reader.end_ns)
            time.sleep(self.linger_s)  # reliable delivery of the last messages
            self.get_logger().info(f'playback done: {self.published} messages played, {self.skipped()}')
        except BaseException as exc:
            self.error = exc
            self.get_logger().error(f'playback failed: {exc}')
        finally:
            self.done.set()


def main(args: list[str] | None = None) -> None:
    """Play the recording once and exit: 0 when it was played, 2 for a bad recording or parameter, 1 on failure."""

    def played(nodes: Sequence[Node]) -> bool:
        return all(n.done.is_set() and n.error is None for n in nodes if isinstance(n, BenchPlayer))

    raise SystemExit(run_node(BenchPlayer, args, name='bench_player', until=played))


if __name__ == '__main__':
    main()
