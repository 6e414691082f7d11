"""The monitor's watcher counts /diagnostics heard only once every node publishing it has reported."""

from __future__ import annotations

import pytest

from brake_bench_ros.testing import wait_until

pytestmark = pytest.mark.dds


def test_diagnostics_wait_for_every_publishing_node(ros_context: None) -> None:
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from rclpy.node import Node

    from bench_live.nodes.watcher import BenchWatcher
    from bench_live.view import BenchState
    from brake_bench_ros import QOS_EVENTS, Topics

    fast, slow = Node('diag_fast'), Node('diag_slow')
    pubs = {n.get_name(): n.create_publisher(DiagnosticArray, Topics.DIAGNOSTICS, QOS_EVENTS) for n in (fast, slow)}

    def report(source: str) -> None:
        pubs[source].publish(DiagnosticArray(status=[DiagnosticStatus(name=f'{source}: inputs', message='fresh')]))

    with BenchWatcher(BenchState(), name='watcher_under_test') as watcher:
        try:
            wait_until(
                lambda: {'diag_fast', 'diag_slow'} <= set(watcher.silent_diagnostic_sources()), 20.0, 'both silent'
            )
            assert Topics.DIAGNOSTICS in watcher.unheard()

            wait_until(
                lambda: (report('diag_fast'), watcher.silent_diagnostic_sources() == ['diag_slow'])[1],
                20.0,
                'fast heard',
            )
            assert Topics.DIAGNOSTICS in watcher.unheard()

            wait_until(lambda: (report('diag_slow'), not watcher.silent_diagnostic_sources())[1], 20.0, 'both heard')
            assert Topics.DIAGNOSTICS not in watcher.unheard()
        finally:
            fast.destroy_node()
            slow.destroy_node()
