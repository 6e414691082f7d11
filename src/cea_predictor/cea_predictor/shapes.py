"""Component mode shapes at the interface points: disc nodal-diameter modes, free-free pad beam and plate modes."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

# Free-free beam: beta*L and sigma of the first two bending modes (Blevins, Formulas for Natural Frequency).
_FREE_FREE = {1: (4.730040745, 0.982502215), 2: (7.853204624, 1.000777304)}


def free_free_beam(mode: int, xi: Array) -> tuple[Array, Array]:
    """Free-free beam bending mode `mode` (1, 2) at xi in [0, 1]: shape (mean square 1) and d/dxi of it."""
    bl, sigma = _FREE_FREE[mode]
    z = bl * xi
    shape = np.cosh(z) + np.cos(z) - sigma * (np.sinh(z) + np.sin(z))
    slope = bl * (np.sinh(z) - np.sin(z) - sigma * (np.cosh(z) + np.cos(z)))
    # Mean square over the beam of the unnormalised shape is 1 for these (sigma-normalised) modes only at the ends
    # scale, so normalise numerically on a fine grid.
    grid = np.linspace(0.0, 1.0, 2001)
    zg = bl * grid
    ref = np.cosh(zg) + np.cos(zg) - sigma * (np.sinh(zg) + np.sin(zg))
    scale = 1.0 / np.sqrt(np.mean(ref**2))
    return shape * scale, slope * scale


def free_free_beam_curvature(mode: int, xi: Array) -> Array:
    """Second derivative d^2/dxi^2 of free_free_beam's shape (same normalisation)."""
    bl, sigma = _FREE_FREE[mode]
    z = bl * xi
    grid = np.linspace(0.0, 1.0, 2001)
    zg = bl * grid
    ref = np.cosh(zg) + np.cos(zg) - sigma * (np.sinh(zg) + np.sin(zg))
    scale = 1.0 / np.sqrt(np.mean(ref**2))
    return scale * bl**2 * (np.cosh(z) - np.cos(z) - sigma * (np.sinh(z) - np.sin(z)))


def plate_twist(x: Array, y: Array, length: float, width: float) -> tuple[Array, Array]:
    """First torsion (twist) mode of a free plate, w ~ x*y, normalised to mean square 1: shape and d/dx."""
    scale = 3.0  # mean of (2x/L)^2 (2y/W)^2 over the plate is 1/9
    shape = scale * (2.0 * x / length) * (2.0 * y / width)
    slope = scale * (2.0 / length) * (2.0 * y / width)
    return shape, slope


def disc_nodal_diameter(n: int, theta: Array, radial: Array) -> tuple[Array, Array, Array, Array]:
    """Out-of-plane n-ND doublet at angle theta: cos shape, sin shape and their d/dtheta (radial factor applied)."""
    c = radial * np.cos(n * theta)
    s = radial * np.sin(n * theta)
    return c, s, -n * s, n * c
