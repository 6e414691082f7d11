"""The callback guard of every node: an unexpected exception becomes a refusal and a log line, never a dead node.

rclpy lets an exception in a service, subscription or timer callback escape the executor, which ends the spin
loop and the node with it (one malformed request then stops the bench). `guard_node` wraps each callback of a
node once: a service answers with `accepted = False` and a reason naming the service and the exception (when its
response has those fields; else the default response), whatever it raised; a subscription or timer callback drops
that call, except for a BenchError, which a node raises on purpose to end through run_node with its exit code (the
player when a playback failed). Each
failure is logged on one line (the first of a callback at once, later ones at most every 5 s, with a count). A
node may define `on_callback_error(where, exc)` to react (the controller faults an active run).

`run_node` calls it after the node is built and after every executor step, so entities a node creates later
(the recorder subscribes as topics appear) are wrapped before their first callback runs.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable
from typing import Any

from rclpy.node import Node

from bench_config.errors import BenchError

_GUARDED = '_brake_bench_guarded'
REASON_CHARS = 200
LOG_EVERY_S = 5.0


def _describe(exc: BaseException) -> str:
    """`Type: message`, cut to REASON_CHARS (a message may hold a long input; never all of it)."""
    text = f'{type(exc).__name__}: {exc}'
    return text if len(text) <= REASON_CHARS else text[: REASON_CHARS - 3] + '...'


class _Failures:
    """Counts a callback's failures and says when to log the next one."""

    def __init__(self) -> None:
        self.count = 0
        self._logged_at = -LOG_EVERY_S

    def note(self) -> bool:
        """Count one failure; True when it should be logged."""
        self.count += 1
        now = time.monotonic()
        if self.count == 1 or now - self._logged_at >= LOG_EVERY_S:
            self._logged_at = now
            return True
        return False


def _report(node: Node, where: str, exc: Exception, failures: _Failures) -> None:
    if failures.note():
        node.get_logger().error(f'{where}: callback failed ({_describe(exc)}); {failures.count} failure(s) so far')
    hook = getattr(node, 'on_callback_error', None)
    if callable(hook):
        try:
            hook(where, exc)
        except Exception as inner:  # the hook must not undo the guard
            node.get_logger().error(f'{where}: on_callback_error failed ({_describe(inner)})')


def guard_service(node: Node, name: str, callback: Callable[[Any, Any], Any]) -> Callable[[Any, Any], Any]:
    """Wrap a service callback: an exception answers a refusal naming the service and the exception."""
    failures = _Failures()
    where = f'service {name}'

    @functools.wraps(callback)
    def guarded(request: Any, response: Any) -> Any:
        try:
            return callback(request, response)
        except Exception as exc:
            _report(node, where, exc, failures)
            if hasattr(response, 'accepted'):
                response.accepted = False
            if hasattr(response, 'reason'):
                response.reason = f'{name}: request not handled, internal error ({_describe(exc)})'
            return response

    setattr(guarded, _GUARDED, True)
    return guarded


def guard_callback(node: Node, where: str, callback: Callable[..., Any]) -> Callable[..., Any]:
    """Wrap a subscription or timer callback: an exception drops that one call (a BenchError ends the node)."""
    failures = _Failures()

    @functools.wraps(callback)
    def guarded(*args: Any) -> Any:
        try:
            return callback(*args)
        except BenchError:
            raise
        except Exception as exc:
            _report(node, where, exc, failures)
            return None

    setattr(guarded, _GUARDED, True)
    return guarded


def _name(callback: object) -> str:
    return str(getattr(callback, '__qualname__', type(callback).__name__))


def _is_guarded(callback: object) -> bool:
    return bool(getattr(callback, _GUARDED, False))


def guard_node(node: Node) -> int:
    """Wrap every service, subscription and timer callback of the node not wrapped yet; returns how many it wrapped."""
    wrapped = 0
    for srv in node.services:
        if not _is_guarded(srv.callback):
            srv.callback = guard_service(node, srv.srv_name, srv.callback)
            wrapped += 1
    for sub in node.subscriptions:
        if not _is_guarded(sub.callback):
            sub.callback = guard_callback(node, f'subscription {sub.topic_name}', sub.callback)
            wrapped += 1
    for timer in node.timers:
        if timer.callback is not None and not _is_guarded(timer.callback):
            timer.callback = guard_callback(node, f'timer {_name(timer.callback)}', timer.callback)
            wrapped += 1
    return wrapped
