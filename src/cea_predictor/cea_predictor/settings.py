"""Settings of the cea_predictor node; the field names are its ROS parameters (config/bench.yaml)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from bench_config.settings import NodeSettings
from cea_predictor.conditions import LIMITS
from cea_predictor.errors import CeaError


@dataclass(frozen=True)
class PredictorSettings(NodeSettings):
    """Every tunable of the predictor node: which table (or model) it looks up, at which friction."""

    error = CeaError

    table_path: str = ''
    """CEA table file; "" = config/cea/tables/baseline.npz (swept at start-up if it is missing)."""
    model_path: str = ''
    """Brake model file; "" = the thesis brake. With no table_path, the default grid is swept on it."""
    mu: float = math.nan
    """Friction coefficient of the live predictions [-]; NaN = the table's default."""
    publish_stale: bool = False
    """Also predict for operating points flagged stale (else they are skipped)."""

    def __post_init__(self) -> None:
        low, high = LIMITS['mu']
        if not math.isnan(self.mu) and not low <= self.mu <= high:
            msg = f'parameter mu = {self.mu} is outside [{low}, {high}] (NaN = the table default)'
            raise CeaError(msg)
