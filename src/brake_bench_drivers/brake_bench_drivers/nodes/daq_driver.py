"""DAQ driver node: blocks of N channels in volts -> calibrated SignalChunks, one topic per channel kind."""

from __future__ import annotations

import array
import sys
import threading
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.time import Time

from brake_bench_drivers.backends.daq import DaqBackend, DaqBackendKind, make_daq_backend
from brake_bench_drivers.channels import channels_from_parameters, default_channels
from brake_bench_drivers.daq import ChunkProcessor, DaqBlock
from brake_bench_drivers.diagnostics import FaultLog, Level, Report, StreamHealth
from brake_bench_drivers.errors import DriverError
from brake_bench_drivers.nodes.ros_diagnostics import diagnostic_array
from brake_bench_drivers.nodes.threads import name_os_thread
from brake_bench_drivers.settings import DaqDriverSettings
from brake_bench_msgs.msg import SignalChunk
from brake_bench_ros import QOS_EVENTS, Topics, run_node
from brake_bench_ros.parameters import declare_settings


class DaqDriver(Node):
    """Reads a DAQ backend on its own thread and publishes one SignalChunk per channel per block."""

    def __init__(
        self,
        name: str = 'daq_driver',
        *,
        backend: DaqBackend | None = None,
        cli_args: Sequence[str] | None = None,
        use_global_arguments: bool = True,
    ) -> None:
        """Build the configured backend (or use the given one, as in simulation) and start reading."""
        super().__init__(
            name, cli_args=list(cli_args) if cli_args is not None else None, use_global_arguments=use_global_arguments
        )
        settings = declare_settings(self, DaqDriverSettings)
        self.settings = settings
        kind = settings.backend
        self.sample_rate_hz = settings.sample_rate_hz
        chunk_duration_s = settings.chunk_duration_s
        input_range_v = settings.input_range_v
        self.stale_after_s = settings.stale_after_s
        self.wait_for_subscribers_s = settings.wait_for_subscribers_s
        diagnostics_period_s = settings.diagnostics_period_s
        depth = settings.qos_depth
        self.frame_id = settings.frame_id
        self.hardware_id = settings.hardware_id
        options: dict[str, Any] = {
            'replay_path': settings.replay_path,
            'replay_realtime': settings.replay_realtime,
            'replay_volts_per_unit_sample': settings.replay_volts_per_unit_sample,
            'device': settings.device,
            'volts_per_full_scale': settings.volts_per_full_scale,
            'nidaqmx_device': settings.nidaqmx_device,
            'iepe_current_ma': settings.iepe_current_ma,
        }
        self.chunk_samples = max(16, round(self.sample_rate_hz * chunk_duration_s))
        # device (or file) columns of the channels, in channel order ([-1] = in order); the backend opens max + 1
        columns = list(settings.input_channels)
        names = settings.named_channels()
        gains = list(settings.channel_sim_gains_db)
        self.custom_channels = bool(names)
        if names:
            if columns == [-1]:
                columns = list(range(len(names)))
            self.channels = channels_from_parameters(
                names,
                list(settings.channel_kinds),
                list(settings.channel_sensitivities),
                list(settings.channel_units),
                columns,
                input_range_v,
                [] if gains == [0.0] else gains,
            )
        else:
            if columns == [-1]:
                columns = [0, 1]
            if len(columns) != 2 or min(columns) < 0:
                msg = f'parameter input_channels = {columns} must give 2 columns >= 0'
                raise DriverError(msg)
            self.channels = default_channels(
                settings.audio_sensitivity_v_per_pa, settings.vibration_sensitivity_v_per_g, input_range_v, columns
            )
        self.calibrations = tuple(c.calibration() for c in self.channels)
        self.topics = tuple(c.topic for c in self.channels)
        self.processor = ChunkProcessor(self.calibrations, self.sample_rate_hz)
        self.input_channels = [c.column for c in self.channels]
        chunk_rate = self.sample_rate_hz / self.chunk_samples
        self.health = [
            StreamHealth(c.channel, self.stale_after_s, chunk_rate, unit='chunks') for c in self.calibrations
        ]
        self.log = FaultLog()
        self._lock = threading.Lock()
        self.backend_error = ''
        if backend is None:
            backend = self._make_backend(kind, options)
        else:
            kind = 'given (simulated bench)'
        self.backend = backend
        qos = QoSProfile(depth=max(depth, 50), reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
        per_topic = {t: self.topics.count(t) for t in self.topics}
        by_topic = {
            t: self.create_publisher(SignalChunk, t, QoSProfile(depth=qos.depth * n, reliability=qos.reliability))
            for t, n in per_topic.items()
        }
        self.publishers_ = [by_topic[t] for t in self.topics]
        self._topic_publishers = list(by_topic.values())
        self.pub_diag = self.create_publisher(DiagnosticArray, Topics.DIAGNOSTICS, QOS_EVENTS)
        self.create_timer(diagnostics_period_s, self._publish_diagnostics)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name='daq-reader', daemon=True)
        self.get_logger().info(
            f'DAQ backend {kind} at {self.sample_rate_hz:g} Hz, {self.chunk_samples} samples '
            f'per chunk, channels {[f"{c.name} ({c.kind.value}, {c.topic})" for c in self.channels]}'
        )
        self._thread.start()

    def _make_backend(self, kind: str, options: dict[str, Any]) -> DaqBackend | None:
        n = max(self.input_channels) + 1
        try:
            k = DaqBackendKind(kind)
            if k is DaqBackendKind.SIM:
                msg = 'backend = sim needs the simulated bench in this process: run bench_drivers'
                raise DriverError(msg)
            if k is DaqBackendKind.REPLAY:
                return make_daq_backend(
                    k,
                    path=options['replay_path'],
                    sample_rate_hz=self.sample_rate_hz,
                    n_channels=n,
                    chunk_samples=self.chunk_samples,
                    realtime=options['replay_realtime'],
                    volts_per_unit_sample=options['replay_volts_per_unit_sample'],
                    calibrations=self.calibrations,
                )
            if k is DaqBackendKind.HAMMER:  # a simulated hammer test: replay_path names the test file
                return make_daq_backend(
                    k,
                    path=options['replay_path'],
                    sample_rate_hz=self.sample_rate_hz,
                    n_channels=n,
                    chunk_samples=self.chunk_samples,
                    calibrations=self.calibrations,
                    realtime=options['replay_realtime'],
                )
            if k is DaqBackendKind.NIDAQMX:
                return make_daq_backend(
                    k,
                    sample_rate_hz=self.sample_rate_hz,
                    n_channels=n,
                    chunk_samples=self.chunk_samples,
                    device=options['nidaqmx_device'],
                    input_range_v=self.calibrations[0].input_range_v,
                    iepe_current_a=options['iepe_current_ma'] * 1e-3,
                )
            return make_daq_backend(
                k,
                sample_rate_hz=self.sample_rate_hz,
                n_channels=n,
                chunk_samples=self.chunk_samples,
                device=options['device'] or None,
                volts_per_full_scale=options['volts_per_full_scale'],
            )
        except (DriverError, ValueError) as exc:
            self._backend_failed(str(exc))
            return None

    def _backend_failed(self, reason: str) -> None:
        self.backend_error = reason
        self.get_logger().error(f'DAQ backend unusable: {reason} (reported on /diagnostics, no data published)')

    def _run(self) -> None:
        """Reader thread: start the backend, then turn every block into chunks until stopped."""
        name_os_thread('daq-reader')
        try:
            self._read_loop()
        except Exception as exc:
            if self.context.ok():  # not a shutdown in progress: say why the data stopped
                self._backend_failed(f'reader stopped: {exc!r}')
                raise

    def _read_loop(self) -> None:
        if self.backend is None:
            return
        deadline = time.monotonic() + self.wait_for_subscribers_s
        while (
            time.monotonic() < deadline
            and not self._stop.is_set()
            and any(pub.get_subscription_count() == 0 for pub in self._topic_publishers)
        ):
            time.sleep(0.05)
        try:
            self.backend.start()
        except DriverError as exc:
            self._backend_failed(str(exc))
            return
        while not self._stop.is_set() and self.context.ok():
            block = self.backend.read(0.2)
            if block is None:
                if self.backend.finished:
                    break
                continue
            if (
                block.volts.ndim == 2
                and block.volts.shape[1] > max(self.input_channels)
                and self.input_channels != list(range(block.volts.shape[1]))
            ):
                block = DaqBlock(
                    block.first_sample_index,
                    block.start_time_s,
                    block.sample_rate_hz,
                    block.volts[:, self.input_channels],
                )
            try:
                result = self.processor.process(block)
            except DriverError as exc:
                self._fault('malformed', 'block', str(exc), range(len(self.health)))
                continue
            for i, chunk in enumerate(result.chunks):
                msg = SignalChunk()
                msg.header.stamp = Time(nanoseconds=round(chunk.start_time_s * 1e9)).to_msg()
                msg.header.frame_id = self.frame_id
                msg.channel = chunk.channel
                msg.unit = chunk.unit
                msg.sample_rate_hz = chunk.sample_rate_hz
                msg.first_sample_index = chunk.first_sample_index
                msg.full_scale = chunk.full_scale
                msg.data = array.array('f', chunk.data.tobytes())
                self.publishers_[i].publish(msg)
                self._account(i, chunk, result.dropped_chunks, block.start_time_s)

    def _account(self, i: int, chunk: Any, dropped_chunks: int, time_s: float) -> None:
        where = chunk.channel
        finite = chunk.data[np.isfinite(chunk.data)].astype(np.float64)
        rms = f'rms {float(np.sqrt(np.mean(finite**2))):.4g} {chunk.unit}' if finite.size else 'all NaN'
        with self._lock:
            self.health[i].received(time_s)
            self.health[i].last_value = rms
        if dropped_chunks:
            self._fault(
                'dropped',
                where,
                f'{dropped_chunks} chunk(s) missing before sample {chunk.first_sample_index}',
                [i],
                dropped_chunks,
            )
        for kind, n, what in (
            ('nan', chunk.nan_samples, 'NaN samples'),
            (
                'clipped',
                chunk.clipped_samples,
                f'clipped samples (|x| >= full scale {chunk.full_scale:g} {chunk.unit})',
            ),
            ('out_of_range', chunk.out_of_range_samples, 'samples beyond the DAQ input range'),
        ):
            if n:
                self._fault(kind, where, f'{n} {what} in the chunk at sample {chunk.first_sample_index}', [i], n)

    def _fault(self, kind: str, where: str, detail: str, streams: Any, n: int = 1) -> None:
        with self._lock:
            for i in streams:
                self.health[i].fault(kind, n)
            first = self.log.record(kind, where, detail, n)
        if first:
            self.get_logger().warning(f'{kind} on {where}: {detail} (reported once, counted on /diagnostics)')

    def reports(self) -> list[Report]:
        """Health of each channel (and of the backend when it failed)."""
        now_s = self.get_clock().now().nanoseconds * 1e-9
        with self._lock:
            reports = [h.report(now_s) for h in self.health]
        if self.backend_error:
            reports = [
                Report(r.name, Level.ERROR, f'backend unusable: {self.backend_error}', r.values) for r in reports
            ]
        return reports

    def _publish_diagnostics(self) -> None:
        self.pub_diag.publish(
            diagnostic_array(self.reports(), self.get_name(), self.hardware_id, self.get_clock().now())
        )

    def close(self) -> None:
        """Stop the reader thread and close the backend (idempotent)."""
        if self._stop.is_set():
            return
        self._stop.set()
        self._thread.join(timeout=2.0)
        if self.backend is not None:
            self.backend.close()


def main(args: list[str] | None = None) -> int:
    """Run the DAQ driver alone (hardware bench or file replay)."""
    return run_node(DaqDriver, args, name='daq_driver')


if __name__ == '__main__':
    sys.exit(main())
