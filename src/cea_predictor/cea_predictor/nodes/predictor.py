"""The predictor node: CEA table lookups at the bench's operating point (/bench/cea/prediction, /bench/cea/query).

Parameters: the fields of cea_predictor.settings.PredictorSettings (config/bench.yaml, section cea_predictor).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from rclpy.node import Node

from brake_bench_msgs.msg import CeaPrediction, OperatingPoint, UnstableMode
from brake_bench_msgs.srv import QueryCea
from brake_bench_ros.messages import copy_fields
from brake_bench_ros.parameters import declare_settings
from brake_bench_ros.runner import run_node
from brake_bench_ros.topics import QOS_EVENTS, Topics
from cea_predictor.conditions import LIMITS
from cea_predictor.errors import CeaError
from cea_predictor.grid import DEFAULT_AXES, default_table_path
from cea_predictor.settings import PredictorSettings
from cea_predictor.table import CeaTable, Prediction, sweep


def check_query(pressure_bar: float, speed_rpm: float, disc_temperature_c: float, mu: float) -> str:
    """Why a query is refused ('' when it is fine): NaN/inf or outside the model's range, naming the field."""
    for name, value in (
        ('pressure_bar', pressure_bar),
        ('speed_rpm', speed_rpm),
        ('disc_temperature_c', disc_temperature_c),
        ('mu', mu),
    ):
        if name == 'mu' and math.isnan(value):
            continue  # NaN mu = the table's default
        if not math.isfinite(value):
            return f'{name} = {value} is not a finite number'
        low, high = LIMITS[name]
        if not low <= value <= high:
            return f'{name} = {value} is outside [{low}, {high}]'
    return ''


def to_msg(pred: Prediction, stamp: object | None = None) -> CeaPrediction:
    """A Prediction as a CeaPrediction message (unstable modes only)."""
    msg = CeaPrediction()
    if stamp is not None:
        msg.header.stamp = stamp
    copy_fields(
        msg,
        pred,
        ('pressure_bar', 'speed_rpm', 'disc_temperature_c', 'mu', 'table_id', 'grid_distance', 'outside_grid'),
    )
    msg.unstable_modes = [
        UnstableMode(
            frequency_hz=m.frequency_hz,
            real_part_per_s=m.real_part_per_s,
            damping_ratio=m.damping_ratio,
            label=m.label,
            disc_participation=m.disc_participation,
        )
        for m in pred.unstable
    ]
    return msg


class PredictorNode(Node):
    """Looks the CEA table up at each operating point and on request."""

    def __init__(self) -> None:
        super().__init__('cea_predictor')
        self.settings = declare_settings(self, PredictorSettings)
        self.mu = self.settings.mu
        self.publish_stale = self.settings.publish_stale
        self.table = self._load(self.settings.table_path, self.settings.model_path)
        self.get_logger().info(
            f'CEA table {self.table.table_id}: grid {self.table.shape[:4]}, {self.table.shape[4]} modes per point'
        )
        self.stale_skipped = 0
        self.released_skipped = 0
        """Operating points below the model's lowest pressure (brake released) skipped without a warning."""
        self._warned_field = ''
        self.pub = self.create_publisher(CeaPrediction, Topics.CEA_PREDICTION, QOS_EVENTS)
        self.create_subscription(OperatingPoint, Topics.OPERATING_POINT, self._on_operating_point, QOS_EVENTS)
        self.create_service(QueryCea, Topics.CEA_QUERY, self._on_query)

    def _load(self, path_text: str, model_text: str = '') -> CeaTable:
        if model_text and not path_text:
            from cea_predictor.model import BrakeModel

            self.get_logger().info(f'sweeping the default grid on the brake model {model_text}')
            return sweep(DEFAULT_AXES, model=BrakeModel.load(model_text))
        path = Path(path_text) if path_text else default_table_path()
        if path.is_file():
            return CeaTable.load(path)
        if path_text:
            msg = f'table_path {path} does not exist'
            raise CeaError(msg)
        self.get_logger().warning(f'{path} missing: sweeping the default grid now (brake-bench cea sweep saves it)')
        return sweep(DEFAULT_AXES)

    def _on_operating_point(self, msg: OperatingPoint) -> None:
        if msg.stale and not self.publish_stale:
            self.stale_skipped += 1
            return
        if math.isfinite(msg.pressure_bar) and msg.pressure_bar < LIMITS['pressure_bar'][0]:
            self.released_skipped += 1  # a released brake (the bench idling) has no squeal to predict: no warning
            return
        reason = check_query(msg.pressure_bar, msg.speed_rpm, msg.disc_temperature_c, self.mu)
        if reason:
            field = reason.split(' ', 1)[0]
            if field != self._warned_field:  # once per kind of problem, not every few seconds while it lasts
                self.get_logger().warning(f'operating point not predicted: {reason}')
                self._warned_field = field
            return
        self._warned_field = ''
        pred = self.table.lookup(msg.pressure_bar, msg.speed_rpm, msg.disc_temperature_c, self.mu, unstable_only=True)
        self.pub.publish(to_msg(pred, msg.header.stamp))

    def _on_query(self, request: QueryCea.Request, response: QueryCea.Response) -> QueryCea.Response:
        reason = check_query(request.pressure_bar, request.speed_rpm, request.disc_temperature_c, request.mu)
        if reason:
            response.accepted = False
            response.reason = reason
            return response
        pred = self.table.lookup(
            request.pressure_bar, request.speed_rpm, request.disc_temperature_c, request.mu, unstable_only=True
        )
        response.accepted = True
        response.reason = 'outside the table grid: not extrapolated' if pred.outside_grid else ''
        response.prediction = to_msg(pred, self.get_clock().now().to_msg())
        return response


def main(args: list[str] | None = None) -> int:
    """Run the predictor node until SIGINT/SIGTERM."""
    return run_node(PredictorNode, args, name='cea_predictor')


if __name__ == '__main__':
    sys.exit(main())
