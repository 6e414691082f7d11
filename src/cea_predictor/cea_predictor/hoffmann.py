"""Hoffmann's 2-DOF friction oscillator: the minimal mode-coupling model with a closed-form flutter threshold.

A unit mass on a moving belt, held by springs whose inclination couples its tangential (x) and normal (y)
motion, pressed on the belt through a contact spring k_c; friction mu * k_c * y acts on x (Hoffmann, Fischer,
Gaul, Schmidt, Wallaschek 2002). The engine's solvers and the clip cells of the brake model are checked on it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from cea_predictor.errors import CeaError


def stiffness(k11: float, k12: float, k22: float, k_contact: float, mu: float) -> NDArray[np.float64]:
    """Non-symmetric stiffness [[k11, k12 - mu k_c], [k12, k22 + k_c]] of the model (unit mass)."""
    return np.array([[k11, k12 - mu * k_contact], [k12, k22 + k_contact]], dtype=float)


def flutter_threshold(k11: float, k12: float, k22: float, k_contact: float) -> float:
    """Friction coefficient above which the two modes merge and one grows: ((a-d)^2/4 + b^2) / (b k_c).

    Args:
        k11: tangential spring stiffness (unit mass, so a squared frequency) [1/s^2].
        k12: tangential-normal coupling of the inclined springs [1/s^2].
        k22: normal spring stiffness [1/s^2].
        k_contact: contact stiffness on the normal coordinate [1/s^2].
    """
    if k12 * k_contact <= 0.0:
        msg = f'no flutter threshold: k12 * k_contact = {k12 * k_contact} must be > 0'
        raise CeaError(msg)
    a, d = k11, k22 + k_contact
    return ((a - d) ** 2 / 4.0 + k12**2) / (k12 * k_contact)


def eigenvalues(k11: float, k12: float, k22: float, k_contact: float, mu: float) -> NDArray[np.complex128]:
    """The two closed-form eigenvalues s (Im >= 0) of the undamped model: s^2 = -(a+d)/2 +- sqrt(disc)."""
    a, d, b = k11, k22 + k_contact, k12
    disc = complex((a - d) ** 2 / 4.0 + b * (b - mu * k_contact))
    s2 = np.array([-(a + d) / 2.0 + np.sqrt(disc), -(a + d) / 2.0 - np.sqrt(disc)])
    s = np.sqrt(s2.astype(complex))
    return np.where(s.imag < 0, -s, s)
