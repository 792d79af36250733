"""Exact reduction of a linear descriptor system `E·ẋ + G·x = B·u` to an ODE.

The shuffle algorithm (Luenberger): row-compress E, differentiate the algebraic rows that
leave the system of index > 1 (this is where an across source driving an A-kind element,
or a through source in series with a T-kind element, needs the waveform's exact
derivative), until the algebraic part is solvable; then eliminate the algebraic
coordinates. The result is

    ẏ = A·y + Σ_k B_k·u⁽ᵏ⁾(t),    x = T·y + Σ_k W_k·u⁽ᵏ⁾(t),

plus the hidden constraints used to start (and restart, after a jump) consistently.
Dense linear algebra: for networks up to a few thousand unknowns.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from ..errors import SimulationError

RANK_TOL = 1e-10


@dataclass
class Reduced:
    """The ODE form of a descriptor system and how to map back to its unknowns."""

    A: np.ndarray            # r×r
    Bk: list                 # r×nu per derivative order k = 0..K
    T: np.ndarray            # n×r: x = T·y + Σ W_k u⁽ᵏ⁾
    Wk: list                 # n×nu per order
    H: np.ndarray            # hidden constraints, scaled: H·xs = Σ Hk u⁽ᵏ⁾ (xs = x / dc)
    Hk: list
    dc: np.ndarray           # column scaling: x = dc * xs
    E0: np.ndarray | None = None   # the scaled E of the original system (its stored quantities)
    dr: np.ndarray | None = None   # row scaling of the original system

    @property
    def order(self) -> int:
        """Highest input derivative the ODE needs."""
        return len(self.Bk) - 1


def ruiz_scaling(E, G, iters=12):
    """Row and column scalings (powers of two) that bring |E| + |G| near 1 in every row and
    column (Ruiz equilibration): the reduction's, and the direct solves' of the frequency
    analyses (analysis.responses.Resolvent)."""
    M = np.abs(E) + np.abs(G)
    n = M.shape[0]
    dr, dc = np.ones(n), np.ones(n)
    for _ in range(iters):
        Ms = M * dr[:, None] * dc[None, :]
        r = np.sqrt(Ms.max(axis=1))
        c = np.sqrt(Ms.max(axis=0))
        r[r == 0] = 1.0
        c[c == 0] = 1.0
        dr /= r
        dc /= c
    # powers of two keep the scaling exact in floating point
    return 2.0 ** np.round(np.log2(dr)), 2.0 ** np.round(np.log2(dc))


def _rank(s, ref):
    return int(np.sum(s > RANK_TOL * max(ref, 1e-300)))


def _balance(M, iters=16):
    """Row and column scalings (powers of two) that bring every nonzero row and column of |M|
    to a largest entry near 1: M's own, whatever the other matrix of the pencil."""
    A = np.abs(M)
    n, m = A.shape
    dr, dc = np.ones(n), np.ones(m)
    for _ in range(iters):
        S = A * dr[:, None] * dc[None, :]
        r = np.sqrt(S.max(axis=1, initial=0.0))
        c = np.sqrt(S.max(axis=0, initial=0.0))
        r[r == 0] = 1.0
        c[c == 0] = 1.0
        dr /= r
        dc /= c
    return 2.0 ** np.round(np.log2(dr)), 2.0 ** np.round(np.log2(dc))


def _rank_svd(M):
    """SVD of M after balancing M alone, P·M·Q = U·S·Vᵀ, and its rank r.

    A rank decision relative to one norm of the whole pencil dropped a 1 pF capacitor beside
    a 1 mH inductor (E's singular values 1e-3 and 1e-12 against G's 1). Balancing M by itself
    makes the decision invariant to the element values (diagonal scalings keep the rank), so
    only true cancellation (a capacitor loop, a floating capacitor's common mode) reads as 0.
    Returns (P, Q, U, s, Vt, r); the left null rows of M are (U[:, r:]ᵀ·P) and its right null
    columns (Q·V[:, r:]).
    """
    P, Q = _balance(M)
    Mb = M * P[:, None] * Q[None, :]
    if Mb.size == 0:
        k = min(M.shape)
        return P, Q, np.eye(M.shape[0]), np.zeros(k), np.eye(M.shape[1]), 0
    U, sv, Vt = la.svd(Mb)
    return P, Q, U, sv, Vt, _rank(sv, sv.max(initial=0.0))


