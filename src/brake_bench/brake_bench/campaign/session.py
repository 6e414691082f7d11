"""A client of the running bench graph: start a matrix, follow /bench/status with progress, count squeal.

Used by `brake-bench demo` and by the end-to-end tests. It talks to the controller only through its services
and topics, as an operator's tool would.
"""

from __future__ import annotations

import copy
import importlib.util
import os
import re
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from brake_bench.controller.squeals import is_microphone_squeal
from brake_bench.errors import BenchError, BenchFailedError

FINAL_STATES = {'DONE', 'STOPPED', 'FAULT'}

# On the simulated bench, sharing a busy 2-core machine, the plant publishes /clock ahead of the drivers, whose
# CAN frames and DAQ blocks then reach the graph up to ~0.7 s of sim time late: the hardware staleness limits
# (10 missed 10 ms pressure frames; the controller's 0.5 s) would report stale inputs that no sensor lost. The demo
# and the end-to-end tests relax them (drivers: 0.5 s pressure, 3 s DAQ; controller: 1.5 s pressure and speed,
# 3 s temperature); a muted sensor or a dead simulator still trips within a second of these limits. The DAQ's
# publisher history is deepened (1000 chunks) so that a subscriber starved for a few seconds loses nothing.
SIM_DRIVER_OVERRIDES: dict[str, dict[str, Any]] = {
    'can_driver': {'stale_cycles': 50.0},
    'daq_driver': {'stale_after_s': 3.0, 'qos_depth': 1000},
    'bench_controller': {'stale_pressure_s': 1.5, 'stale_speed_s': 1.5, 'stale_temperature_s': 3.0},
}


def prepare_params(
    config: Path, out: Path, *, rate: float, seed: int, overrides: dict[str, dict[str, Any]] | None = None
) -> tuple[Path, list[tuple[str, str]]]:
    """Write out/params.yaml: config with the simulated bench at `rate`, the recorder into out/recording.

    The drivers' staleness limits are relaxed for simulation on a shared machine (SIM_DRIVER_OVERRIDES).

    Nodes whose module is not installed are left out of the bring-up list (returned as (name, module)).
    `overrides` maps node name -> parameters to set on top (tests use it for fault injection and limits).
    """
    from brake_bench.bringup import BRINGUP_SECTION, read_params_file

    data = copy.deepcopy(read_params_file(config))
    up = data.get(BRINGUP_SECTION, {}).get('ros__parameters', {})
    skipped: list[tuple[str, str]] = []
    kept: list[str] = []
    for entry in up.get('nodes', []):
        name, _, module = (part.strip() for part in str(entry).partition('='))
        try:
            found = importlib.util.find_spec(module) is not None
        except ModuleNotFoundError:
            found = False
        (kept.append(str(entry)) if found else skipped.append((name, module)))
    up['nodes'] = kept

    def section(node: str) -> dict[str, Any]:
        return data.setdefault(node, {}).setdefault('ros__parameters', {})

    section('bench_drivers').update({'real_time_factor': float(rate), 'seed': int(seed), 'publish_clock': True})
    section('bench_recorder')['output'] = str(out / 'recording')
    for node, values in SIM_DRIVER_OVERRIDES.items():
        section(node).update(values)
    for node, values in (overrides or {}).items():
        section(node).update(values)
    out.mkdir(parents=True, exist_ok=True)
    path = out / 'params.yaml'
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path, skipped


def recording_summary(recording: Path) -> str:
    """A few lines on a recording: splits, messages and megabytes per topic, from its recording.yaml."""
    from brake_bench.recording.runlog import read_index

    try:
        index = read_index(recording)
    except BenchError as exc:
        return f'recording: {exc}'
    splits = index.get('splits', [])
    messages = sum(s['messages'] for s in splits)
    size = sum(s['bytes'] for s in splits)
    steps = index.get('steps', [])
    span = ((splits[-1]['last_ns'] - splits[0]['first_ns']) * 1e-9) if splits else 0.0
    return (
        f'recording: {recording}: {len(splits)} bags, {messages} messages, {size / 1e6:.1f} MB, '
        f'{span:.1f} s of bench time, {len(index.get("topics", {}))} topics, {len(steps)} steps indexed, '
        f'{"closed complete" if index.get("complete") else "NOT closed (killed?)"}'
    )


def step_message(message: str) -> str:
    """A controller message without its leading 'step N: ' (0-based) on a progress line that counts from 1."""
    return re.sub(r'^step \d+: ', '', message)


