"""Sim-to-real gap diagnosis: where CEA and bench disagree, which unmodelled effect explains it, how far it shrinks.

Judged on held-out runs, and validated blind on simulated campaigns (see docs/gap.md).
"""

from gap_diagnosis.comparison.matching import DEFAULT_TOLERANCE_REL, match
from gap_diagnosis.diagnosis import Diagnosis, DiagnosisConfig, diagnose
from gap_diagnosis.errors import GapError
from gap_diagnosis.inputs import MeasuredCampaign, read_campaign
from gap_diagnosis.prediction import CachedSolver, EffectInfo, SolveFn, UnstableModes, engine_solver

__all__ = [
    'DEFAULT_TOLERANCE_REL',
    'CachedSolver',
    'Diagnosis',
    'DiagnosisConfig',
    'EffectInfo',
    'GapError',
    'MeasuredCampaign',
    'SolveFn',
    'UnstableModes',
    'diagnose',
    'engine_solver',
    'match',
    'read_campaign',
]
