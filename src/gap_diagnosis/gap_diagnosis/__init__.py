"""Sim-to-real gap diagnosis: where CEA and bench disagree, which unmodelled effect explains it, how far it shrinks.

Judged on held-out runs, and validated blind on simulated campaigns (see docs/gap.md).
"""

from gap_diagnosis.comparison.matching import DEFAULT_TOLERANCE_REL, match
from gap_diagnosis.diagnosis import Diagnosis, DiagnosisConfig, diagnose
from gap_diagnosis.errors import GapError
from gap_diagnosis.inputs import Campaign, read_campaign
from gap_diagnosis.prediction import CachedSolver, EffectInfo, OperatingPoint, Prediction, SolveFn, engine_solver

__all__ = [
    'DEFAULT_TOLERANCE_REL',
    'CachedSolver',
    'Campaign',
    'Diagnosis',
    'DiagnosisConfig',
    'EffectInfo',
    'GapError',
    'OperatingPoint',
    'Prediction',
    'SolveFn',
    'diagnose',
    'engine_solver',
    'match',
    'read_campaign',
]
