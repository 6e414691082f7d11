"""Rosbag2 (MCAP) files of the bench: the typestore with our messages, a writer and a split-by-split reader."""

from brake_bench.bag.damage import Damage
from brake_bench.bag.mcap_split import RawMessage
from brake_bench.bag.reader import BagMessage, RecordingReader, bag_paths, list_splits, read_messages, topics_in
from brake_bench.bag.writer import BagWriter
from brake_bench_ros.message_types import bench_typestore

__all__ = [
    'BagMessage',
    'BagWriter',
    'Damage',
    'RawMessage',
    'RecordingReader',
    'bag_paths',
    'bench_typestore',
    'list_splits',
    'read_messages',
    'topics_in',
]
