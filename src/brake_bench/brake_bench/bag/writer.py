"""One rosbag2 file (MCAP storage) written from serialized CDR messages, every chunk sealed with its CRC."""

from __future__ import annotations

from pathlib import Path
from types import TracebackType

from rosbags.interfaces import Connection
from rosbags.rosbag2 import StoragePlugin, Writer

from brake_bench.bag.mcap_split import seal_chunk_crcs
from brake_bench.errors import BenchError
from brake_bench_ros.message_types import bench_typestore


class BagWriter:
    """A rosbag2 bag (MCAP, format version 9) fed with CDR bytes; use as a context manager so it is always closed."""

    def __init__(self, path: Path, metadata: dict[str, str] | None = None) -> None:
        if path.exists():
            msg = f'{path}: bag path exists already; choose a new output path'
            raise BenchError(msg)
        self.path = path
        self._writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
        for key, value in (metadata or {}).items():
            self._writer.set_custom_data(key, value)
        self._connections: dict[str, Connection] = {}
        self._store = bench_typestore()
        self._writer.open()
        self._closed = False
        self.messages = 0
        self.bytes = 0

    def add_topic(self, topic: str, msgtype: str) -> None:
        """Declare a topic and its type (e.g. 'brake_bench_msgs/msg/SignalChunk') before writing to it."""
        if topic in self._connections:
            return
        if msgtype not in self._store.fielddefs:
            msg = f'{self.path}: topic {topic}: message type {msgtype!r} is not known to the bench typestore'
            raise BenchError(msg)
        self._connections[topic] = self._writer.add_connection(topic, msgtype, typestore=self._store)

    def write(self, topic: str, timestamp_ns: int, data: bytes | memoryview) -> None:
        """Write one serialized (CDR) message received at timestamp_ns."""
        self._writer.write(self._connections[topic], timestamp_ns, data)
        self.messages += 1
        self.bytes += len(data)

    def close(self) -> None:
        """Finish the bag: MCAP summary and metadata.yaml are written only here, then every chunk's CRC."""
        if self._closed:
            return
        self._closed = True
        self._writer.close()
        for mcap in self.path.glob('*.mcap'):
            seal_chunk_crcs(mcap)

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.close()
