"""The test probe keeps spinning when a callback raises, and forgets what it made when it is closed."""

from __future__ import annotations

import pytest

pytestmark = pytest.mark.dds


def test_a_raising_callback_is_kept_and_the_probe_spins_on(ros) -> None:
    """A callback's exception lands in probe.errors; messages published afterwards still arrive."""
    from std_msgs.msg import String

    def explode(_msg: String) -> None:
        raise RuntimeError('callback failed on purpose')

    ros.node.create_subscription(String, '/probe_test/boom', explode, 10)
    later = ros.subscribe('/probe_test/after', String)
    ros.wait_publisher_matched('/probe_test/boom', String)
    ros.wait_publisher_matched('/probe_test/after', String)
    ros.publish('/probe_test/boom', String(data='x'))
    ros.publish('/probe_test/after', String(data='still spinning'))
    assert [m.data for m in later.wait_for(1, timeout=10.0)] == ['still spinning']
    assert any('callback failed on purpose' in str(e) for e in ros.errors)


def test_a_closed_probe_leaves_no_subscription_behind(ros_context: None) -> None:
    """After close() the topic has no subscriber of the probe's any more (nothing keeps receiving)."""
    from std_msgs.msg import String

    from brake_bench_ros.testing import RosProbe

    first, watcher = RosProbe('probe_test_first'), RosProbe('probe_test_watcher')
    try:
        first.subscribe('/probe_test/leak', String)
        watcher.wait_publisher_matched('/probe_test/leak', String)
        first.close()
        watcher._poll(
            lambda: watcher.node.count_subscribers('/probe_test/leak') == 0,
            10.0,
            'the closed probe to leave /probe_test/leak',
        )
    finally:
        watcher.close()