class BenchSession:
    """An rclpy node of its own (or the caller's) that drives and watches the controller."""

    def __init__(self, node: Any | None = None) -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node
        from rclpy.signals import SignalHandlerOptions

        from brake_bench_msgs.msg import BenchStatus, SquealEvent
        from brake_bench_ros import QOS_EVENTS, QOS_STATE, Topics

        self._own = node is None
        if self._own:
            if not rclpy.ok():
                from brake_bench_ros.dds import apply_dds_profile

                apply_dds_profile()  # the graph's own DDS settings: this client stays on the machine too
                rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)
            node = Node('brake_bench_session')
            self._executor = SingleThreadedExecutor()
            self._executor.add_node(node)
            self._spin = threading.Thread(target=self._spin_loop, name='session-spin', daemon=True)
            self._running = True
        self.node = node
        self._cond = threading.Condition()
        self.statuses: list[Any] = []
        self.squeals: dict[int, Any] = {}
        """Latest update of each microphone event that is (so far) a squeal in its own right, by event id."""
        self._subs = [
            node.create_subscription(BenchStatus, Topics.STATUS, self._on_status, QOS_STATE),
            node.create_subscription(SquealEvent, Topics.EVENTS, self._on_event, QOS_EVENTS),
        ]
        if self._own:
            self._spin.start()

    def _spin_loop(self) -> None:
        while self._running:
            self._executor.spin_once(timeout_sec=0.05)

    def _on_status(self, msg: Any) -> None:
        with self._cond:
            self.statuses.append(msg)
            self._cond.notify_all()

    def _on_event(self, msg: Any) -> None:
        with self._cond:
            if is_microphone_squeal(msg):
                self.squeals[msg.event_id] = msg
            else:  # a tone relabelled as a harmonic, or the accelerometer's
                self.squeals.pop(msg.event_id, None)

    def nodes_up(self, names: set[str]) -> set[str]:
        """Which of the names are nodes on the graph (for Graph.wait_ready)."""
        return names & set(self.node.get_node_names())

    def call(self, service: str, srv_type: Any, request: Any, timeout_s: float = 10.0) -> Any:
        """Call a service (async, waited on here); raises BenchFailedError when it is absent or silent."""
        from brake_bench_ros import ServiceCallError, call_service

        try:
            return call_service(self.node, service, srv_type, request, timeout_s)
        except ServiceCallError as exc:
            raise BenchFailedError(str(exc)) from exc

    def start(self, matrix: str, run_id: str, ready_timeout_s: float = 30.0) -> str:
        """Start a matrix, retrying while the controller says the bench is not ready yet; returns the run id."""
        from brake_bench_msgs.srv import StartRun

        deadline = time.monotonic() + ready_timeout_s
        while True:
            try:
                reply = self.call(
                    '/bench/start_run',
                    StartRun,
                    StartRun.Request(matrix=matrix, run_id=run_id),
                    timeout_s=max(5.0, ready_timeout_s),
                )
            except BenchFailedError as exc:
                domain = os.environ.get('ROS_DOMAIN_ID', '0')
                msg = (
                    f'{exc}: no bench controller answers on ROS domain {domain}; is `brake-bench up` running '
                    'there (same ROS_DOMAIN_ID, same machine or network)?'
                )
                raise BenchFailedError(msg) from exc
            if reply.accepted:
                return str(reply.run_id)
            if not reply.reason.startswith('bench not ready') or time.monotonic() > deadline:
                msg = f'the controller refused to start matrix {matrix!r}: {reply.reason}'
                raise BenchError(msg)
            time.sleep(0.25)

    def stop(self, reason: str) -> None:
        """Ask the controller to stop the run (always accepted)."""
        from brake_bench_msgs.srv import StopRun

        self.call('/bench/stop_run', StopRun, StopRun.Request(reason=reason))

    def wait_final(
        self,
        run_id: str,
        timeout_s: float,
        stop: threading.Event | None = None,
        alive: Callable[[], bool] | None = None,
        log: Callable[[str], None] | None = None,
    ) -> Any:
        """Follow /bench/status of run_id until DONE, STOPPED or FAULT; prints progress lines through log."""
        deadline = time.monotonic() + timeout_s
        seen = 0
        last_key: tuple[Any, ...] = ()
        last_line = 0.0
        wall0 = time.monotonic()
        while True:
            with self._cond:
                self._cond.wait(timeout=0.2)
                new = self.statuses[seen:]
                seen = len(self.statuses)
                squeals = len(self.squeals)
            for status in new:
                if status.run_id != run_id:
                    continue
                key = (status.step_index, status.state_name)
                now = time.monotonic()
                if log is not None and (key != last_key or now - last_line > 10.0):
                    elapsed = now - wall0
                    eta = (
                        f', ~{elapsed * (1.0 - status.progress) / status.progress:4.0f} s to go'
                        if 0.05 < status.progress < 1.0
                        else ''
                    )
                    log(
                        f'[{100 * status.progress:5.1f} %] step {status.step_index + 1}/{status.step_count}  '
                        f'{status.speed_setpoint_rpm:5.1f} rpm  {status.pressure_setpoint_bar:4.2f} bar  '
                        f'{status.state_name:<15} squeals so far: {squeals:3d}  '
                        f'(wall {elapsed:5.1f} s{eta})  {step_message(status.message)}'
                    )
                    last_key, last_line = key, now
                if status.state_name in FINAL_STATES:
                    return status
            if stop is not None and stop.is_set():
                self.stop('operator interrupt (Ctrl-C)')
                return None
            if alive is not None and not alive():
                msg = 'a node of the graph died during the run (see the node logs)'
                raise BenchFailedError(msg)
            if time.monotonic() > deadline:
                self.stop(f'timeout after {timeout_s:g} s')
                msg = f'run {run_id} did not finish within {timeout_s:g} s of wall time; stopped'
                raise BenchFailedError(msg)

    def run_matrix(
        self,
        matrix: str,
        run_id: str,
        timeout_s: float,
        stop: threading.Event | None = None,
        alive: Callable[[], bool] | None = None,
        log: Callable[[str], None] | None = None,
    ) -> Any:
        """Start a matrix and follow it to its end; returns the final BenchStatus (None if interrupted)."""
        run_id = self.start(matrix, run_id)
        if log is not None:
            log(f'run {run_id}: matrix {matrix!r} started')
        return self.wait_final(run_id, timeout_s, stop=stop, alive=alive, log=log)

    def close(self) -> None:
        """Destroy the subscriptions (and the own node and rclpy context, if this session made them)."""
        import rclpy

        for sub in self._subs:
            self.node.destroy_subscription(sub)
        if self._own:
            self._running = False
            self._spin.join(timeout=2.0)
            self._executor.shutdown(timeout_sec=1.0)
            self.node.destroy_node()
            rclpy.try_shutdown()
