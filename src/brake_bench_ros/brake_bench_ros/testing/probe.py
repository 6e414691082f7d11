"""An rclpy node inside the test process that waits for, collects, publishes and calls, always with timeouts."""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Callable
from typing import Any

import rclpy
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, qos_profile_sensor_data

from brake_bench_ros import call_service

RELIABLE = QoSProfile(depth=1000)


def wait_until(check: Callable[[], bool], timeout: float, what: str) -> None:
    """Return once `check()` is true; TimeoutError naming `what` if it is not within `timeout` seconds.

    The timeout only bounds a hang: tests wait for the condition, never for a time.
    """
    deadline = time.monotonic() + timeout
    while not check():
        if time.monotonic() > deadline:
            msg = f'timed out after {timeout} s waiting for {what}'
            raise TimeoutError(msg)
        time.sleep(0.02)


class Collector:
    """Messages of one topic as they arrive, with waits on count or predicate."""

    def __init__(self) -> None:
        self.messages: list[Any] = []
        self.matched_publishers = 0
        self._cond = threading.Condition()

    def _on_matched(self, status: Any) -> None:
        with self._cond:
            self.matched_publishers = status.current_count
            self._cond.notify_all()

    def wait_matched(self, publishers: int = 1, timeout: float = 20.0) -> None:
        """Wait until this subscription is matched with that many publishers (DDS discovery done both ways)."""
        with self._cond:
            if not self._cond.wait_for(lambda: self.matched_publishers >= publishers, timeout=timeout):
                msg = f'subscription matched {self.matched_publishers} of {publishers} publishers within {timeout} s'
                raise TimeoutError(msg)

    def _on_message(self, msg: Any) -> None:
        with self._cond:
            self.messages.append(msg)
            self._cond.notify_all()

    def wait_for(self, predicate: Callable[[list[Any]], bool] | int, timeout: float = 10.0) -> list[Any]:
        """Wait until predicate(messages) holds (or that many messages arrived); raises TimeoutError."""
        check = (lambda msgs: len(msgs) >= predicate) if isinstance(predicate, int) else predicate
        with self._cond:
            if not self._cond.wait_for(lambda: check(self.messages), timeout=timeout):
                msg = f'condition not met within {timeout} s ({len(self.messages)} messages received)'
                raise TimeoutError(msg)
            return list(self.messages)

    def clear(self) -> None:
        """Forget the messages received so far."""
        with self._cond:
            self.messages.clear()


class RosProbe:
    """A test-side node spun in a background thread; one per test, so nothing it subscribed outlives the test."""

    def __init__(self, name: str = 'test_probe') -> None:
        self.node = Node(name)
        self.errors: list[BaseException] = []
        # One thread: a multi-threaded executor busy-loops on entities its mutually exclusive group holds back,
        # taking the GIL from the test thread (a 4 ms sleep then lasts 60 ms and publishing falls behind).
        self._executor = SingleThreadedExecutor()
        self._executor.add_node(self.node)
        self._publishers: dict[str, Any] = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, name=f'{name}-spin', daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        # A callback's exception surfaces in this thread; it must not stop the spinning every later wait depends on.
        while not self._stop.is_set() and self.node.context.ok():
            try:
                self._executor.spin_once(timeout_sec=0.1)
            except ExternalShutdownException:
                return
            except Exception as exc:
                self.errors.append(exc)
                print(f'probe {self.node.get_name()}: callback raised {exc!r}', file=sys.stderr)

    def close(self) -> None:
        """Stop spinning and destroy the node with every subscription, publisher and client it made."""
        self._stop.set()
        self._thread.join(timeout=5.0)
        self._executor.shutdown(timeout_sec=2.0)
        self.node.destroy_node()

    @staticmethod
    def _poll(check: Callable[[], bool], timeout: float, what: str) -> None:
        wait_until(check, timeout, what)

    def wait_for_node(self, name: str, timeout: float = 20.0) -> None:
        """Wait until a node of that name is on the graph."""
        self._poll(lambda: name in self.node.get_node_names(), timeout, f'node {name!r}')

    def wait_for_topic(self, topic: str, timeout: float = 20.0) -> None:
        """Wait until the topic has a publisher."""
        self._poll(lambda: self.node.count_publishers(topic) > 0, timeout, f'a publisher on {topic}')

    def wait_for_subscriber(self, topic: str, timeout: float = 20.0) -> None:
        """Wait until the topic has a subscriber (other than ours)."""
        self._poll(lambda: self.node.count_subscribers(topic) > 0, timeout, f'a subscriber on {topic}')

    def wait_for_service(self, service: str, srv_type: Any, timeout: float = 20.0) -> None:
        """Wait until the service is served."""
        client = self.node.create_client(srv_type, service)
        try:
            if not client.wait_for_service(timeout_sec=timeout):
                msg = f'timed out after {timeout} s waiting for service {service}'
                raise TimeoutError(msg)
        finally:
            self.node.destroy_client(client)

    def subscribe(
        self, topic: str, msg_type: Any, qos: QoSProfile | None = None, sensor_data: bool = False
    ) -> Collector:
        """Collect every message of a topic from now on."""
        collector = Collector()
        profile = qos_profile_sensor_data if sensor_data else (qos or RELIABLE)
        self.node.create_subscription(
            msg_type,
            topic,
            collector._on_message,
            profile,
            event_callbacks=SubscriptionEventCallbacks(matched=collector._on_matched),
        )
        return collector

    def collect(self, topic: str, msg_type: Any, n: int, timeout: float = 10.0) -> list[Any]:
        """Subscribe and return the first n messages."""
        return self.subscribe(topic, msg_type).wait_for(n, timeout)[:n]

    def _publisher(self, topic: str, msg_type: Any, qos: QoSProfile | None) -> Any:
        if topic not in self._publishers:
            self._publishers[topic] = self.node.create_publisher(msg_type, topic, qos or RELIABLE)
        return self._publishers[topic]

    def publish(self, topic: str, msg: Any, qos: QoSProfile | None = None) -> None:
        """Publish a message (the publisher is created once per topic)."""
        self._publisher(topic, type(msg), qos).publish(msg)

    def wait_publisher_matched(
        self, topic: str, msg_type: Any, qos: QoSProfile | None = None, subscribers: int = 1, timeout: float = 20.0
    ) -> None:
        """Create our publisher on the topic and wait until that many subscriptions are matched with it."""
        pub = self._publisher(topic, msg_type, qos)
        self._poll(
            lambda: pub.get_subscription_count() >= subscribers,
            timeout,
            f'{subscribers} matched subscription(s) on {topic}',
        )

    def call(self, service: str, srv_type: Any, request: Any, timeout: float = 10.0) -> Any:
        """Call a service and return its response; raises ServiceCallError (a TimeoutError)."""
        return call_service(self.node, service, srv_type, request, timeout)


def init_once(domain_id: int) -> None:
    """Initialise rclpy for the test process on its own domain."""
    if not rclpy.ok():
        rclpy.init(domain_id=domain_id)
