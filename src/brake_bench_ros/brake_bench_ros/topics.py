"""Topic and service names of the bench graph and the QoS each uses, defined once for publishers and subscribers."""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy


class Topics:
    """Names of the bench's topics and services."""

    AUDIO = '/bench/audio'
    VIBRATION = '/bench/vibration'
    OPERATING_POINT = '/bench/operating_point'
    PRESSURE = '/bench/pressure'
    DISC_TEMPERATURE = '/bench/disc_temperature'
    STOP_NUMBER = '/bench/stop_number'
    """The dyno's stop number (std_msgs/UInt32), when the CAN map has one: brake applications are cut from it."""
    DIAGNOSTICS = '/diagnostics'
    CLOCK = '/clock'
    SET_SETPOINTS = '/bench/set_setpoints'
    PEAKS = '/bench/squeal/peaks'
    EVENTS = '/bench/squeal/events'
    CEA_PREDICTION = '/bench/cea/prediction'
    CEA_QUERY = '/bench/cea/query'
    STATUS = '/bench/status'
    START_RUN = '/bench/start_run'
    STOP_RUN = '/bench/stop_run'
    GET_STATUS = '/bench/get_status'


# Signal chunks: reliable with a deep queue, so a recorder or detector never loses a chunk at bench rates.
QOS_SIGNAL = QoSProfile(depth=200, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
# Events, peaks, predictions, operating point: reliable, moderate depth.
QOS_EVENTS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
# Bench status: the last one is kept for late joiners.
QOS_STATE = QoSProfile(
    depth=10,
    reliability=ReliabilityPolicy.RELIABLE,
    history=HistoryPolicy.KEEP_LAST,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)
