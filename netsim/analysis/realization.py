"""Realisations of a state-space system ẋ = A·x + B·u, y = C·x + D·u: its minimal part
(`minimal_realization`, Kalman's decomposition by an orthogonal staircase), the removal of
chosen modes (`drop_modes`, by an ordered Schur form), and the sizes that tell rounding of an
exact 0 from a real, small term (`dynamic_size`).

scipy has no minimal realisation; python-control's `minreal` needs slycot. These are small,
dense and orthogonal (numerically stable) algorithms for the teaching-sized systems netsim
reduces to; `netsim.analysis.statespace` uses them.
"""
from __future__ import annotations

import numpy as np

MINIMAL_TOL = 1e-9     # staircase rank decisions, relative to the balanced system's norms


def fastest(A) -> float:
    """The largest |eigenvalue| of A (0 for an empty or nilpotent A): the system's time scale."""
    return float(np.abs(np.linalg.eigvals(A)).max(initial=0.0)) if A.size else 0.0


def dynamic_size(A, B, C, w=None):
    """Σ_{k<n} |C|·|A|ᵏ·|B| / w^(k+1) (p × m): a bound of the sizes of the terms that make
    C (sI − A)⁻¹ B at |s| ≈ w (w: the fastest pole by default); invariant to diagonal state
    scalings. Against |D| it tells a dynamic part that is rounding of 0."""
    n = A.shape[0]
    w = fastest(A) if w is None else w
    out = np.zeros((C.shape[0], B.shape[1]))
    if n == 0 or w <= 0:
        return out
    absA, v = np.abs(A) / w, np.abs(B) / w
    with np.errstate(over="ignore", invalid="ignore"):
        for _ in range(n):
            out = out + np.abs(C) @ v
            v = absA @ v
    return np.where(np.isfinite(out), out, np.inf)


def _staircase(A, B, tol_b, tol_a):
    """Orthogonal Q (n × nc) spanning the controllable subspace of (A, B), by the staircase
    algorithm: an SVD of the block that drives the rest of the states, step by step.

    At each step the coordinates not yet reached are rotated so the drive lies in the first
    `r` of them (r its numerical rank: singular values above `tol_b` for B itself, `tol_a`
    for the blocks of A after it); the next drive is the block of A from those into the
    rest. Stops when nothing more is reached.
    """
    n = A.shape[0]
    Q, At = np.eye(n), A.copy()
    drive, k = B.copy(), 0
    while k < n:
        U, s, _vt = np.linalg.svd(drive, full_matrices=True)
        r = int(np.sum(s > (tol_b if k == 0 else tol_a)))
        if r == 0:
            break
        Z = np.eye(n)
        Z[k:, k:] = U
        At, Q = Z.T @ At @ Z, Q @ Z
        drive = At[k + r:, k:k + r]
        k += r
    return Q[:, :k]


def minimal_realization(A, B, C, D=None, tol: float = MINIMAL_TOL):
    """(T, Ti): x_min = Ti·x, x = T·x_min keep only the controllable, observable part.

    A diagonal similarity balances A first (scipy's matrix_balance, powers of two), B's
    columns and C's rows are brought to norm 1, so the rank decisions (relative `tol` of the
    balanced system's norms) do not depend on the units. With `D`, an output row (input
    column) whose whole dynamic part is below `tol` × its feedthrough (`dynamic_size`) is
    rounding of an output that follows the input directly, and counts as not seeing (not
    driving) any state. Returns T (n × r) and its left inverse Ti (r × n):
    A_min = Ti·A·T, B_min = Ti·B, C_min = C·T.
    """
    from scipy.linalg import matrix_balance

    n = A.shape[0]
    if n == 0:
        return np.zeros((0, 0)), np.zeros((0, 0))
    B, C = B.copy(), C.copy()
    if D is not None:
        g, d = dynamic_size(A, B, C), np.abs(D)
        C[g.max(axis=1, initial=0.0) <= tol * d.max(axis=1, initial=0.0)] = 0.0
        B[:, g.max(axis=0, initial=0.0) <= tol * d.max(axis=0, initial=0.0)] = 0.0
    _Ab, (sc, _perm) = matrix_balance(A, permute=False, separate=True)
    Ab = A * (1 / sc)[:, None] * sc[None, :]
    Bb, Cb = B / sc[:, None], C * sc[None, :]
    Bb = Bb / np.maximum(np.linalg.norm(Bb, axis=0), 1e-300)
    Cb = Cb / np.maximum(np.linalg.norm(Cb, axis=1), 1e-300)[:, None]
    tol_a = tol * max(np.linalg.norm(Ab, 2), 1e-300)
    Qc = _staircase(Ab, Bb, tol * max(np.linalg.norm(Bb, 2), 1e-300), tol_a)
    Ac, Cc = Qc.T @ Ab @ Qc, Cb @ Qc
    Qo = _staircase(Ac.T, Cc.T, tol * max(np.linalg.norm(Cb, 2), 1e-300), tol_a)
    Q = Qc @ Qo
    return sc[:, None] * Q, Q.T / sc[None, :]


def drop_modes(A, poles, rtol: float = 1e-6):
    """(T, Ti): x_kept = Ti·x, x = T·x_kept remove the modes at `poles` (each within `rtol` of
    an eigenvalue of A): A_kept = Ti·A·T, B_kept = Ti·B, C_kept = C·T.

    The ordered real Schur form puts the kept eigenvalues first, A' = [[T11, T12], [0, T22]];
    the Sylvester equation T11·X − X·T22 = −T12 decouples the two blocks exactly, and the
    dropped block goes with its part of B and C. Exact where the dropped modes do not reach
    the outputs (a pole cancelled by a zero); otherwise their residues are lost, which is
    what cancelling such a pair means. A conjugate pair is dropped together.
    """
    from scipy.linalg import schur, solve_sylvester

    n = A.shape[0]
    poles = np.asarray(poles, complex)
    if n == 0 or poles.size == 0:
        return np.eye(n), np.eye(n)
    lam = np.linalg.eigvals(A)
    drop = np.zeros(n, bool)
    for p in poles:
        d = np.abs(lam - p) + np.where(drop, np.inf, 0.0)
        i = int(np.argmin(d))
        if d[i] <= rtol * max(abs(p), abs(lam[i])) or d[i] == 0:
            drop[i] = True
    if not drop.any():
        return np.eye(n), np.eye(n)
    gone = np.concatenate([lam[drop], lam[drop].conj()])

    def keep(re, im=0.0):
        z = re + 1j * im
        return not np.any(np.abs(gone - z) <= rtol * max(abs(z), 1e-300) + 1e-300)

    T, Z, k = schur(A, output="real", sort=keep)
    T11, T12, T22 = T[:k, :k], T[:k, k:], T[k:, k:]
    X = solve_sylvester(T11, -T22, -T12) if k and k < n else np.zeros((k, n - k))
    return Z[:, :k], Z[:, :k].T - X @ Z[:, k:].T
