"""Which topics a recorder records: explicit `topic` or `topic=pkg/msg/Type` entries, prefixes, exclusions."""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from brake_bench.errors import BenchError

_TOPIC = re.compile(r'^/[A-Za-z0-9_/]*[A-Za-z0-9_]$')
_TYPE = re.compile(r'^[A-Za-z][A-Za-z0-9_]*/msg/[A-Za-z][A-Za-z0-9_]*$')


@dataclass(frozen=True)
class TopicSelection:
    """Topics to record: explicit names (type known up front or discovered), plus any under given prefixes."""

    explicit: dict[str, str]  # topic -> type ('' = discover from the graph)
    prefixes: tuple[str, ...] = ()
    exclude: frozenset[str] = frozenset()

    def wants(self, topic: str) -> bool:
        """Whether this topic is to be recorded."""
        if topic in self.exclude:
            return False
        return topic in self.explicit or any(topic.startswith(p) for p in self.prefixes)

    def subscribable(self, graph: Iterable[tuple[str, Sequence[str]]]) -> dict[str, str]:
        """Topic -> type of everything wanted: explicit typed entries plus wanted topics found on the graph."""
        out = {t: ty for t, ty in self.explicit.items() if ty and t not in self.exclude}
        for topic, types in graph:
            if topic not in out and self.wants(topic) and types:
                out[topic] = types[0]
        return out


def parse_selection(
    entries: Sequence[str], prefixes: Sequence[str] = (), exclude: Sequence[str] = ()
) -> TopicSelection:
    """Parse the recorder's `topics`, `topic_prefixes` and `exclude_topics` parameters; errors name the entry."""
    explicit: dict[str, str] = {}
    for i, entry in enumerate(entries):
        topic, _, msgtype = (part.strip() for part in str(entry).partition('='))
        if not _TOPIC.match(topic):
            msg = f'topics[{i}]: {entry!r} is not a topic name like /bench/audio (optionally =pkg/msg/Type)'
            raise BenchError(msg)
        if msgtype and not _TYPE.match(msgtype):
            msg = f'topics[{i}]: type {msgtype!r} of {topic} is not like brake_bench_msgs/msg/SignalChunk'
            raise BenchError(msg)
        explicit[topic] = msgtype
    for i, prefix in enumerate(prefixes):
        if not str(prefix).startswith('/'):
            msg = f'topic_prefixes[{i}]: {prefix!r} must start with /'
            raise BenchError(msg)
    return TopicSelection(
        explicit=explicit, prefixes=tuple(str(p) for p in prefixes), exclude=frozenset(str(e) for e in exclude)
    )
