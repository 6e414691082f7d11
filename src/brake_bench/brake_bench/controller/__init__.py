"""Bench controller core: the Fig. 5.1 sequencing state machine and the interlocks (no rclpy).

Test matrices are parsed by bench_config.matrix, the one parser of the format.
"""

from __future__ import annotations

from brake_bench.controller.interlocks import InterlockLimits, Interlocks
from brake_bench.controller.sequencer import SAFE, Measurement, Phase, Sequencer, Setpoints, StepRecord

__all__ = [
    'SAFE',
    'InterlockLimits',
    'Interlocks',
    'Measurement',
    'Phase',
    'Sequencer',
    'Setpoints',
    'StepRecord',
]