def _pad(mats, count, shape):
    return list(mats) + [np.zeros(shape) for _ in range(count - len(mats))]


def reduce_system(E, G, B, names=None) -> Reduced:
    """Reduce E·ẋ + G·x = B·u (dense or sparse) to an explicit ODE; SimulationError if singular."""
    E = E.toarray() if hasattr(E, "toarray") else np.asarray(E, float)
    G = G.toarray() if hasattr(G, "toarray") else np.asarray(G, float)
    B = B.toarray() if hasattr(B, "toarray") else np.asarray(B, float)
    n, nu = B.shape
    dr, dc = ruiz_scaling(E, G)
    E = E * dr[:, None] * dc[None, :]
    G = G * dr[:, None] * dc[None, :]
    E0 = E.copy()
    Bs = [B * dr[:, None]]
    H_rows, H_k = [], []
    rowmap = np.eye(n)          # the current rows as combinations of the network's equations
    for _ in range(n + 2):
        # row-compress E by a nonsingular W (E balanced on its own): W·E = [E1; 0]
        P, _q, U, _s, _vt, r = _rank_svd(E) if n else (None, None, np.eye(0), None, None, 0)
        W = U.T * P[None, :] if n else U
        E1 = (W @ E)[:r]
        G1, G2 = np.vsplit(W @ G, [r])
        B1 = [(W @ b)[:r] for b in Bs]
        B2 = [(W @ b)[r:] for b in Bs]
        # an algebraic row whose terms cancel to rounding (relative to the terms themselves)
        size = (np.abs(W[r:]) @ np.abs(G)).max(axis=1, initial=0) if n - r else np.zeros(0)
        zero = np.abs(G2).max(axis=1, initial=0) <= RANK_TOL * np.maximum(size, 1e-300)
        if zero.any():
            raise SimulationError(_singular_message(W[r:][zero] @ rowmap, names))
        M = np.vstack([E1, G2])
        if n == 0 or _rank_svd(M)[5] == n:
            break
        # index > 1: keep the algebraic rows as hidden constraints and differentiate them
        H_rows.append(G2)
        H_k.append(B2)
        E = M
        G = np.vstack([G1, np.zeros_like(G2)])
        rowmap = W @ rowmap
        K = len(Bs) + 1
        B1 = _pad(B1, K, (r, nu))
        B2s = [np.zeros((n - r, nu))] + B2
        Bs = [np.vstack([b1, b2]) for b1, b2 in zip(B1, B2s)]
    else:
        raise SimulationError("the network's equations are singular (no unique solution)")

    K = len(Bs)
    # column-compress E1 = [E11 0]·Vᵀ, then eliminate the algebraic coordinates y2
    if r:
        _p, Qc, _u, _s, Vt, _r = _rank_svd(E1)
        V = Qc[:, None] * Vt.T          # nonsingular: E1·V = [E11 0]
    else:
        V = np.eye(n)
    V1, V2 = V[:, :r], V[:, r:]
    E11 = E1 @ V1
    G11, G12 = G1 @ V1, G1 @ V2
    G21, G22 = G2 @ V1, G2 @ V2
    try:
        X21 = la.solve(G22, G21) if n - r else np.zeros((0, r))
        XB2 = [la.solve(G22, b) if n - r else np.zeros((0, nu)) for b in B2]
    except la.LinAlgError:
        rows = la.null_space(G22.T).T @ (W[r:] @ rowmap)      # the algebraic rows that cancel
        raise SimulationError(_singular_message(rows, names)) from None
    A = -la.solve(E11, G11 - G12 @ X21) if r else np.zeros((0, 0))
    Bk = [la.solve(E11, b1 - G12 @ xb) if r else np.zeros((0, nu)) for b1, xb in zip(B1, XB2)]
    T = (V1 - V2 @ X21) * dc[:, None]
    Wk = [(V2 @ xb) * dc[:, None] for xb in XB2]
    H = np.vstack(H_rows) if H_rows else np.zeros((0, n))
    order = max([len(h) for h in H_k], default=1)
    Hk = [np.vstack([_pad(h, order, (g.shape[0], nu))[k] for g, h in zip(H_rows, H_k)])
          if H_rows else np.zeros((0, nu)) for k in range(order)]
    Bk = _pad(Bk, K, (r, nu))
    Wk = _pad(Wk, K, (n, nu))
    if H.shape[0] and r:
        A, Bk, T, Wk = _onto_constraints(A, Bk, T, Wk, H, Hk, dc)
    return Reduced(A, Bk, T, Wk, H, Hk, dc, E0, dr)


