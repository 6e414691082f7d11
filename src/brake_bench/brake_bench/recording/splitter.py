"""A recording as one rosbag2 bag in rosbag2's own split layout, written by one thread fed through a queue.

The recording folder is the bag: its `metadata.yaml` lists every closed split file (`<name>_<i>.mcap`), as
`ros2 bag record --max-bag-duration` writes it, so ros2 bag, Foxglove and rosbags open the whole recording as
one bag. A split is written as a bag of its own in a hidden `.writing_<i>/` folder; at close (MCAP summary
written) its file moves into the recording folder and `metadata.yaml` is rewritten atomically. A process killed
hard therefore loses only the split it was writing: at most `split_s` seconds of data (plus whatever was still
queued). The callbacks that receive messages only enqueue bytes, so DDS is never held up by disk I/O, and
nothing is dropped: the queue is unbounded and its peak depth is reported.
"""

from __future__ import annotations

import contextlib
import os
import queue
import shutil
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from brake_bench.bag import BagWriter
from brake_bench.errors import BenchError

SPLIT_PREFIX = 'split_'
"""Folders of the earlier layout (each split a bag of its own, `split_00000/`); the readers still accept it."""
WRITING_PREFIX = '.writing_'
"""Hidden folder of the split being written; what a hard kill leaves behind (not part of the bag)."""
METADATA_FILE = 'metadata.yaml'


@dataclass(frozen=True)
class SplitInfo:
    """One closed split: its file in the recording folder, time span of its messages [ns] and size."""

    path: Path
    index: int
    first_ns: int
    last_ns: int
    messages: int
    bytes: int


@dataclass
class RecorderStats:
    """Counters of the writer thread (read from other threads: values are plain ints, updated atomically)."""

    received: int = 0
    written: int = 0
    bytes_written: int = 0
    peak_queue: int = 0
    splits_closed: int = 0
    messages_by_topic: dict[str, int] = field(default_factory=dict)


_STOP = object()


