"""Rosbag2 (MCAP) files of the bench through rosbags: the typestore with our messages, a writer and a reader."""

from brake_bench.bag.reader import BagMessage, bag_paths, open_recording, read_messages, topics_in
from brake_bench.bag.typestore import bench_typestore
from brake_bench.bag.writer import BagWriter

__all__ = ['BagMessage', 'BagWriter', 'bag_paths', 'bench_typestore', 'open_recording', 'read_messages', 'topics_in']
