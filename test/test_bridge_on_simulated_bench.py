"""The Foxglove bridge on the simulated bench running the demo matrix, seen by a real WebSocket client.

The client speaks the Foxglove WebSocket protocol (subprotocol foxglove.sdk.v1, the SDK's name for the same
protocol as foxglove.websocket.v1) with the `websockets` package, and decodes every message only from what the
server advertised: CDR through the advertised ros2msg text (rosbags), JSON against the advertised JSON schema,
the spectrogram through the advertised protobuf descriptor set (protobuf). Then it tries to publish and to call a
service: both refused, and nothing appears on the ROS graph.
"""

from __future__ import annotations

import asyncio
import base64
import json
import math
import re
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from bench_live import channels
from bench_live.settings import BridgeSettings
from bench_live.spectrogram import MARK_STRIP_PX
from brake_bench.testing.bench import simulated_bench
from brake_bench_ros.testing import wait_until

pytestmark = pytest.mark.dds

NODES = ('bench_drivers', 'squeal_detector', 'cea_predictor', 'bench_controller')
SUBPROTOCOL = 'foxglove.sdk.v1'
WANTED = (
    '/bench/status',
    '/bench/squeal/peaks',
    channels.CONTROLLER,
    channels.LEVELS,
    channels.OPERATING_POINT,
    channels.MODES,
    channels.SPECTROGRAM,
    channels.SPECTROGRAM_SCALE,
)


def wait_for_port(proc: Any, timeout_s: float = 60.0) -> int:
    """The port the bridge logged once it listens (it was asked for any free port)."""
    ports: list[int] = []

    def logged() -> bool:
        found = re.search(r'ws://127\.0\.0\.1:(\d+)', proc.log_text())
        if found:
            ports.append(int(found.group(1)))
        assert ports or proc.popen.poll() is None, f'the bridge exited {proc.popen.returncode}:\n{proc.log_text()}'
        return bool(ports)

    wait_until(logged, timeout_s, 'the bridge to say where it listens')
    return ports[0]


class Decoder:
    """Decodes a channel's messages from its advertisement alone, as a Foxglove client does."""

    def __init__(self, channel: dict[str, Any]) -> None:
        self.channel = channel
        encoding = channel['encoding']
        if encoding == 'cdr':
            from rosbags.typesys import Stores, get_types_from_msg, get_typestore

            assert channel['schemaEncoding'] == 'ros2msg'
            self.store = get_typestore(Stores.EMPTY)
            self.store.register(get_types_from_msg(channel['schema'], channel['schemaName']))
        elif encoding == 'json':
            assert channel['schemaEncoding'] == 'jsonschema'
            self.schema = json.loads(channel['schema'])
        elif encoding == 'protobuf':
            from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

            files = descriptor_pb2.FileDescriptorSet.FromString(base64.b64decode(channel['schema']))
            pool = descriptor_pool.DescriptorPool()
            for f in files.file:
                pool.Add(f)
            self.proto = message_factory.GetMessageClass(pool.FindMessageTypeByName(channel['schemaName']))
        else:
            pytest.fail(f'unexpected encoding {encoding!r} on {channel["topic"]}')

    def decode(self, payload: bytes) -> Any:
        """One message of the channel, JSON checked against its advertised schema."""
        encoding = self.channel['encoding']
        if encoding == 'cdr':
            return self.store.deserialize_cdr(payload, self.channel['schemaName'])
        if encoding == 'protobuf':
            return self.proto.FromString(payload)
        message = json.loads(payload)
        properties = self.schema['properties']
        assert set(message) <= set(properties), (self.channel['topic'], sorted(set(message) - set(properties)))
        kinds = {'number': (int, float), 'integer': int, 'string': str, 'boolean': bool, 'array': list}
        for key, value in message.items():
            expected = kinds.get(properties[key]['type'], object)
            assert isinstance(value, expected), (self.channel['topic'], key, value)
        return message


def drawn_image_before_marks(sequence: list[tuple[str, Any]]) -> Any | None:
    """The last spectrogram image with columns drawn that a scale message with the CEA's marks followed, or None."""
    image = None
    found = None
    for topic, message in sequence:
        if topic == channels.SPECTROGRAM:
            image = message
        elif topic == channels.SPECTROGRAM_SCALE and message['marks_hz'] and image is not None:
            pixels = np.frombuffer(image.data, dtype=np.uint8).reshape(image.height, image.width, 3)
            if np.count_nonzero(pixels[:, :-MARK_STRIP_PX].any(axis=2)) > image.height:
                found = image
    return found