def _onto_constraints(A, Bk, T, Wk, H, Hk, dc):
    """Restrict the ODE to the manifold of its hidden constraints.

    The differentiated rows hold C·y = Σ R_k u⁽ᵏ⁾ along every solution; without this step
    the ODE keeps one spurious mode (an eigenvalue 0) per constraint — two springs in series
    would show a rigid-body mode. With C = U S Vᵀ, y = V₂ z + V₁ a(t), a = S⁻¹U₁ᵀ Σ R_k u⁽ᵏ⁾,
    and ż = V₂ᵀ ẏ exactly.
    """
    Ts = T / dc[:, None]
    C = H @ Ts
    nu = Bk[0].shape[1]
    K = max(len(Bk), len(Hk))
    Bk, Wk = _pad(Bk, K, Bk[0].shape), _pad(Wk, K, Wk[0].shape)
    Hk = _pad(Hk, K, (H.shape[0], nu))
    R = [Hk[k] - H @ (Wk[k] / dc[:, None]) for k in range(K)]
    U, sv, Vt = la.svd(C)
    rho = _rank(sv, _constraint_scale(H, Ts)) if sv.size else 0
    if rho == 0:
        return A, Bk, T, Wk
    V1, V2 = Vt[:rho].T, Vt[rho:].T
    P = [(U[:, :rho].T @ Rk) / sv[:rho, None] for Rk in R]        # a = Σ P_k u⁽ᵏ⁾
    A2 = V2.T @ A @ V2
    AV1 = V2.T @ A @ V1
    B2 = [V2.T @ Bk[k] + AV1 @ P[k] for k in range(K)]
    # ż also loses V₂ᵀV₁ȧ = 0 (V₂ ⟂ V₁), so no derivative of a enters
    T2 = T @ V2
    W2 = [Wk[k] + T @ V1 @ P[k] for k in range(K)]
    return A2, B2, T2, W2


def _constraint_scale(H, Ts) -> float:
    """What a singular value of the constraints on the states, H·Ts, is measured against:
    the sizes of H and Ts themselves. (Measured against its own largest singular value, a
    C that the ODE coordinates satisfy identically, all rounding, ~1e-16, read as three
    constraints: a DC motor on a gear started at −100 rad/s.)"""
    return float(np.abs(H).max(initial=0.0) * np.abs(Ts).max(initial=0.0)) or 1e-300


def _singular_message(rows, names) -> str:
    """Explain a singular set of equations by what they belong to.

    `rows` are combinations of the equations that cancel (each a row over the equations);
    equation i is the law of the unknown `names[i]`: 'f(X)' (or 'f(X#1)') an element's own
    row (a source's, a T kind's, a coupler's), 'v(node)' the balance of through variables at
    a node. The elements and nodes in the combinations' support are named."""
    head = "the network's equations are singular (no unique solution)"
    if names is None:
        return head
    elements, nodes = [], []
    for row in np.atleast_2d(np.asarray(rows, float)):
        a = np.abs(row)
        for i in np.flatnonzero(a > 1e-8 * a.max(initial=0.0)).tolist():
            nm = names[i]
            inner = nm[nm.find("(") + 1:-1].split("#")[0]
            out = nodes if nm.startswith("v(") else elements
            if nm.startswith(("v(", "f(")) and inner not in out:
                out.append(inner)
    parts = []
    if elements:
        parts.append(f"the laws of {', '.join(elements)}")
    if nodes:
        parts.append(f"the balance at node(s) {', '.join(repr(n) for n in nodes)}")
    if not parts:
        return head
    return f"{head}: {' and '.join(parts)} are not independent"


