"""Viewing the bench from a second PC: a one-way relay of topics onto a DDS domain of their own, on one LAN address.

The bench graph stays on shared memory and loopback (brake_bench_ros.dds). This node (`bench_viewer_relay`, on the
bench's domain with the bench's profile like every node) subscribes to the listed topics as serialized bytes and
hands them through a pipe to a child process that publishes them, and nothing else, on `viewer_domain_id` over
UDP on `viewer_address` only (config/dds/bench_viewer.xml). The child has no subscription and no service, and
the pipe runs one way, so a second PC on the viewer domain sees the topics but has nothing to send commands to.
"""

from __future__ import annotations

import importlib
import ipaddress
import json
import os
import queue
import struct
import subprocess
import sys
import tempfile
import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from rclpy.node import Node

from bench_config.errors import BenchError
from bench_config.paths import config_path
from bench_config.settings import NodeSettings
from brake_bench_ros.parameters import declare_settings
from brake_bench_ros.runner import run_node
from brake_bench_ros.topics import QOS_EVENTS

DEFAULT_TOPICS = [
    '/bench/status=brake_bench_msgs/msg/BenchStatus',
    '/bench/operating_point=brake_bench_msgs/msg/OperatingPoint',
    '/bench/pressure=sensor_msgs/msg/FluidPressure',
    '/bench/disc_temperature=sensor_msgs/msg/Temperature',
    '/bench/squeal/events=brake_bench_msgs/msg/SquealEvent',
    '/diagnostics=diagnostic_msgs/msg/DiagnosticArray',
]
_FRAME = struct.Struct('>HI')  # topic index, payload length
QUEUE_DEPTH = 1000


def get_message(type_name: str) -> Any:
    """The message class of `pkg/msg/Type`."""
    pkg, _, name = type_name.split('/')
    try:
        return getattr(importlib.import_module(f'{pkg}.msg'), name)
    except (ImportError, AttributeError) as exc:
        msg = f'parameter topics: message type {type_name!r} is not installed'
        raise BenchError(msg) from exc


def parse_topics(entries: list[str]) -> list[tuple[str, str]]:
    """`/topic=pkg/msg/Type` entries as (topic, type); BenchError naming a bad one."""
    out: list[tuple[str, str]] = []
    for entry in entries:
        topic, sep, type_name = (part.strip() for part in entry.partition('='))
        if not sep or not topic.startswith('/') or type_name.count('/') != 2:
            msg = f'parameter topics: {entry!r} is not "/topic=pkg/msg/Type"'
            raise BenchError(msg)
        get_message(type_name)
        out.append((topic, type_name))
    return out


def viewer_profile(address: str, folder: Path) -> Path:
    """Write config/dds/bench_viewer.xml with the LAN address filled in; returns the file."""
    try:
        ip = ipaddress.IPv4Address(address)
    except ValueError as exc:
        msg = f'parameter viewer_address: {address!r} is not an IPv4 address of this machine'
        raise BenchError(msg) from exc
    if ip.is_loopback or ip.is_unspecified or ip.is_multicast:
        msg = f'parameter viewer_address: {address} must be the address of the LAN interface viewers use'
        raise BenchError(msg)
    text = config_path('dds', 'bench_viewer.xml').read_text().replace('VIEWER_ADDRESS', str(ip))
    path = folder / 'bench_viewer.xml'
    path.write_text(text)
    return path


@dataclass(frozen=True)
class RelaySettings(NodeSettings):
    """Every tunable of bench_viewer_relay; the field names are its ROS parameters (config/bench.yaml)."""

    topics: tuple[str, ...] = tuple(DEFAULT_TOPICS)
    """Topics relayed one way, "/topic=pkg/msg/Type"."""
    viewer_address: str = ''
    """IPv4 address of the bench's LAN interface the viewers reach ("" = refuse to start)."""
    viewer_domain_id: int = 101
    """The viewers' ROS_DOMAIN_ID (never the bench's own)."""


