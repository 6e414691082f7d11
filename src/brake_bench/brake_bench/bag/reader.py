"""Reading bench recordings: one bag, or a folder of split bags, deserialized with the bench typestore."""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rosbags.highlevel import AnyReader

from brake_bench.bag.typestore import bench_typestore
from brake_bench.errors import BenchError


@dataclass(frozen=True)
class BagMessage:
    """One recorded message: topic, type name, receive time [ns] and the deserialized message."""

    topic: str
    msgtype: str
    timestamp_ns: int
    msg: Any


def bag_paths(path: Path) -> list[Path]:
    """The bags that make up a recording: the path itself if it is a bag, else the bags below it, in name order.

    A recording in rosbag2's split layout is one bag (its metadata.yaml lists every split file); the earlier
    layout (a bag per `split_NNNNN/` folder) is the bags below. Hidden folders (a split being written) are no bags.
    """
    if (path / 'metadata.yaml').is_file() or path.suffix in {'.mcap', '.db3'}:
        return [path]
    if path.is_dir():
        found = sorted(
            p.parent
            for p in path.rglob('metadata.yaml')
            if not any(part.startswith('.') for part in p.relative_to(path).parts)
        )
        if found:
            return found
    msg = f'{path}: not a rosbag2 recording (no metadata.yaml in it or below it)'
    raise BenchError(msg)


def topics_in(path: Path) -> dict[str, str]:
    """Topic -> message type of a recording."""
    with open_recording(path) as reader:
        return {c.topic: c.msgtype for c in reader.connections}


@contextmanager
def open_recording(path: Path) -> Iterator[AnyReader]:
    """An opened rosbags AnyReader over every bag of a recording, with our types; errors name the path."""
    try:
        reader = AnyReader(bag_paths(path), default_typestore=bench_typestore())
        reader.open()
    except BenchError:
        raise
    except Exception as exc:
        msg = f'{path}: cannot open recording: {exc}'
        raise BenchError(msg) from exc
    try:
        yield reader
    finally:
        reader.close()


def read_messages(path: Path, topics: Iterable[str] | None = None) -> Iterator[BagMessage]:
    """Messages of a recording in time order, optionally only those of some topics."""
    wanted = set(topics) if topics is not None else None
    with open_recording(path) as reader:
        conns = [c for c in reader.connections if wanted is None or c.topic in wanted]
        for conn, timestamp, raw in reader.messages(connections=conns):
            yield BagMessage(conn.topic, conn.msgtype, timestamp, reader.deserialize(raw, conn.msgtype))
