"""Sim-to-real gap diagnosis: where CEA and bench disagree, which unmodelled effect explains it, how far it shrinks.

Judged on held-out runs, and validated blind on simulated campaigns (see docs/gap.md).
"""

from cea_predictor.gap.diagnose import Diagnosis, DiagnosisConfig, diagnose
from cea_predictor.gap.errors import GapError
from cea_predictor.gap.matching import DEFAULT_TOLERANCE_REL, match
from cea_predictor.gap.model import CachedSolver, EffectInfo, OperatingPoint, Prediction, SolveFn, engine_solver
from cea_predictor.gap.tables import Campaign, read_campaign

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
