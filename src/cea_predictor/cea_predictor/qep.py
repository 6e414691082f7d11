"""Quadratic eigenvalue problem (s^2 M + s C + K) x = 0 with non-symmetric K: exact and modal-cluster solvers.

Both solvers return, for an n-DOF system, the n eigenvalues with non-negative imaginary part (one per mode; the
other n are their complex conjugates) and the matching right eigenvectors in the original coordinates.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from cea_predictor.errors import CeaError

Array = NDArray[np.float64]
CArray = NDArray[np.complex128]


def _upper_half(values: CArray, vectors: CArray, n: int) -> tuple[CArray, CArray]:
    """Keep the n eigenvalues of largest imaginary part (the upper half plane) of a 2n state-space spectrum."""
    order = np.argsort(-values.imag, kind='stable')[:n]
    return values[order], vectors[:, order]


def state_matrix(M: Array, C: Array, K: Array) -> Array:
    """The QEP's first-order (state-space) matrix [[0, I], [-M^-1 K, -M^-1 C]] (2n x 2n)."""
    n = K.shape[0]
    Minv = np.linalg.inv(M)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -Minv @ K
    A[n:, n:] = -Minv @ C
    return A


def solve_exact(M: Array, C: Array, K: Array) -> tuple[CArray, CArray]:
    """Solve the QEP exactly through its first-order (state-space) form; the reference for the faster solver.

    Args:
        M: mass matrix (n x n), symmetric positive definite.
        C: damping plus gyroscopic matrix (n x n).
        K: stiffness matrix (n x n), non-symmetric with friction.

    Returns:
        (eigenvalues, eigenvectors): n eigenvalues [1/s] with Im >= 0, and n x n right eigenvectors (displacement part).
    """
    n = K.shape[0]
    values, vectors = np.linalg.eig(state_matrix(M, C, K))
    return _upper_half(values, vectors[:n, :], n)


def exact_eigenvalues(M: Array, C: Array, K: Array) -> CArray:
    """The n eigenvalues of `solve_exact` (Im >= 0, in its order) without its eigenvectors: 2-3x faster.

    LAPACK's eigenvalues do not depend on whether eigenvectors are asked for (the same Hessenberg QR
    iteration), so these are the numbers `solve_exact` returns.
    """
    n = K.shape[0]
    values = np.linalg.eigvals(state_matrix(M, C, K)).astype(np.complex128)
    return values[np.argsort(-values.imag, kind='stable')[:n]]


def qep_vectors(M: Array, C: Array, K: Array, values: CArray) -> CArray:
    """Right eigenvectors (n x k, unit norm) of the QEP at known eigenvalues, by inverse iteration.

    One step of (s^2 M + s C + K) x = b per eigenvalue s from a fixed random start, all eigenvalues in one
    stacked solve: for the few modes that need a shape, a fraction of the 2n x 2n eigenvector solve.
    """
    n = K.shape[0]
    if len(values) == 0:
        return np.zeros((n, 0), dtype=np.complex128)
    s = np.asarray(values, dtype=np.complex128)[:, None, None]
    start = np.random.default_rng(20261217).standard_normal(n) + 0.5j
    b = np.broadcast_to(start, (s.shape[0], n))[..., None]
    for attempt in range(4):
        shifted = s * (1.0 + attempt * 4.0 * np.finfo(float).eps)  # a pivot exactly 0: move off the root
        try:
            x = np.linalg.solve(shifted * shifted * M + shifted * C + K, b)[..., 0]
        except np.linalg.LinAlgError:
            continue
        if np.all(np.isfinite(x)):
            break
    x = x.T
    return x / np.linalg.norm(x, axis=0)


def solve_modal(K: Array, C: Array | None = None, cluster_factor: float = 20.0) -> tuple[CArray, CArray]:
    """Solve s^2 x + s C x + K x = 0 (unit mass) through the eigenbasis of K, coupling C only within clusters.

    The non-symmetric eigenproblem K X = X diag(nu) is solved first; in its basis the QEP reads
    s^2 eta + s (X^-1 C X) eta + diag(nu) eta = 0. Modal damping terms couple two modes only when their
    frequencies lie closer than `cluster_factor` times the coupling term, so the modes are grouped into clusters
    (e.g. the cos/sin doublets that the gyroscopic term couples) and each cluster's small QEP is solved exactly.
    With C = None (or zero) the result is exact.

    Args:
        K: stiffness matrix divided by mass (mass-normalised coordinates), n x n.
        C: damping matrix in the same coordinates, or None.
        cluster_factor: how many coupling magnitudes two frequencies must be apart to be treated separately.

    Returns:
        (eigenvalues, eigenvectors) as solve_exact.
    """
    nu, X = np.linalg.eig(K)
    return modal_from_eig(nu, X, C, cluster_factor)


def modal_from_eig(nu: CArray, X: CArray, C: Array | None, cluster_factor: float = 20.0) -> tuple[CArray, CArray]:
    """Second stage of solve_modal from a precomputed eigendecomposition K X = X diag(nu) (batched callers)."""
    if C is None or not np.any(C):
        s = 1j * np.sqrt(nu.astype(np.complex128))
        s = np.where(s.imag < 0, -s, s)
        return s, X
    Cm = np.linalg.solve(X, C.astype(np.complex128) @ X)
    omega = np.sqrt(np.abs(nu))
    coupling = 0.5 * (np.abs(Cm) + np.abs(Cm).T)
    np.fill_diagonal(coupling, 0.0)
    linked = np.abs(omega[:, None] - omega[None, :]) < cluster_factor * coupling
    # every mode on its own first (vectorised), then the coupled clusters exactly
    c = np.diag(Cm)
    root = np.sqrt(c * c - 4.0 * nu)
    r1, r2 = (-c + root) / 2.0, (-c - root) / 2.0
    s_out = np.where(r1.imag >= r2.imag, r1, r2)
    v_out = X.astype(np.complex128, copy=True)
    if not linked.any():
        return s_out, v_out
    n_groups, group = connected_components(csr_matrix(linked), directed=False)
    sizes = np.bincount(group, minlength=n_groups)
    for g in np.nonzero(sizes > 1)[0]:
        idx = np.nonzero(group == g)[0]
        k = idx.size
        A = np.zeros((2 * k, 2 * k), dtype=np.complex128)
        A[:k, k:] = np.eye(k)
        A[k:, :k] = -np.diag(nu[idx])
        A[k:, k:] = -Cm[np.ix_(idx, idx)]
        values, vectors = np.linalg.eig(A)
        values, eta = _upper_half(values, vectors[:k, :], k)
        s_out[idx] = values
        v_out[:, idx] = X[:, idx] @ eta
    return s_out, v_out


def check_square(name: str, matrix: Array, n: int) -> None:
    """Refuse a matrix that is not n x n and finite, naming it."""
    if matrix.shape != (n, n) or not np.all(np.isfinite(matrix)):
        msg = f'{name} must be a finite {n} x {n} matrix, got shape {matrix.shape}'
        raise CeaError(msg)
