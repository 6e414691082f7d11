"""Test node: echoes every bench message type and answers every bench service from what the request carried.

Run as its own process so that the interface test crosses DDS between two processes.
"""

from __future__ import annotations

import sys

from rclpy.node import Node
from rclpy.qos import QoSProfile

from brake_bench_msgs import msg as bm
from brake_bench_msgs import srv as bs
from brake_bench_ros import run_node

MESSAGE_TYPES = (
    'SignalChunk',
    'OperatingPoint',
    'SpectrumPeaks',
    'SquealEvent',
    'UnstableMode',
    'CeaPrediction',
    'BenchStatus',
)


class InterfaceEcho(Node):
    """Republishes /echo_in/<Type> on /echo_out/<Type>; services answer with values taken from the request."""

    def __init__(self) -> None:
        super().__init__('interface_echo')
        qos = QoSProfile(depth=50)
        self._keep = []
        for name in MESSAGE_TYPES:
            msg_type = getattr(bm, name)
            pub = self.create_publisher(msg_type, f'/echo_out/{name}', qos)
            self._keep.append(self.create_subscription(msg_type, f'/echo_in/{name}', pub.publish, qos))
        self.create_service(bs.StartRun, '/echo/start_run', self._start_run)
        self.create_service(bs.StopRun, '/echo/stop_run', self._stop_run)
        self.create_service(bs.GetBenchStatus, '/echo/get_status', self._get_status)
        self.create_service(bs.SetSetpoints, '/echo/set_setpoints', self._set_setpoints)
        self.create_service(bs.QueryCea, '/echo/query_cea', self._query_cea)

    def _start_run(self, req: bs.StartRun.Request, res: bs.StartRun.Response) -> bs.StartRun.Response:
        res.accepted, res.reason, res.run_id = True, f'matrix={req.matrix}', req.run_id + '-echo'
        return res

    def _stop_run(self, req: bs.StopRun.Request, res: bs.StopRun.Response) -> bs.StopRun.Response:
        res.accepted, res.reason = True, req.reason
        return res

    def _get_status(
        self, _req: bs.GetBenchStatus.Request, res: bs.GetBenchStatus.Response
    ) -> bs.GetBenchStatus.Response:
        res.status = bm.BenchStatus(
            state=bm.BenchStatus.STATE_HOLDING,
            state_name='holding',
            step_index=3,
            step_count=12,
            progress=0.25,
            pressure_setpoint_bar=3.5,
        )
        return res

    def _set_setpoints(self, req: bs.SetSetpoints.Request, res: bs.SetSetpoints.Response) -> bs.SetSetpoints.Response:
        res.accepted, res.reason = False, f'pressure_bar={req.pressure_bar} speed_rpm={req.speed_rpm}'
        return res

    def _query_cea(self, req: bs.QueryCea.Request, res: bs.QueryCea.Response) -> bs.QueryCea.Response:
        res.accepted = True
        res.prediction = bm.CeaPrediction(
            pressure_bar=req.pressure_bar,
            speed_rpm=req.speed_rpm,
            disc_temperature_c=req.disc_temperature_c,
            mu=req.mu,
            table_id='echo',
            unstable_modes=[bm.UnstableMode(frequency_hz=3514.0, label='disc 5ND')],
        )
        return res


if __name__ == '__main__':
    sys.exit(run_node(InterfaceEcho))
