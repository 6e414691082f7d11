"""The callback guard: a node whose callbacks raise answers refusals, logs one line each, and keeps running."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

pytestmark = pytest.mark.dds

_NODE = textwrap.dedent("""
    import sys

    from rclpy.node import Node
    from std_msgs.msg import String

    from brake_bench_msgs.srv import GetBenchStatus, StartRun
    from brake_bench_ros import run_node


    class Fragile(Node):
        def __init__(self):
            super().__init__('fragile')
            self.create_service(StartRun, '/fragile/start', self._start)
            self.create_service(GetBenchStatus, '/fragile/status', self._status)
            self.create_subscription(String, '/fragile/in', self._on_text, 10)
            self.echo = self.create_publisher(String, '/fragile/out', 10)
            self.errors = []

        def _start(self, request, response):
            if request.matrix == 'ok':
                response.accepted = True
                return response
            open('x' * int(request.matrix))  # OSError: File name too long
            return response

        def _status(self, request, response):
            raise UnicodeDecodeError('utf-8', b'\\xff', 0, 1, 'invalid start byte')

        def _on_text(self, msg):
            if msg.data == 'boom':
                raise ValueError('a subscription callback that fails')
            self.echo.publish(String(data='echo ' + msg.data))

        def on_callback_error(self, where, exc):
            self.get_logger().warning(f'hook saw {where}: {type(exc).__name__}')


    sys.exit(run_node(Fragile, name='fragile'))
""")


def test_exceptions_in_callbacks_become_refusals_and_the_node_lives(ros, tmp_path: Path) -> None:
    """A raising service answers accepted=False naming the error; a raising subscription drops one message."""
    from std_msgs.msg import String

    from brake_bench_msgs.srv import GetBenchStatus, StartRun

    script = tmp_path / 'fragile.py'
    script.write_text(_NODE)
    log = (tmp_path / 'fragile.log').open('w')
    proc = subprocess.Popen([sys.executable, str(script)], stdout=log, stderr=subprocess.STDOUT)
    try:
        ros.wait_for_service('/fragile/start', StartRun, timeout=30)
        for _ in range(3):
            reply = ros.call('/fragile/start', StartRun, StartRun.Request(matrix='5000'))
            assert not reply.accepted
            assert reply.reason.startswith('/fragile/start: request not handled, internal error (OSError:')
            assert 'File name too long' in reply.reason
            assert len(reply.reason) <= 300
        assert ros.call('/fragile/start', StartRun, StartRun.Request(matrix='ok')).accepted
        status = ros.call('/fragile/status', GetBenchStatus, GetBenchStatus.Request())
        assert status.status.state == 0  # a default response: the caller is answered, not left waiting

        out = ros.subscribe('/fragile/out', String)
        out.wait_matched(timeout=30)
        ros.wait_publisher_matched('/fragile/in', String, timeout=30)
        for text in ('boom', 'after'):
            ros.publish('/fragile/in', String(data=text))
        out.wait_for(lambda m: any(x.data == 'echo after' for x in m), timeout=30)
        assert proc.poll() is None
    finally:
        proc.terminate()
        code = proc.wait(timeout=30)
        log.close()
    text = (tmp_path / 'fragile.log').read_text()
    assert code == 0, text
    assert text.count('service /fragile/start: callback failed (OSError') == 1  # later failures counted, not logged
    assert 'subscription /fragile/in: callback failed (ValueError: a subscription callback that fails)' in text
    assert 'hook saw service /fragile/status: UnicodeDecodeError' in text
    assert 'Traceback' not in text
