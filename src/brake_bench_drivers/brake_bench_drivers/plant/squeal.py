"""Limit cycles of the unstable modes: growth from the friction-noise floor to an amplitude set by the growth rate."""

from __future__ import annotations

import numpy as np

from brake_bench_drivers.plant.config import SquealConfig


class LimitCycles:
    """Normalised modal amplitudes a_k obeying da/dt = sigma a (1 - a^2 / A^2), A^2 = sigma / sigma_ref.

    A mode with sigma > 0 grows from the seed amplitude (kept up by broadband friction excitation)
    toward its limit cycle A, a larger growth rate giving a louder squeal; a stable mode decays at
    least at the configured minimum rate back to the seed. Integrated exactly for piecewise-constant
    sigma, so the result does not depend on the step.
    """

    def __init__(self, config: SquealConfig, n_modes: int) -> None:
        """Start every mode at the seed amplitude."""
        self.config = config
        self.amplitude = np.full(n_modes, config.seed_amplitude)

    def limit_amplitude(self, growth_per_s: np.ndarray) -> np.ndarray:
        """The limit-cycle amplitude A for each growth rate (0 where stable)."""
        c = self.config
        ratio = np.clip(growth_per_s, 0.0, None) / c.growth_reference_per_s
        return np.minimum(np.sqrt(ratio), c.max_amplitude)

    def step(self, growth_per_s: np.ndarray, dt_s: float) -> np.ndarray:
        """Advance all amplitudes by dt under the given growth rates [1/s]; return them."""
        c = self.config
        a = np.maximum(self.amplitude, c.seed_amplitude)
        sigma = np.asarray(growth_per_s, dtype=np.float64)
        limit = np.maximum(
            np.minimum(np.sqrt(np.maximum(sigma, 0.0) / c.growth_reference_per_s), c.max_amplitude), c.seed_amplitude
        )
        with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
            u = (a / limit) ** 2
            e = np.exp(np.minimum(2.0 * sigma * dt_s, 700.0))
            grown = limit * np.sqrt(u * e / (1.0 - u + u * e))
        decayed = np.maximum(a * np.exp(np.minimum(sigma, -c.min_decay_per_s) * dt_s), c.seed_amplitude)
        self.amplitude = np.where(sigma > 0.0, grown, decayed)
        return self.amplitude
