"""What a trial's truth explains of its gap beyond the best observation account (a second, stricter identifiability).

The issue's rule for stability-only effects is that a physics effect is named only where it explains the gap better
than what the bench hears does: a truth whose footprint the observation account already makes (a damping that
deletes the very modes the radiation threshold deletes) is not identifiable under that rule, however large its own
share. This measure says how much the truth adds on top of the diagnosis's best observation account, on all runs,
so that a validation can report identification on trials the rule lets be identified, beside the plain oracle share.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from gap_diagnosis.chain import OBSERVATION, chain_effects
from gap_diagnosis.comparison.metrics import run_stats
from gap_diagnosis.diagnosis import Diagnosis
from gap_diagnosis.fitting.grid import predictions
from gap_diagnosis.prediction import CachedSolver, InBand
from gap_diagnosis.selection import shares

MIN_BEYOND_OBSERVATION = 0.20
"""A truth that adds less than this share of what the observation account leaves is not identifiable beyond it.

The plain oracle's margin (`kinds.IDENTIFIABLE_SHARE`, `validate(identifiable_share=0.2)`): twice the 10 % of
the gap left that an effect fitted on top of the observation account must add, held out and down to its interval.
"""


def beyond_observation(d: Diagnosis, solver: CachedSolver, truth: Mapping[str, float]) -> float:
    """Share of the gap left by the best observation account that the truth removes on top of it (nan: none fitted).

    In sample, on the runs the diagnosis saw; the observation account at its all-runs value.
    """
    kinds = chain_effects()
    observed = next((c for c in d.ranked if c.name in kinds and kinds[c.name].kind == OBSERVATION), None)
    if observed is None or not truth:
        return math.nan
    tol = d.config.tolerance_rel
    campaign = d.campaign
    view = InBand(solver, d.band_hz, tol)
    base = run_stats(campaign, d.baseline_predictions, tol).sum(axis=0)
    fitted = observed.grid.effects_at(observed.full_index)

    def share(model: Mapping[str, float]) -> float:
        return float(shares(base, run_stats(campaign, predictions(campaign, view, model), tol).sum(axis=0)))

    alone = share(fitted)
    return (share({**fitted, **truth}) - alone) / max(1.0 - alone, 1e-9)


def identifiable_beyond(identifiable: bool, beyond: float) -> bool:
    """Identifiable by its own share and not made alike by the observation account (nan: no account was fitted)."""
    return identifiable and not beyond < MIN_BEYOND_OBSERVATION