class SplitRecorder:
    """Writes (topic, type, timestamp, CDR bytes) into split bags under `out_dir` from a single writer thread.

    Args:
        out_dir: folder of the recording; must not exist (it is created).
        split_s: start a new split after this many seconds of wall time (bounds the loss on a hard kill).
        split_bytes: or after this many payload bytes in the current split (0 = no size limit).
        metadata: custom_data written into every split's metadata.yaml.
        on_split: called (in the writer thread) with each closed split.
        clock: monotonic time source in seconds (tests pass their own).
    """

    def __init__(
        self,
        out_dir: Path,
        *,
        split_s: float = 5.0,
        split_bytes: int = 0,
        metadata: Mapping[str, str] | None = None,
        on_split: Callable[[SplitInfo], None] | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if not split_s > 0.0:
            msg = f'split_s must be > 0 s, got {split_s!r}'
            raise BenchError(msg)
        if split_bytes < 0:
            msg = f'split_bytes must be >= 0, got {split_bytes!r}'
            raise BenchError(msg)
        if out_dir.exists():
            msg = f'{out_dir}: recording folder exists already; choose a new output path'
            raise BenchError(msg)
        out_dir.mkdir(parents=True)
        self.out_dir = out_dir
        self.split_s = split_s
        self.split_bytes = split_bytes
        self.metadata = dict(metadata or {})
        self.stats = RecorderStats()
        self.splits: list[SplitInfo] = []
        self.error: BaseException | None = None
        self._on_split = on_split
        self._clock = clock
        self._queue: queue.SimpleQueue[object] = queue.SimpleQueue()
        self._closed = False
        self._lock = threading.Lock()
        self._bag_info: dict[str, Any] | None = None
        self._thread = threading.Thread(target=self._run, name='bag-writer', daemon=False)
        self._thread.start()

    # ----------------------------------------------------------------- any thread
    def put(self, topic: str, msgtype: str, timestamp_ns: int, data: bytes) -> None:
        """Queue one serialized message; cheap, never blocks, never drops."""
        if self._closed:
            msg = f'{self.out_dir}: recorder is closed; message on {topic} refused'
            raise BenchError(msg)
        self.stats.received += 1
        self._queue.put((topic, msgtype, timestamp_ns, data))
        depth = self._queue.qsize()
        self.stats.peak_queue = max(self.stats.peak_queue, depth)

    @property
    def queue_depth(self) -> int:
        """Messages waiting for the writer thread."""
        return self._queue.qsize()

    def close(self, timeout_s: float | None = None) -> list[SplitInfo]:
        """Write everything queued, close the last split, stop the thread; returns all closed splits."""
        with self._lock:
            if not self._closed:
                self._closed = True
                self._queue.put(_STOP)
        self._thread.join(timeout_s)
        if self.error is not None:
            msg = f'{self.out_dir}: the bag writer failed: {self.error}'
            raise BenchError(msg) from self.error
        return list(self.splits)

    # ----------------------------------------------------------------- writer thread
    def _run(self) -> None:
        writer: BagWriter | None = None
        opened_at = 0.0
        first_ns = last_ns = 0
        count = size = 0
        try:
            while True:
                try:
                    item = self._queue.get(timeout=min(0.2, self.split_s / 4))
                except queue.Empty:
                    item = None
                if writer is not None and (
                    item is _STOP
                    or self._clock() - opened_at >= self.split_s
                    or (self.split_bytes and size >= self.split_bytes)
                ):
                    self._close_split(writer, first_ns, last_ns, count, size)
                    writer = None
                if item is _STOP:
                    return
                if item is None:
                    continue
                topic, msgtype, timestamp_ns, data = item  # type: ignore[misc]
                if writer is None:
                    index = len(self.splits)
                    writer = BagWriter(self.out_dir / f'{WRITING_PREFIX}{index:05d}', metadata=self.metadata)
                    opened_at = self._clock()
                    first_ns, count, size = timestamp_ns, 0, 0
                writer.add_topic(topic, msgtype)
                writer.write(topic, timestamp_ns, data)
                first_ns = min(first_ns, timestamp_ns)
                last_ns = max(last_ns, timestamp_ns) if count else timestamp_ns
                count += 1
                size += len(data)
                self.stats.written += 1
                self.stats.bytes_written += len(data)
                self.stats.messages_by_topic[topic] = self.stats.messages_by_topic.get(topic, 0) + 1
        except BaseException as exc:  # the error is kept and re-raised by close(); the node reports it
            self.error = exc
            self._closed = True
            if writer is not None:
                with contextlib.suppress(Exception):  # the first error is the one reported
                    writer.close()
                writer = None

    def _close_split(self, writer: BagWriter, first_ns: int, last_ns: int, count: int, size: int) -> None:
        writer.close()
        index = len(self.splits)
        part = writer.path
        split_info = yaml.safe_load((part / METADATA_FILE).read_text())['rosbag2_bagfile_information']
        (source,) = split_info['relative_file_paths']
        dest = self.out_dir / f'{self.out_dir.name}_{index}{Path(source).suffix}'
        os.replace(part / source, dest)
        self._bag_info = merge_split(self._bag_info, split_info, dest.name)
        write_bag_metadata(self.out_dir, self._bag_info)
        shutil.rmtree(part)
        info = SplitInfo(path=dest, index=index, first_ns=first_ns, last_ns=last_ns, messages=count, bytes=size)
        self.splits.append(info)
        self.stats.splits_closed += 1
        if self._on_split is not None:
            self._on_split(info)


def merge_split(bag: dict[str, Any] | None, split: dict[str, Any], file_name: str) -> dict[str, Any]:
    """The bag's rosbag2_bagfile_information with one more split file (its own metadata, renamed file_name)."""
    (entry,) = split['files']
    entry = {**entry, 'path': file_name}
    if bag is None:
        return {**split, 'relative_file_paths': [file_name], 'files': [entry]}
    start = min(bag['starting_time']['nanoseconds_since_epoch'], entry['starting_time']['nanoseconds_since_epoch'])
    end = max(
        bag['starting_time']['nanoseconds_since_epoch'] + bag['duration']['nanoseconds'],
        entry['starting_time']['nanoseconds_since_epoch'] + entry['duration']['nanoseconds'],
    )
    topics = {t['topic_metadata']['name']: dict(t) for t in bag['topics_with_message_count']}
    for t in split['topics_with_message_count']:
        name = t['topic_metadata']['name']
        if name in topics:
            topics[name]['message_count'] += t['message_count']
        else:
            topics[name] = dict(t)
    return {
        **bag,
        'relative_file_paths': [*bag['relative_file_paths'], file_name],
        'files': [*bag['files'], entry],
        'starting_time': {'nanoseconds_since_epoch': start},
        'duration': {'nanoseconds': end - start},
        'message_count': bag['message_count'] + split['message_count'],
        'topics_with_message_count': list(topics.values()),
    }


def write_bag_metadata(out_dir: Path, info: dict[str, Any]) -> Path:
    """Write the bag's metadata.yaml atomically (temp file + rename): a hard kill leaves the previous one whole."""
    path = out_dir / METADATA_FILE
    tmp = out_dir / f'.{METADATA_FILE}.tmp'
    tmp.write_text(yaml.safe_dump({'rosbag2_bagfile_information': info}, sort_keys=False))
    os.replace(tmp, path)
    return path
