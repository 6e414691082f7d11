"""Calling a service from a node that an executor spins in another thread, with one timeout for all of it."""

from __future__ import annotations

import threading
from typing import Any

from rclpy.node import Node


class ServiceCallError(TimeoutError):
    """The service was not available, or did not answer, within the timeout (the message names it)."""


def call_service(node: Node, service: str, srv_type: Any, request: Any, timeout_s: float = 10.0) -> Any:
    """Call `service` and wait for its response; the node must be spun elsewhere (a background executor)."""
    client = node.create_client(srv_type, service)
    try:
        if not client.wait_for_service(timeout_sec=timeout_s):
            msg = f'service {service} not available within {timeout_s:g} s'
            raise ServiceCallError(msg)
        future = client.call_async(request)
        done = threading.Event()
        future.add_done_callback(lambda _f: done.set())
        if not done.wait(timeout_s):
            msg = f'service {service} did not answer within {timeout_s:g} s'
            raise ServiceCallError(msg)
        return future.result()
    finally:
        node.destroy_client(client)