class ViewerRelay(Node):
    """Subscribes to the topics on the bench domain; the child process republishes them on the viewer domain."""

    def __init__(self) -> None:
        super().__init__('bench_viewer_relay')
        settings = declare_settings(self, RelaySettings)
        topics = parse_topics(list(settings.topics))
        address = settings.viewer_address
        domain = settings.viewer_domain_id
        bench_domain = int(os.environ.get('ROS_DOMAIN_ID', '0') or 0)
        if not 0 <= domain <= 232 or domain == bench_domain:
            msg = (
                f'parameter viewer_domain_id: {domain} must be in 0-232 and differ from the bench domain {bench_domain}'
            )
            raise BenchError(msg)
        self._dir = tempfile.TemporaryDirectory(prefix='bench_viewer_')
        env = {k: v for k, v in os.environ.items() if k != 'ROS_STATIC_PEERS'}
        env.update(
            FASTRTPS_DEFAULT_PROFILES_FILE=str(viewer_profile(address, Path(self._dir.name))),
            ROS_DOMAIN_ID=str(domain),
            ROS_AUTOMATIC_DISCOVERY_RANGE='SUBNET',
        )
        self._child = subprocess.Popen(
            [sys.executable, '-m', 'brake_bench_ros.viewer_relay', '--publish', json.dumps(topics)],
            stdin=subprocess.PIPE,
            env=env,
        )
        self._queue: queue.Queue[bytes | None] = queue.Queue(maxsize=QUEUE_DEPTH)
        self.dropped = 0
        self._writer = threading.Thread(target=self._write, args=(self._child.stdin,), name='viewer-pipe', daemon=True)
        self._writer.start()
        for index, (topic, type_name) in enumerate(topics):
            self.create_subscription(get_message(type_name), topic, self._forwarder(index), QOS_EVENTS, raw=True)
        self.get_logger().info(
            f'relaying {", ".join(t for t, _ in topics)} one way to domain {domain} on {address} (viewing only)'
        )

    def _forwarder(self, index: int) -> Callable[[bytes], None]:
        """The raw subscription callback of topic `index`: frame the bytes, queue them for the pipe."""

        def forward(data: bytes) -> None:
            try:
                self._queue.put_nowait(_FRAME.pack(index, len(data)) + data)
            except queue.Full:
                self.dropped += 1

        return forward

    def _write(self, pipe: IO[bytes] | None) -> None:
        assert pipe is not None
        while (frame := self._queue.get()) is not None:
            try:
                pipe.write(frame)
                pipe.flush()
            except (BrokenPipeError, OSError):
                return

    def close(self) -> None:
        """End the pipe (the child exits at its end) and wait for the child."""
        self._queue.put(None)
        self._writer.join(timeout=2.0)
        if self._child.stdin is not None:
            self._child.stdin.close()
        try:
            self._child.wait(timeout=5.0)
        except subprocess.TimeoutExpired:
            self._child.kill()
            self._child.wait()
        self._dir.cleanup()


def publish_from_pipe(topics: list[tuple[str, str]], pipe: IO[bytes]) -> int:
    """The viewer side: publish every frame read from the pipe on its topic; publishers only, until the pipe ends."""
    import rclpy

    rclpy.init(args=[])
    from rclpy.parameter import Parameter

    no_type_service = Parameter('start_type_description_service', Parameter.Type.BOOL, False)
    # no service at all on the viewer domain: nothing there for a viewer to call
    node = Node('bench_viewer', start_parameter_services=False, parameter_overrides=[no_type_service])
    publishers: list[Any] = [node.create_publisher(get_message(t), name, QOS_EVENTS) for name, t in topics]
    try:
        while header := pipe.read(_FRAME.size):
            if len(header) < _FRAME.size:
                break
            index, length = _FRAME.unpack(header)
            data = pipe.read(length)
            if len(data) < length or index >= len(publishers):
                break
            publishers[index].publish(data)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main(args: list[str] | None = None) -> int:
    """Run the relay node (bench side), or with --publish TOPICS_JSON the viewer side it starts."""
    argv = sys.argv[1:] if args is None else args
    if argv[:1] == ['--publish']:
        return publish_from_pipe([(str(t), str(m)) for t, m in json.loads(argv[1])], sys.stdin.buffer)
    return run_node(ViewerRelay, args, name='bench_viewer_relay')


if __name__ == '__main__':
    sys.exit(main())
