"""The live ema node: hammer hits from the DAQ's force and response topics -> FRFs and coherence as they come.

Every hit whose record is complete is judged (double hit, overload, named in the log and in the message) and,
when usable, joins the H1/H2 average; one FrfEstimate follows each judged hit on `frf_topic` (/bench/ema/frf).
The settings are modal_analysis.live.LiveSettings (one parameter per field).
"""

from __future__ import annotations

import array
import sys
from collections.abc import Sequence

import numpy as np
from rclpy.node import Node

from brake_bench_msgs.msg import FrfEstimate, SignalChunk
from brake_bench_ros.parameters import declare_settings
from brake_bench_ros.runner import run_node
from brake_bench_ros.topics import QOS_EVENTS, QOS_SIGNAL
from modal_analysis.errors import EmaError
from modal_analysis.live import HitVerdict, LiveEma, LiveSettings, driving_point_of
from modal_analysis.records import FrfSet
from modal_analysis.stream import Chunk


def chunk_of(msg: SignalChunk) -> Chunk:
    """A SignalChunk message as the core's Chunk value."""
    return Chunk(
        channel=msg.channel,
        unit=msg.unit,
        first_sample_index=int(msg.first_sample_index),
        sample_rate_hz=float(msg.sample_rate_hz),
        full_scale=float(msg.full_scale),
        data=np.asarray(msg.data, dtype=np.float32).astype(np.float64),
    )


def frf_message(frfs: FrfSet, verdict: HitVerdict, upper_hz: float, hits_used: int) -> FrfEstimate:
    """The averaged FRFs up to upper_hz (0 = all) with the verdict of the hit that came last."""
    keep = frfs.frequency_hz <= upper_hz if upper_hz > 0.0 else np.ones(frfs.frequency_hz.size, dtype=bool)
    h = frfs.frf[:, keep]
    msg = FrfEstimate(
        driving_point=frfs.driving_point,
        points=list(frfs.points),
        estimator=frfs.estimator,
        hits_used=hits_used,
        rejected=[f'{r.hit}: {r.reason}' for r in frfs.rejected],
        hit=verdict.hit,
        verdict='used' if verdict.used else verdict.reason,
    )
    msg.frequency_hz = array.array('d', frfs.frequency_hz[keep].tobytes())
    msg.frf_real = array.array('f', np.ascontiguousarray(h.real, dtype=np.float32).tobytes())
    msg.frf_imag = array.array('f', np.ascontiguousarray(h.imag, dtype=np.float32).tobytes())
    if frfs.coherence is not None:
        msg.coherence = array.array('f', np.ascontiguousarray(frfs.coherence[:, keep], dtype=np.float32).tobytes())
    return msg


class EmaNode(Node):
    """Subscribes to the force and response topics, runs LiveEma, publishes an FrfEstimate per judged hit."""

    def __init__(self, name: str = 'ema', *, cli_args: Sequence[str] | None = None) -> None:
        """Declare the settings (a bad value ends the node with one line, exit 2) and subscribe."""
        super().__init__(name, cli_args=list(cli_args) if cli_args is not None else None)
        self.settings = declare_settings(self, LiveSettings)
        self.core = LiveEma(self.settings, source=name)
        self.pub = self.create_publisher(FrfEstimate, self.settings.frf_topic, QOS_EVENTS)
        for topic in {self.settings.force_topic, self.settings.response_topic}:
            self.create_subscription(SignalChunk, topic, self._on_chunk, QOS_SIGNAL)
        self._refused: set[str] = set()
        self.get_logger().info(
            f'ema: hammer {self.settings.force_channel} on {self.settings.force_topic} (driving point '
            f'{driving_point_of(self.settings.force_channel)}), responses {list(self.settings.points)} on '
            f'{self.settings.response_topic}; trigger {self.settings.trigger_n:g} N, record '
            f'{self.settings.record_s:g} s; FRFs on {self.settings.frf_topic}'
        )

    def _on_chunk(self, msg: SignalChunk) -> None:
        try:
            verdicts = self.core.add(chunk_of(msg))
        except EmaError as exc:  # a channel in the wrong unit or rate: refused, said once per channel
            if msg.channel not in self._refused:
                self._refused.add(msg.channel)
                self.get_logger().warning(f'ema: chunk of {msg.channel!r} refused: {exc}')
            return
        for v in verdicts:
            if v.used:
                self.get_logger().info(f'ema: {v.hit} used ({len(self.core.used)} in the average)')
            else:
                self.get_logger().warning(f'ema: {v.hit} rejected: {v.reason}')
            frfs = self.core.frfs
            if frfs is None:  # no usable hit yet: the verdict alone
                out = FrfEstimate(
                    driving_point=driving_point_of(self.settings.force_channel),
                    points=list(self.settings.points),
                    estimator=self.settings.estimator,
                    rejected=[f'{r.hit}: {r.reason}' for r in self.core.rejected],
                    hit=v.hit,
                    verdict=v.reason,
                )
            else:
                out = frf_message(frfs, v, self.settings.upper_hz, len(self.core.used))
            out.header.stamp = msg.header.stamp
            out.header.frame_id = msg.header.frame_id
            self.pub.publish(out)


def main(args: list[str] | None = None) -> int:
    """Run the ema node until SIGINT/SIGTERM."""
    return run_node(EmaNode, args, name='ema')


if __name__ == '__main__':
    sys.exit(main())
