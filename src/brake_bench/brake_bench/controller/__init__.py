"""Bench controller core: test matrices, the Fig. 5.1 sequencing state machine and the interlocks (no rclpy)."""

from __future__ import annotations

from brake_bench.controller.interlocks import InterlockLimits, Interlocks
from brake_bench.controller.matrix import PressureRamp, Step, StepTiming, TestMatrix, load_matrix, parse_matrix
from brake_bench.controller.sequencer import SAFE, Measurement, Phase, Sequencer, Setpoints, StepRecord

__all__ = [
    'SAFE',
    'InterlockLimits',
    'Interlocks',
    'Measurement',
    'Phase',
    'PressureRamp',
    'Sequencer',
    'Setpoints',
    'Step',
    'StepRecord',
    'StepTiming',
    'TestMatrix',
    'load_matrix',
    'parse_matrix',
]
