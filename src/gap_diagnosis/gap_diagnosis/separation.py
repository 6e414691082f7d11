"""Where the fitted models of candidates the data cannot tell apart disagree most: the points to measure next."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from cea_predictor.conditions import OperatingConditions
from gap_diagnosis.comparison.matching import match
from gap_diagnosis.prediction import InBand, UnstableModes
from gap_diagnosis.selection import CandidateResult

SEPARATING_PRESSURES_BAR = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0)
SEPARATING_SPEEDS_RPM = (20.0, 45.0, 80.0, 150.0)
SEPARATING_TEMPERATURES_C = (25.0, 60.0, 100.0, 150.0)


def separating_points(
    solver: InBand, group: Sequence[CandidateResult], tolerance_rel: float, top: int = 3
) -> list[dict[str, object]]:
    """Operating points where the fitted models of an indistinguishable group disagree most.

    Disagreement between two models at a point: modes one calls unstable that the other does not
    match within the tolerance, plus their matched pairs' normalised frequency difference.
    """
    models = [(c.name, c.grid.effects_at(c.full_index)) for c in group]
    found: list[tuple[float, dict[str, object]]] = []  # (disagreement, point)
    for p in SEPARATING_PRESSURES_BAR:
        for s in SEPARATING_SPEEDS_RPM:
            for t in SEPARATING_TEMPERATURES_C:
                point = OperatingConditions(pressure_bar=p, speed_rpm=s, disc_temperature_c=t)
                preds = [(n, solver(point, eff)) for n, eff in models]
                worst, what = 0.0, ''
                for i in range(len(preds)):
                    for j in range(i + 1, len(preds)):
                        (na, a), (nb, b) = preds[i], preds[j]
                        pi, mi = match(a.frequency_hz, b.frequency_hz, tolerance_rel)
                        d: float = (a.n - pi.size) + (b.n - pi.size)
                        if pi.size:
                            d += float(
                                np.sum(
                                    np.abs(b.frequency_hz[mi] - a.frequency_hz[pi])
                                    / (tolerance_rel * a.frequency_hz[pi])
                                )
                            )
                        if d > worst:
                            worst = d
                            what = f'{na}: {_modes_text(a)}; {nb}: {_modes_text(b)}'
                if worst > 0:
                    found.append(
                        (
                            round(worst, 3),
                            {
                                'pressure_bar': p,
                                'speed_rpm': s,
                                'disc_temperature_c': t,
                                'disagreement': round(worst, 3),
                                'predictions': what,
                            },
                        )
                    )
    found.sort(key=lambda x: -x[0])
    return [point for _, point in found[:top]]


def _modes_text(p: UnstableModes) -> str:
    if p.n == 0:
        return 'stable'
    return ', '.join(f'{f:.0f} Hz' for f in p.frequency_hz)
