"""squeal_detector node: /bench/audio and /bench/vibration in, STFT peaks and squeal events out.

Thin rclpy layer over squeal_detector.detector.Detector (the same core the offline analysis runs):
every SignalChunk is fed as it arrives; every complete STFT frame is published on /bench/squeal/peaks
(stamped with the frame centre), and each event on /bench/squeal/events at onset, every ongoing_period_s
while it lasts, and at its end. Times come from the chunks' stamps, so use_sim_time and replayed bags work.
Dropped chunks, NaN and clipped frames and sample-rate changes are handled by the core and counted in
/diagnostics.
"""

from __future__ import annotations

import array
import math
import sys
import time
from typing import Any

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node

from brake_bench_msgs.msg import OperatingPoint as OperatingPointMsg
from brake_bench_msgs.msg import SignalChunk, SpectrumPeaks
from brake_bench_msgs.msg import SquealEvent as SquealEventMsg
from brake_bench_ros import QOS_EVENTS, QOS_SIGNAL, Topics, copy_fields, run_node
from brake_bench_ros.parameters import declare_settings
from squeal_detector.detector import Chunk, Detector, FrameResult
from squeal_detector.errors import DetectorError
from squeal_detector.events import EventState, EventUpdate, SquealEvent
from squeal_detector.operating_point import OperatingPoint
from squeal_detector.settings import DetectorNodeSettings, DetectorSettings
from squeal_detector.stft import QUALITY_CLIPPED, QUALITY_GAP, QUALITY_NAN


def to_time(seconds: float) -> Time:
    """builtin_interfaces/Time of a time in seconds."""
    sec = math.floor(seconds)
    nanosec = round((seconds - sec) * 1e9)
    if nanosec >= 1_000_000_000:
        sec, nanosec = sec + 1, nanosec - 1_000_000_000
    return Time(sec=int(sec), nanosec=int(nanosec))


def from_time(stamp: Time) -> float:
    """Seconds of a builtin_interfaces/Time."""
    return stamp.sec + stamp.nanosec * 1e-9


def chunk_from_msg(msg: SignalChunk) -> Chunk:
    """The core's Chunk of a SignalChunk message (samples viewed, not copied, as float32)."""
    data = np.frombuffer(msg.data, dtype=np.float32) if len(msg.data) else np.empty(0, dtype=np.float32)
    return Chunk(
        msg.channel,
        msg.unit,
        float(msg.sample_rate_hz),
        int(msg.first_sample_index),
        from_time(msg.header.stamp),
        data,
        float(msg.full_scale),
    )


def _doubles(values: np.ndarray) -> array.array:
    return array.array('d', np.ascontiguousarray(values, dtype=np.float64).tobytes())


def peaks_messages(result: FrameResult) -> list[SpectrumPeaks]:
    """One SpectrumPeaks message per frame of a FrameResult."""
    out: list[SpectrumPeaks] = []
    peaks = result.peaks
    bounds = peaks.frame_slices(len(result.frames))
    a_weighted = result.reference.a_weighted
    for i in range(len(result.frames)):
        lo, hi = int(bounds[i]), int(bounds[i + 1])
        msg = SpectrumPeaks()
        msg.header.stamp = to_time(float(result.times_s[i]))
        msg.header.frame_id = result.channel
        msg.channel = result.channel
        msg.level_reference = result.reference.label
        msg.frequency_resolution_hz = result.plan.delta_f
        msg.frame_duration_s = result.plan.window_s
        msg.frequencies_hz = _doubles(peaks.frequency_hz[lo:hi])
        msg.levels_db = _doubles(peaks.level_db[lo:hi])
        msg.levels_dba = _doubles(peaks.level_dba[lo:hi]) if a_weighted else array.array('d')
        msg.prominences_db = _doubles(peaks.prominence_db[lo:hi])
        msg.overall_db = float(peaks.overall_db[i])
        msg.overall_dba = float(peaks.overall_dba[i]) if a_weighted else math.nan
        msg.quality = int(result.frames.quality[i])
        out.append(msg)
    return out


