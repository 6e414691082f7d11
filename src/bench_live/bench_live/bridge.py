"""The Foxglove side of the bridge: a read-only WebSocket server (foxglove-sdk) and its channels; no rclpy.

Bench topics are relayed as the CDR bytes DDS delivered, under their ros2msg schema (the definitions rosbags
generates for the recorder's MCAP files), so Foxglove decodes them as it decodes a ROS 2 bag. The derived topics
are JSON (schemas in bench_live.channels) and a foxglove.RawImage. The server advertises no capability: clients
can subscribe, but cannot publish, call services or set parameters (the SDK refuses those requests itself).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import foxglove
from foxglove.channels import RawImageChannel
from foxglove.messages import RawImage, Timestamp

from bench_live.channels import SCHEMAS, SPECTROGRAM
from bench_live.errors import LiveError
from bench_live.spectrogram import SpectrogramImage

SERVER_NAME = 'brake bench (read-only)'


def ros2msg_schema(typestore: Any, type_name: str) -> foxglove.Schema:
    """The ros2msg schema of a ROS type: its definition followed by every type it uses, as rosbag2 stores it."""
    try:
        text, _ = typestore.generate_msgdef(type_name, ros_version=2)
    except Exception as exc:  # rosbags raises its own error types for unknown names
        msg = f'topics: unknown message type {type_name!r} ({exc})'
        raise LiveError(msg) from exc
    return foxglove.Schema(name=type_name, encoding='ros2msg', data=text.encode())


class FoxgloveBridge:
    """A Foxglove WebSocket server on host:port with the relayed and derived channels of the bench."""

    def __init__(self, host: str, port: int, relayed: Mapping[str, str], typestore: Any) -> None:
        self.context = foxglove.Context()
        self.relay_channels = {
            topic: foxglove.Channel(
                topic, schema=ros2msg_schema(typestore, type_name), message_encoding='cdr', context=self.context
            )
            for topic, type_name in relayed.items()
        }
        self.json_channels = {
            topic: foxglove.Channel(topic, schema=schema, message_encoding='json', context=self.context)
            for topic, schema in SCHEMAS.items()
        }
        self.image_channel = RawImageChannel(SPECTROGRAM, context=self.context)
        try:
            self.server = foxglove.start_server(
                name=SERVER_NAME, host=host, port=port, capabilities=[], context=self.context
            )
        except Exception as exc:  # the SDK raises RuntimeError-like errors of its own for bind failures
            msg = f'host/port: cannot listen on {host}:{port} ({exc})'
            raise LiveError(msg) from exc

    @property
    def port(self) -> int:
        """The TCP port the server listens on (the chosen one when port 0 was asked)."""
        return int(self.server.port)

    def wanted(self, topic: str) -> bool:
        """Whether any client subscribes to a topic (work for nobody is skipped)."""
        channel = self.relay_channels.get(topic) or self.json_channels.get(topic)
        if topic == SPECTROGRAM:
            return self.image_channel.has_sinks()
        return channel is not None and channel.has_sinks()

    def relay(self, topic: str, cdr: bytes, log_time_ns: int) -> None:
        """Pass a bench message on as its CDR bytes."""
        channel = self.relay_channels.get(topic)
        if channel is not None:
            channel.log(cdr, log_time=log_time_ns)

    def publish_json(self, topic: str, payload: dict[str, Any], log_time_ns: int) -> None:
        """Log a derived JSON message."""
        self.json_channels[topic].log(payload, log_time=log_time_ns)

    def publish_image(self, image: SpectrogramImage, log_time_ns: int) -> None:
        """Log the rolling spectrogram as an rgb8 RawImage stamped with its newest column's time."""
        self.image_channel.log(
            RawImage(
                timestamp=Timestamp.from_epoch_secs(max(image.t_end_s, 0.0)),
                frame_id='spectrogram',
                width=image.width,
                height=image.height,
                encoding='rgb8',
                step=3 * image.width,
                data=image.rgb,
            ),
            log_time=log_time_ns,
        )

    def close(self) -> None:
        """Stop the server and close every channel."""
        self.server.stop()
        for channel in (*self.relay_channels.values(), *self.json_channels.values()):
            channel.close()
        self.image_channel.close()