def complete(got: dict[str, list[Any]], sequence: list[tuple[str, Any]]) -> bool:
    """Everything the test waits for has arrived (on a loaded machine the first marked images may be blank)."""
    status = [m for m in got.get('/bench/status', []) if m.run_id == 'live_demo']
    controller = [m for m in got.get(channels.CONTROLLER, []) if m['run_id'] == 'live_demo' and m['step'] >= 1]
    levels = [m for m in got.get(channels.LEVELS, []) if m['channel'] == 'audio' and 'overall_dba' in m]
    modes = [m for m in got.get(channels.MODES, []) if m['pairs']]
    marked = [m for m in got.get(channels.SPECTROGRAM_SCALE, []) if m['marks_hz']]
    heard = drawn_image_before_marks(sequence) is not None
    return bool(status and controller and levels and modes and marked and heard) and all(got.get(t) for t in WANTED)


async def watch(port: int, timeout_s: float) -> dict[str, Any]:
    """Connect, read the advertisement, subscribe, collect decoded messages, then try to publish and call."""
    import websockets

    out: dict[str, Any] = {'got': {}, 'refusals': [], 'sequence': []}
    async with websockets.connect(f'ws://127.0.0.1:{port}', subprotocols=[SUBPROTOCOL], max_size=None) as ws:
        out['subprotocol'] = ws.subprotocol
        channels_by_id: dict[int, dict[str, Any]] = {}
        deadline = time.monotonic() + timeout_s
        while not channels_by_id or len({c['topic'] for c in channels_by_id.values()} & set(WANTED)) < len(WANTED):
            message = json.loads(await asyncio.wait_for(ws.recv(), max(deadline - time.monotonic(), 0.1)))
            if message['op'] == 'serverInfo':
                out['server_info'] = message
            elif message['op'] == 'advertise':
                channels_by_id.update({c['id']: c for c in message['channels']})
        out['channels'] = {c['topic']: c for c in channels_by_id.values()}
        decoders = {cid: Decoder(c) for cid, c in channels_by_id.items()}
        subscriptions = {i: cid for i, cid in enumerate(channels_by_id)}
        wanted = [{'id': i, 'channelId': c} for i, c in subscriptions.items()]
        await ws.send(json.dumps({'op': 'subscribe', 'subscriptions': wanted}))
        got: dict[str, list[Any]] = out['got']
        while not complete(got, out['sequence']):
            remaining = deadline - time.monotonic()
            assert remaining > 0, f'missing after {timeout_s} s: {[t for t in WANTED if not got.get(t)]}'
            frame = await asyncio.wait_for(ws.recv(), remaining)
            if isinstance(frame, str):
                continue  # advertisements of channels that appear later, status messages
            assert frame[0] == 0x01, f'unexpected binary opcode {frame[0]}'
            subscription = int.from_bytes(frame[1:5], 'little')
            channel_id = subscriptions[subscription]
            topic = channels_by_id[channel_id]['topic']
            decoded = decoders[channel_id].decode(frame[13:])
            got.setdefault(topic, []).append(decoded)
            out['sequence'].append((topic, decoded))

        # A client trying to command the bench: advertise a topic, send on it, call a service.
        await ws.send(
            json.dumps(
                {
                    'op': 'advertise',
                    'channels': [
                        {'id': 7, 'topic': '/bench/status', 'encoding': 'cdr', 'schemaName': 'x', 'schema': ''},
                        {'id': 8, 'topic': '/bench/foxglove_says', 'encoding': 'json', 'schemaName': 'x'},
                    ],
                }
            )
        )
        await ws.send(bytes([0x01]) + (8).to_bytes(4, 'little') + b'{"pressure_bar": 9.0}')
        service_call = (1).to_bytes(4, 'little') + (1).to_bytes(4, 'little') + (4).to_bytes(4, 'little') + b'json'
        await ws.send(bytes([0x02]) + service_call + b'{"matrix": "demo"}')
        await ws.send(json.dumps({'op': 'setParameters', 'parameters': [{'name': 'port', 'value': 1}]}))
        while len(out['refusals']) < 4:
            frame = await asyncio.wait_for(ws.recv(), max(deadline - time.monotonic(), 5.0))
            if isinstance(frame, bytes):
                continue  # the subscribed data keeps coming
            message = json.loads(frame)
            if message['op'] in ('status', 'serviceCallFailure'):
                out['refusals'].append(message)
    return out