def event_message(update: EventUpdate) -> SquealEventMsg:
    """The SquealEvent message of an event update."""
    e: SquealEvent = update.event
    msg = SquealEventMsg()
    msg.header.stamp = to_time(update.time_s)
    msg.header.frame_id = e.channel
    msg.state = int(update.state)
    msg.start = to_time(e.start_s)
    msg.end = to_time(e.end_s)
    copy_fields(
        msg,
        e,
        (
            'event_id',
            'channel',
            'duration_s',
            'frequency_hz',
            'frequency_min_hz',
            'frequency_max_hz',
            'peak_spl_dba',
            'peak_spl_db',
            'prominence_db',
            'harmonic_order',
            'fundamental_hz',
            'confirmed',
        ),
    )
    op = e.operating_point
    msg.operating_point.header.stamp = to_time(e.peak_time_s)
    copy_fields(msg.operating_point, op, ('pressure_bar', 'speed_rpm', 'disc_temperature_c'))
    msg.operating_point.stale = op.stale or not op.known
    return msg


class SquealDetectorNode(Node):
    """Publishes /bench/squeal/peaks per STFT frame and /bench/squeal/events for every squeal tone."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('squeal_detector', **kwargs)
        self.settings = declare_settings(self, DetectorSettings)
        node = declare_settings(self, DetectorNodeSettings)
        self.ongoing_period_s = node.ongoing_period_s
        self.publish_peaks = node.publish_peaks
        self.idle_end_s = node.idle_end_s
        audio_topic = node.audio_topic
        vibration_topic = node.vibration_topic
        _warm_up(self.settings)
        self.detector = Detector(self.settings)
        self._last_sent: dict[int, float] = {}
        self.counts = {
            'chunks': 0,
            'frames': 0,
            'nan_frames': 0,
            'clipped_frames': 0,
            'gap_frames': 0,
            'events': 0,
            'bad_chunks': 0,
        }
        self._cpu_s = 0.0
        self._last_error = ''
        self.peaks_pub = self.create_publisher(SpectrumPeaks, Topics.PEAKS, QOS_EVENTS)
        self.events_pub = self.create_publisher(SquealEventMsg, Topics.EVENTS, QOS_EVENTS)
        self.diag_pub = self.create_publisher(DiagnosticArray, Topics.DIAGNOSTICS, QOS_EVENTS)
        self.create_subscription(SignalChunk, audio_topic, self._on_chunk, QOS_SIGNAL)
        self.create_subscription(SignalChunk, vibration_topic, self._on_chunk, QOS_SIGNAL)
        self.create_subscription(OperatingPointMsg, Topics.OPERATING_POINT, self._on_operating_point, QOS_EVENTS)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0, self._publish_diagnostics, clock=steady)
        self.create_timer(0.25, self._end_when_idle, clock=steady)
        self._last_chunk = time.monotonic()
        s = self.settings
        self.get_logger().info(
            f'squeal detector ready: {s.window} {s.window_length_s:g} s, {100 * s.overlap:g} % overlap; squeal = '
            f'tone >= {s.onset_level_dba:g} dB(A) in {s.squeal_f_min_hz:g}-{s.squeal_f_max_hz:g} Hz for '
            f'>= {s.min_duration_s:g} s; listening on {audio_topic}, {vibration_topic}'
        )

    def _on_operating_point(self, msg: OperatingPointMsg) -> None:
        self.detector.add_operating_point(
            from_time(msg.header.stamp),
            OperatingPoint(msg.pressure_bar, msg.speed_rpm, msg.disc_temperature_c, bool(msg.stale)),
        )

    def _end_when_idle(self) -> None:
        """When no chunk came for idle_end_s (the DAQ stopped), end the open events instead of holding them."""
        if time.monotonic() - self._last_chunk > self.idle_end_s and self.detector.open_events:
            self.get_logger().info(
                f'no samples for {self.idle_end_s:g} s: ending {self.detector.open_events} open event(s)'
            )
            self._publish_updates(self.detector.finish())

    def _on_chunk(self, msg: SignalChunk) -> None:
        try:
            self._feed(msg)
        finally:
            # Stamped when done: a chunk that took long to process must not look like a stopped DAQ.
            self._last_chunk = time.monotonic()

    def _feed(self, msg: SignalChunk) -> None:
        started = time.thread_time()
        wall = time.monotonic()
        try:
            result = self.detector.feed(chunk_from_msg(msg))
        except DetectorError as exc:
            self.counts['bad_chunks'] += 1
            text = f'chunk of channel {msg.channel!r} refused: {exc}'
            if text != self._last_error:
                self.get_logger().error(text)
                self._last_error = text
            return
        self.counts['chunks'] += 1
        n = len(result.frames)
        if n:
            q = result.frames.quality
            self.counts['frames'] += n
            self.counts['nan_frames'] += int(np.count_nonzero(q == QUALITY_NAN))
            self.counts['clipped_frames'] += int(np.count_nonzero(q == QUALITY_CLIPPED))
            self.counts['gap_frames'] += int(np.count_nonzero(q == QUALITY_GAP))
            if self.publish_peaks:
                for peaks_msg in peaks_messages(result):
                    self.peaks_pub.publish(peaks_msg)
        self._publish_updates(result.updates)
        self._cpu_s += time.thread_time() - started
        if (took := time.monotonic() - wall) > 0.5:
            self.get_logger().warning(f'chunk {msg.channel} #{msg.first_sample_index} took {took:.2f} s')

    def _publish_updates(self, updates: list[EventUpdate]) -> None:
        for u in updates:
            eid = u.event.event_id
            if u.state is EventState.ONGOING:
                last = self._last_sent.get(eid)
                if last is not None and u.time_s - last < self.ongoing_period_s:
                    continue
            if u.state is EventState.ONSET:
                self.counts['events'] += 1
            self.events_pub.publish(event_message(u))
            if u.state is EventState.ENDED:
                self._last_sent.pop(eid, None)
            else:
                self._last_sent[eid] = u.time_s

    def _publish_diagnostics(self) -> None:
        status = DiagnosticStatus(name='squeal_detector: input', hardware_id='squeal_detector')
        problems = []
        for name, det in self.detector.channels.items():
            if det.stream is not None and det.stream.gaps:
                problems.append(f'{name}: {det.stream.gaps} gaps, {det.stream.dropped_samples} samples dropped')
        if self.counts['nan_frames'] or self.counts['clipped_frames']:
            problems.append(f'{self.counts["nan_frames"]} NaN frames, {self.counts["clipped_frames"]} clipped')
        if self.counts['bad_chunks']:
            problems.append(f'{self.counts["bad_chunks"]} chunks refused: {self._last_error}')
        status.level = DiagnosticStatus.WARN if problems else DiagnosticStatus.OK
        status.message = '; '.join(problems) if problems else 'ok'
        values = [KeyValue(key=k, value=str(v)) for k, v in self.counts.items()]
        values.append(KeyValue(key='cpu_s', value=f'{self._cpu_s:.3f}'))
        for name, det in self.detector.channels.items():
            values.append(KeyValue(key=f'{name}.sample_rate_hz', value=f'{det.sample_rate_hz:g}'))
            values.append(KeyValue(key=f'{name}.stft_restarts', value=str(det.restarts)))
        status.values = values
        diag = DiagnosticArray(status=[status])
        diag.header.stamp = self.get_clock().now().to_msg()
        self.diag_pub.publish(diag)

    def close(self) -> None:
        """End the live events (published as ENDED) before the node goes away."""
        self._publish_updates(self.detector.finish())


def _warm_up(settings: DetectorSettings) -> None:
    """Run the STFT path once on silence before subscribing, so the first real chunk does not stall the node.

    The first call imports and plans scipy's FFT machinery (about a second on a cold machine); chunks that arrive
    meanwhile would overflow the subscription's queue.
    """
    fs = 20000.0
    silence = np.zeros(int(fs * settings.window_length_s * 3), dtype=np.float32)
    Detector(settings).feed(Chunk('audio', 'Pa', fs, 0, 0.0, silence))


def main(args: list[str] | None = None) -> int:
    """Run the squeal detector until SIGINT/SIGTERM."""
    return run_node(SquealDetectorNode, args, name='squeal_detector')


if __name__ == '__main__':
    sys.exit(main())
