"""Squeal detector: STFT peaks, SPL and dB(A), squeal events (SAE J2521), live node and offline analysis.

The pure core (numpy/scipy, no rclpy) is what the node, the offline analysis and the tests all call:

    from squeal_detector import Chunk, Detector, DetectorSettings, detect_samples
    events = detect_samples(samples_pa, 20000.0).events
"""

from __future__ import annotations

from squeal_detector.detector import Chunk, Detection, Detector, FrameResult, detect, detect_samples
from squeal_detector.errors import DetectorError
from squeal_detector.events import EventState, EventUpdate, SquealEvent
from squeal_detector.operating_point import OperatingPoint
from squeal_detector.settings import DetectorSettings

__all__ = [
    'Chunk',
    'Detection',
    'Detector',
    'DetectorError',
    'DetectorSettings',
    'EventState',
    'EventUpdate',
    'FrameResult',
    'OperatingPoint',
    'SquealEvent',
    'detect',
    'detect_samples',
]
