"""Hoffmann's 2-DOF model: the solvers against its closed form, its flutter threshold, mode coupling."""

from __future__ import annotations

import numpy as np
import pytest

from cea_predictor import hoffmann, qep
from cea_predictor.errors import CeaError

# Nobari's normalisation of Hoffmann's model (thesis eq. after 2.14): s^2 = -2 +- sqrt(1 - 4 mu / 3), mu* = 0.75.
K11, K12, K22, KC = 2.0, 1.0, 2.0 / 3.0, 4.0 / 3.0


def test_threshold_closed_form_is_three_quarters() -> None:
    """The closed-form threshold of the thesis's example is mu = 0.75."""
    assert hoffmann.flutter_threshold(K11, K12, K22, KC) == pytest.approx(0.75)


@pytest.mark.parametrize('mu', [0.0, 0.3, 0.74, 0.76, 1.2])
def test_exact_solver_matches_closed_form(mu: float) -> None:
    """The state-space solver reproduces s^2 = -2 +- sqrt(1 - 4 mu / 3)."""
    K = hoffmann.stiffness(K11, K12, K22, KC, mu)
    values, _ = qep.solve_exact(np.eye(2), np.zeros((2, 2)), K)
    s2 = -2.0 + np.array([1, -1]) * np.sqrt(complex(1.0 - 4.0 * mu / 3.0))
    expected = np.sqrt(s2)
    expected = np.where(expected.imag < 0, -expected, expected)
    np.testing.assert_allclose(np.sort_complex(values), np.sort_complex(expected), atol=1e-12)
    np.testing.assert_allclose(
        np.sort_complex(values), np.sort_complex(hoffmann.eigenvalues(K11, K12, K22, KC, mu)), atol=1e-12
    )


def test_flutter_sets_in_at_threshold() -> None:
    """Below mu* both real parts are zero; above it one grows and the frequencies have merged."""
    below, _ = qep.solve_modal(hoffmann.stiffness(K11, K12, K22, KC, 0.749))
    above, _ = qep.solve_modal(hoffmann.stiffness(K11, K12, K22, KC, 0.751))
    assert np.max(np.abs(below.real)) < 1e-9
    assert np.max(above.real) > 1e-3
    assert above.imag[0] == pytest.approx(above.imag[1], rel=1e-9)
    assert above.real[0] == pytest.approx(-above.real[1], rel=1e-9)


@pytest.mark.parametrize('k12', [0.3, 0.8, 1.5])
def test_numerical_threshold_matches_formula(k12: float) -> None:
    """Bisection on the solver's largest real part finds the closed-form threshold for other parameters."""
    k11, k22, kc = 3.0, 1.5, 1.0
    lo, hi = 0.0, 20.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        s, _ = qep.solve_modal(hoffmann.stiffness(k11, k12, k22, kc, mid))
        lo, hi = (mid, hi) if s.real.max() < 1e-7 else (lo, mid)
    assert hi == pytest.approx(hoffmann.flutter_threshold(k11, k12, k22, kc), rel=1e-4)


def test_no_threshold_without_coupling() -> None:
    """Without the inclined-spring coupling there is no mode coupling, and the formula refuses."""
    with pytest.raises(CeaError, match='k12'):
        hoffmann.flutter_threshold(2.0, 0.0, 1.0, 1.0)


def test_modal_solver_matches_exact_with_damping() -> None:
    """The modal-cluster solver equals the state-space solver up to its second-order error (|C_ij| / dw)^2."""
    rng = np.random.default_rng(3)
    n = 12
    K = np.diag(np.linspace(1.0, 4.0, n) ** 2 * 1e6) + 2e3 * rng.standard_normal((n, n))
    K[0, 1] += 5e4  # a near-degenerate pair coupled non-symmetrically
    C = 0.5 * rng.standard_normal((n, n))
    C = C - C.T + np.diag(np.full(n, 0.8))  # gyroscopic (skew) plus damping
    s_exact, _ = qep.solve_exact(np.eye(n), C, K)
    s_modal, _ = qep.solve_modal(K, C)
    np.testing.assert_allclose(np.sort(s_modal.imag), np.sort(s_exact.imag), rtol=1e-5)
    np.testing.assert_allclose(np.sort(s_modal.real), np.sort(s_exact.real), atol=5e-3)
