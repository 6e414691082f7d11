"""Nothing on another host can discover or command the bench: the bench and a peer in network namespaces of their own.

The test makes two namespaces joined by a veth pair (no other interface, no route off the machine): the bench's
CAN driver runs in one, started by its colcon console script with none of the bench's DDS settings in its
environment (as a systemd unit that only sourced install/setup.bash would), so what protects it is what the node
runner applies. A plain rclpy peer in the other namespace, with a private /dev/shm as another host has, looks for
it by multicast and by naming the bench's address as a static peer. Controls make each negative meaningful: a
client beside the bench finds and commands it, and a bench started with an explicitly opened profile is found and
commanded from the peer's namespace.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

pytestmark = pytest.mark.dds

REPO = Path(__file__).resolve().parents[1]
PEER = Path(__file__).parent / 'nodes' / 'dds_peer.py'
VIEWER = Path(__file__).parent / 'nodes' / 'dds_viewer.py'
VIEWER_DOMAIN = 101
CAN_DRIVER = REPO / 'install' / 'brake_bench_drivers' / 'lib' / 'brake_bench_drivers' / 'can_driver'
WAIT_S = 12.0  # how long the peer looks for the bench (the controls find it well within this)
OPEN_PROFILE = """<?xml version="1.0" encoding="UTF-8"?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <participant profile_name="open" is_default_profile="true"><rtps/></participant>
</profiles>
"""


@dataclass(frozen=True)
class Namespaces:
    """Two network namespaces joined by a veth pair: the bench's and the peer's, with their addresses."""

    bench: str
    peer: str
    bench_ip: str
    peer_ip: str


def _ip(*args: str) -> None:
    subprocess.run(['ip', *args], check=True, capture_output=True, text=True, timeout=30)


def _cannot_make_namespaces() -> str:
    if shutil.which('ip') is None:
        return 'the ip command (iproute2) is not installed'
    if os.geteuid() != 0:
        return 'network namespaces need root'
    probe = f'bbprobe{os.getpid()}'
    made = subprocess.run(['ip', 'netns', 'add', probe], capture_output=True, text=True, check=False)
    if made.returncode != 0:
        return f'ip netns add failed: {made.stderr.strip()}'
    subprocess.run(['ip', 'netns', 'del', probe], capture_output=True, check=False)
    return ''


@pytest.fixture(scope='module')
def namespaces() -> Iterator[Namespaces]:
    """The two namespaces, deleted afterwards; skipped with the reason where they cannot be made."""
    reason = _cannot_make_namespaces()
    if reason:
        pytest.skip(f'cannot make network namespaces here: {reason}')
    if not CAN_DRIVER.exists():
        pytest.skip(f'{CAN_DRIVER} not built (make setup)')
    tag = os.getpid() % 100000
    ns = Namespaces(f'bb_bench_{tag}', f'bb_peer_{tag}', f'10.213.{tag % 250}.1', f'10.213.{tag % 250}.2')
    try:
        _ip('netns', 'add', ns.bench)
        _ip('netns', 'add', ns.peer)
        _ip(
            'link', 'add', f'bbb{tag}', 'netns', ns.bench, 'type', 'veth', 'peer', 'name', f'bbp{tag}', 'netns', ns.peer
        )
        for name, dev, addr in ((ns.bench, f'bbb{tag}', ns.bench_ip), (ns.peer, f'bbp{tag}', ns.peer_ip)):
            _ip('-n', name, 'addr', 'add', f'{addr}/24', 'dev', dev)
            _ip('-n', name, 'link', 'set', dev, 'up', 'multicast', 'on')
            _ip('-n', name, 'link', 'set', 'lo', 'up')
            _ip('-n', name, 'route', 'add', '224.0.0.0/4', 'dev', dev)  # discovery multicast stays on the veth
        yield ns
    finally:
        for name in (ns.bench, ns.peer):
            subprocess.run(['ip', 'netns', 'del', name], capture_output=True, check=False)


def _bare_env(**extra: str) -> dict[str, str]:
    """This session's environment without any of the bench's DDS settings (as install/setup.bash alone gives)."""
    env = {
        k: v
        for k, v in os.environ.items()
        if k not in {'FASTRTPS_DEFAULT_PROFILES_FILE', 'ROS_AUTOMATIC_DISCOVERY_RANGE', 'ROS_STATIC_PEERS'}
    }
    env.update(extra)
    return env


def _in_namespace(ns: str, command: list[str], private_shm: bool) -> list[str]:
    """The command run in namespace ns; with private_shm, on a /dev/shm of its own (another host shares none)."""
    if not private_shm:
        return ['ip', 'netns', 'exec', ns, *command]
    script = 'mount -t tmpfs -o size=64m bbshm /dev/shm && exec "$@"'
    return ['ip', 'netns', 'exec', ns, 'sh', '-c', script, 'sh', *command]


class Bench:
    """The CAN driver (virtual CAN bus) running in the bench namespace from its console script."""

    def __init__(self, ns: Namespaces, tmp_path: Path, env: dict[str, str], command: list[str] | None = None) -> None:
        self.log_path = tmp_path / f'bench_{len(list(tmp_path.glob("bench_*.log")))}.log'
        self._log = self.log_path.open('w')
        command = command or [
            str(CAN_DRIVER),
            '--ros-args',
            '-p',
            'interface:=virtual',
            '-p',
            f'channel:=bb{os.getpid()}',
        ]
        self.proc = subprocess.Popen(
            _in_namespace(ns.bench, command, private_shm=False),
            stdout=self._log,
            stderr=subprocess.STDOUT,
            env=env,
            start_new_session=True,
        )

    def close(self) -> str:
        """Stop the driver; returns its log."""
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._log.close()
        return self.log_path.read_text()


def _peer(ns: str, env: dict[str, str], private_shm: bool = True) -> dict[str, object]:
    """Run the peer in namespace ns; its JSON verdict."""
    command = [sys.executable, str(PEER), str(WAIT_S)]
    done = subprocess.run(
        _in_namespace(ns, command, private_shm),
        capture_output=True,
        text=True,
        env=env,
        timeout=WAIT_S + 60,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize('static_peers', [False, True], ids=['multicast', 'static_peer'])
def test_a_peer_on_another_host_cannot_discover_or_command_the_bench(
    namespaces: Namespaces, tmp_path: Path, static_peers: bool
) -> None:
    """The bench keeps to shared memory and loopback: the peer sees no node and cannot call set_setpoints."""
    bench = Bench(namespaces, tmp_path, _bare_env())
    try:
        local = _peer(namespaces.bench, _bare_env(), private_shm=False)
        assert local['service_found'] and local['accepted'], local  # beside the bench: found and commanded
        peer_env = _bare_env(ROS_AUTOMATIC_DISCOVERY_RANGE='SUBNET')
        if static_peers:
            peer_env['ROS_STATIC_PEERS'] = namespaces.bench_ip
        remote = _peer(namespaces.peer, peer_env)
    finally:
        log = bench.close()
    assert 'can_driver' in local['nodes'], (local, log)
    assert remote == {'nodes': [], 'service_found': False, 'accepted': None}, log


@pytest.mark.parametrize('discovery_range', ['SUBNET', 'LOCALHOST'])
def test_control_a_bench_without_the_profile_is_commanded_from_the_other_namespace(
    namespaces: Namespaces, tmp_path: Path, discovery_range: str
) -> None:
    """With the profile overridden to Fast DDS's defaults (an explicit choice) the peer finds and commands it.

    The namespaces carry discovery, so the test above would fail if the bench's profile let anything through;
    the LOCALHOST discovery range alone (what scripts/env.sh sets) does not stop a peer naming the bench's address.
    """
    opened = tmp_path / 'open.xml'
    opened.write_text(OPEN_PROFILE)
    env = _bare_env(FASTRTPS_DEFAULT_PROFILES_FILE=str(opened), ROS_AUTOMATIC_DISCOVERY_RANGE=discovery_range)
    bench = Bench(namespaces, tmp_path, env)
    peer_env = _bare_env(ROS_AUTOMATIC_DISCOVERY_RANGE='SUBNET')
    if discovery_range == 'LOCALHOST':
        peer_env['ROS_STATIC_PEERS'] = namespaces.bench_ip
    try:
        remote = _peer(namespaces.peer, peer_env)
    finally:
        log = bench.close()
    assert remote['service_found'] and remote['accepted'], (remote, log)
    assert 'setpoints now commanded by dds_peer' in log


def test_a_second_pc_views_through_the_relay_and_finds_nothing_to_command(
    namespaces: Namespaces, tmp_path: Path
) -> None:
    """The viewer relay republishes /diagnostics on the viewer domain over the LAN address; no service is there."""
    bench = Bench(namespaces, tmp_path, _bare_env())
    relay_command = [
        sys.executable,
        '-m',
        'brake_bench_ros.viewer_relay',
        '--ros-args',
        '-p',
        f'viewer_address:={namespaces.bench_ip}',
        '-p',
        f'viewer_domain_id:={VIEWER_DOMAIN}',
        '-p',
        "topics:=['/diagnostics=diagnostic_msgs/msg/DiagnosticArray']",
    ]
    relay = Bench(namespaces, tmp_path, _bare_env(), relay_command)
    try:
        viewer_env = _bare_env(ROS_DOMAIN_ID=str(VIEWER_DOMAIN), ROS_AUTOMATIC_DISCOVERY_RANGE='SUBNET')
        command = [sys.executable, str(VIEWER), str(WAIT_S * 2)]
        done = subprocess.run(
            _in_namespace(namespaces.peer, command, private_shm=True),
            capture_output=True,
            text=True,
            env=viewer_env,
            timeout=WAIT_S * 2 + 60,
            check=False,
        )
        remote = _peer(namespaces.peer, _bare_env(ROS_DOMAIN_ID=str(VIEWER_DOMAIN)))
    finally:
        relay_log = relay.close()
        bench_log = bench.close()
    assert done.returncode == 0, done.stderr
    seen = json.loads(done.stdout.strip().splitlines()[-1])
    assert 'can_driver: setpoints' in seen['statuses'], (seen, relay_log, bench_log)
    assert seen['nodes'] == ['bench_viewer'], seen
    assert seen['services'] == [], seen
    assert remote['service_found'] is False and remote['accepted'] is None, remote
    assert 'viewing only' in relay_log
