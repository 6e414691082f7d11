"""Pytest set-up for the whole workspace: DDS isolated per session, a probe node, nodes as processes."""

from __future__ import annotations

import itertools
import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from brake_bench_ros.dds import apply_dds_profile
from brake_bench_ros.testing import NodeLauncher, RosProbe, claim_domain_id

# Before anything touches DDS: a domain of this session's own, discovery kept on this machine.
os.environ['ROS_DOMAIN_ID'] = str(claim_domain_id())
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.pop('ROS_STATIC_PEERS', None)
apply_dds_profile()  # the bench's Fast DDS profile, as every node applies it (shared memory and loopback only)

REPO_ROOT = Path(__file__).resolve().parent
_PROBES = itertools.count()


@pytest.fixture(scope='session')
def repo_root() -> Path:
    """The workspace root (config/ lives here)."""
    return REPO_ROOT


@pytest.fixture(scope='session')
def ros_context() -> Iterator[None]:
    """Initialise rclpy once for the session, on this session's domain."""
    import rclpy

    from brake_bench_ros.testing.probe import init_once

    init_once(int(os.environ['ROS_DOMAIN_ID']))
    yield
    rclpy.try_shutdown()


@pytest.fixture
def ros(ros_context: None) -> Iterator[RosProbe]:
    """A probe node of this test's own, spinning in the background; destroyed after the test with all it made."""
    probe = RosProbe(f'test_probe_{os.getpid()}_{next(_PROBES)}')
    yield probe
    probe.close()


@pytest.fixture
def nodes(tmp_path: Path, request: pytest.FixtureRequest) -> Iterator[NodeLauncher]:
    """Start nodes as real processes; all are stopped after the test, and their logs shown if it failed."""
    launcher = NodeLauncher(tmp_path)
    yield launcher
    launcher.close()
    logs = launcher.logs()
    report = getattr(request.node, 'rep_call', None)
    if report is not None and report.failed:
        print(logs)


@pytest.hookimpl(wrapper=True, tryfirst=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo[None]):
    """Keep each phase's report on the test item, so fixtures can tell a failed test."""
    rep = yield
    setattr(item, f'rep_{rep.when}', rep)
    return rep