def consistent_start(red: Reduced, x_user: np.ndarray, u_derivs, e_user=None) -> np.ndarray:
    """Initial y: the stored quantities E·x of `x_user` kept as far as the hidden constraints
    allow (the sources win), the algebraic unknowns then following from the equations.

    `u_derivs[k]` is u⁽ᵏ⁾(0) for k = 0.. as far as needed; `e_user` (default E·x_user) is the
    stored quantities to keep, e.g. with the charge of a floating capacitor set. Matching E·x first and x itself
    only among the states that match keeps, e.g., an inductor's initial current exactly
    while the node voltages it forces are computed, not fitted.
    """
    r = red.A.shape[0]
    if r == 0:
        return np.zeros(0)
    dc = red.dc
    w0 = sum((W @ u_derivs[k] for k, W in enumerate(red.Wk)), np.zeros(len(dc)))
    Ts = red.T / dc[:, None]
    target = (x_user - w0) / dc
    E0 = red.E0 if red.E0 is not None else np.eye(len(dc))
    # lexicographic least squares: hidden constraints exactly, then E·x, then x itself
    y, N = np.zeros(r), np.eye(r)
    if red.H.shape[0]:
        hrhs = sum((Hk @ u_derivs[k] for k, Hk in enumerate(red.Hk)), np.zeros(red.H.shape[0]))
        C = red.H @ Ts
        U, sv, Vt = la.svd(C)
        rho = _rank(sv, _constraint_scale(red.H, Ts)) if sv.size else 0
        rhs = U[:, :rho].T @ (hrhs - red.H @ (w0 / dc))
        y = Vt[:rho].T @ (rhs / sv[:rho])          # the constraints that bind the states
        N = Vt[rho:].T
    e_rhs = E0 @ target if e_user is None or red.dr is None else \
        red.dr * e_user - E0 @ (w0 / dc)
    for M, rhs in ((E0 @ Ts, e_rhs), (Ts, target)):
        if N.shape[1] == 0:
            break
        MN = M @ N
        z = la.lstsq(MN, rhs - M @ y)[0]
        y = y + N @ z
        N = N @ la.null_space(MN, rcond=1e-10) if MN.size else N
    return y


def jump(red: Reduced, du) -> np.ndarray:
    """Change of y across a breakpoint where u⁽ʲ⁾ jumps by du[j] (j may be negative: the jump
    of an antiderivative, so u itself carries a Dirac impulse there).

    u⁽ᵏ⁾ then holds Σ_m Δu⁽ᵏ⁻¹⁻ᵐ⁾·δ⁽ᵐ⁾, and ẏ = A·y + b·δ⁽ᵐ⁾ moves the regular part of y by
    Aᵐ·b (substitute z = y − b·δ⁽ᵐ⁻¹⁾ − … − Aᵐ⁻¹b·δ), so Δy = Σ_k Σ_m Aᵐ·B_k·Δu⁽ᵏ⁻¹⁻ᵐ⁾.
    (`du` may also be a list, indexed from order 0.)"""
    if not isinstance(du, dict):
        du = dict(enumerate(du))
    out = np.zeros(red.A.shape[0])
    for k, Bk in enumerate(red.Bk):
        v = np.zeros(red.A.shape[0])
        for m in range(k - 1 - min(du, default=0), -1, -1):   # Horner in A over m
            v = red.A @ v
            d = du.get(k - 1 - m)
            if d is not None:
                v = v + Bk @ d
        out += v
    return out
