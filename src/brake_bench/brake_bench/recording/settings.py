"""Settings of the recorder and player nodes; the field names are their ROS parameters (config/bench.yaml)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from bench_config.settings import NodeSettings, require_non_negative, require_positive
from brake_bench.errors import BenchError

PLAYER_EXCLUDE = (
    '/clock',
    '/bench/squeal/peaks',
    '/bench/squeal/events',
    '/bench/cea/prediction',
    '/rosout',
    '/parameter_events',
)
"""Topics the player leaves out by default: the nodes under test produce them afresh."""


def _named(entries: tuple[str, ...]) -> list[str]:
    """The non-empty entries ([""] is how a parameter file writes an empty list)."""
    return [e for e in entries if e]


@dataclass(frozen=True)
class RecorderSettings(NodeSettings):
    """Every tunable of bench_recorder: what it records, where, and how often it splits."""

    topics: tuple[str, ...] = ('',)
    """Topics recorded, "topic=package/msg/Type" (subscribed at once) or a bare name (when it appears)."""
    topic_prefixes: tuple[str, ...] = ('/bench/',)
    """Plus any topic under these."""
    exclude_topics: tuple[str, ...] = ('',)
    """Never recorded."""
    output: str = ''
    """Recording folder; "" = recordings/bench_<date>_<time>."""
    split_s: float = 5.0
    """New bag every this many wall seconds: the most a SIGKILL can lose [s]."""
    split_bytes: int = 0
    """Or after this many bytes (0 = no size limit)."""
    queue_depth: int = 1000
    """DDS history depth per subscription [messages]."""
    discovery_period_s: float = 0.5
    """How often the graph is searched for new topics [s]."""

    def __post_init__(self) -> None:
        require_positive(self, ('split_s', 'discovery_period_s'), BenchError)
        if self.split_bytes < 0:
            msg = f'parameter split_bytes = {self.split_bytes!r} must be >= 0 (0 = no size limit)'
            raise BenchError(msg)
        if self.queue_depth < 1:
            msg = f'parameter queue_depth = {self.queue_depth!r} must be an integer >= 1'
            raise BenchError(msg)

    def selection(self) -> tuple[list[str], list[str], list[str]]:
        """Topics, prefixes and excluded topics without the empty entries."""
        return _named(self.topics), _named(self.topic_prefixes), _named(self.exclude_topics)


@dataclass(frozen=True)
class PlayerSettings(NodeSettings):
    """Every tunable of bench_player: the recording, its pace and what it waits for."""

    bag: str = ''
    """Recording folder or bag to play."""
    rate: float = 1.0
    """Playback speed (1.0 = real time)."""
    topics: tuple[str, ...] = ('',)
    """Topics to play ("" = all but exclude_topics)."""
    exclude_topics: tuple[str, ...] = PLAYER_EXCLUDE
    """Topics never played."""
    publish_clock: bool = True
    """Publish /clock from bag time."""
    clock_period_s: float = 0.01
    """/clock publishing period (wall) [s]."""
    wait_for_subscribers: tuple[str, ...] = ('',)
    """Wait until these have a subscriber before playing."""
    wait_timeout_s: float = 20.0
    """... at most this long [s]."""
    linger_s: float = 1.0
    """Keep publishers alive this long after the last message [s]."""

    def __post_init__(self) -> None:
        if not self.bag or self.bag == '.':
            msg = 'parameter bag: give the recording to play (a bag folder or a folder of split bags)'
            raise BenchError(msg)
        if not (0.0 < self.rate < math.inf):
            msg = f'parameter rate must be a finite number > 0 (1.0 = real time), got {self.rate!r}'
            raise BenchError(msg)
        require_positive(self, ('clock_period_s',), BenchError)
        require_non_negative(self, ('wait_timeout_s', 'linger_s'), BenchError)

    def played_topics(self) -> list[str]:
        """The topics asked for ([] = all)."""
        return _named(self.topics)

    def excluded_topics(self) -> list[str]:
        """The topics left out."""
        return _named(self.exclude_topics)

    def waited_topics(self) -> list[str]:
        """The topics whose subscribers are waited for."""
        return _named(self.wait_for_subscribers)