def test_the_bridge_serves_the_bench_read_only_to_a_foxglove_client(ros, nodes, repo_root: Path, tmp_path: Path):
    with simulated_bench(ros, tmp_path / 'bench', NODES, rate=2.0, config=repo_root / 'config' / 'bench.yaml') as (
        _graph,
        session,
    ):
        bridge = nodes.start(
            'bench_live.nodes.bridge',
            'bench_live_bridge',
            params={'port': 0, 'use_sim_time': True, 'db_min': 10.0, 'db_max': 90.0},
        )
        port = wait_for_port(bridge)
        session.start('demo', 'live_demo')
        seen = asyncio.run(watch(port, timeout_s=180.0))
        publishers_of_status = ros.node.get_publishers_info_by_topic('/bench/status')
        said = ros.node.get_publishers_info_by_topic('/bench/foxglove_says')
        bridge_publishes = {n for n, _ in ros.node.get_publisher_names_and_types_by_node('bench_live_bridge', '/')}
        bridge_services = {n for n, _ in ros.node.get_service_names_and_types_by_node('bench_live_bridge', '/')}
        session.stop('bridge test done')

    assert seen['subprotocol'] == SUBPROTOCOL
    assert seen['server_info']['capabilities'] == []  # no clientPublish, services, parameters, assets

    advertised = seen['channels']
    for topic, type_name in BridgeSettings().relayed().items():
        assert (advertised[topic]['encoding'], advertised[topic]['schemaName']) == ('cdr', type_name), topic
    assert 'string state_name' in advertised['/bench/status']['schema']
    assert 'MSG: std_msgs/Header' in advertised['/bench/status']['schema']
    for topic, schema in channels.SCHEMAS.items():
        assert json.loads(advertised[topic]['schema']) == schema, topic
    assert (advertised[channels.SPECTROGRAM]['encoding'], advertised[channels.SPECTROGRAM]['schemaName']) == (
        'protobuf',
        'foxglove.RawImage',
    )

    got = seen['got']
    status = next(m for m in got['/bench/status'] if m.run_id == 'live_demo')
    assert (status.matrix_name, status.step_count) == ('demo', 4)
    peaks = got['/bench/squeal/peaks'][-1]
    assert peaks.level_reference in ('20 uPa', '1 m/s^2')
    assert len(peaks.frequencies_hz) == len(peaks.levels_db)
    controller = next(m for m in got[channels.CONTROLLER] if m['run_id'] == 'live_demo' and m['step'] >= 1)
    assert controller['step_count'] == 4 and 0.0 <= controller['progress_percent'] <= 100.0
    levels = next(m for m in got[channels.LEVELS] if m['channel'] == 'audio' and 'overall_dba' in m)
    assert levels['reference'] == '20 uPa' and 20.0 < levels['overall_dba'] < 140.0
    op = got[channels.OPERATING_POINT][-1]
    assert 0.0 <= op['pressure_bar'] < 8.0 and 'speed_setpoint_rpm' in op
    pairs = next(m for m in got[channels.MODES] if m['pairs'])['pairs']
    assert all(p['growth_rate_per_s'] > 0.0 and p['predicted_hz'] > 0.0 for p in pairs)
    scale = got[channels.SPECTROGRAM_SCALE][-1]
    assert (scale['db_min'], scale['db_max'], scale['reference']) == (10.0, 90.0, '20 uPa')
    image = drawn_image_before_marks(seen['sequence'])  # an image a marked scale message followed
    assert image is not None
    assert image.encoding == 'rgb8' and image.height == 256 and image.step == 3 * image.width
    assert len(image.data) == image.step * image.height
    pixels = np.frombuffer(image.data, dtype=np.uint8).reshape(image.height, image.width, 3)
    spectrogram, strip = pixels[:, :-MARK_STRIP_PX], pixels[:, -MARK_STRIP_PX:]
    assert np.count_nonzero(spectrogram.any(axis=2)) > spectrogram.shape[0]  # the bench is heard: columns drawn
    assert (strip == 255).all(axis=2).any()  # the CEA's modes are marked in the strip
    assert math.isfinite(image.timestamp.seconds)

    refusals = seen['refusals']
    assert [r['level'] for r in refusals if r['op'] == 'status'] == [2, 2, 2]  # errors
    texts = ' | '.join(r['message'] for r in refusals)
    assert 'does not support clientPublish' in texts
    assert 'does not support services' in texts
    assert 'does not support parameters' in texts
    assert not said  # nothing published on the ROS graph in the client's name
    assert {i.node_name for i in publishers_of_status} == {'bench_controller'}
    assert bridge_publishes <= {'/rosout', '/parameter_events'}
    assert all('/bench_live_bridge/' in s for s in bridge_services)  # only rclpy's own parameter services
