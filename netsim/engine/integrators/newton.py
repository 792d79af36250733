"""Radau IIA of order 5 with simplified Newton, for networks with laws (extension B1):
`E·ẋ + G·x − S·g(L·x) = B·u` on the sparse descriptor system, index 1.

Why: a law makes the stage equations nonlinear, so the linear march's one exact solve per
step (radau5.py) becomes Newton's iteration on the same transformed stages (Hairer &
Wanner, Solving ODEs II, IV.8). The Jacobian J = G − S·diag(g'(L·x))·L comes from the laws'
exact derivatives (never differences); the real and complex matrices γ/h·E + J and
(α − iβ)/h·E + J are factored once and kept while Newton converges fast (its contraction
θ below JAC_REUSE), so a nearly linear network pays nearly the linear price. A step whose
Newton does not converge in MAX_NEWTON iterations is retried at half the length with a
fresh Jacobian.

The accuracy promise is the linear march's: each probe's local error within rtol × its
peak, each state's within rtol × its own peak (the peaks are running maxima here, as no
linear pilot can foresee them), from Radau5's embedded estimate. Restarts at t = 0 and at
breakpoints keep the stored quantities E·x and solve the algebraic rows, laws included, by
Newton (two backward-Euler steps of lengths ε and 2ε, extrapolated to zero length).
"""
from __future__ import annotations

import time as _time

import numpy as np
import scipy.sparse as sp

from ...errors import SimulationError
from .linsolve import Factored, solver_name
from .radau5 import DDT, GAMMA, MU, C, RadauMarch, T, TI, _sample, lagrange
from .segments import piecewise
from .sparse import Stepper

MAX_NEWTON = 8         # iterations of one step's simplified Newton before it is retried
KAPPA = 0.03           # Newton stops when its estimated remaining error is below κ × the tolerance
JAC_REUSE = 1e-3       # keep the Jacobian for the next step while Newton contracts faster than this
DENSE_MAX = 120        # up to this many unknowns: dense matrices and LAPACK
MAX_OUT = 64           # the longest step, in output steps
_DL1 = lagrange(1.0)[1][:, 0]     # the collocation polynomial's slope at the step's end
LABEL = "radau5-newton (sparse Radau IIA with simplified Newton, {solver})"


class LawStepper(Stepper):
    """Integrates one assembled system with laws; `run(grid, t_stop, rtol, atol)` → probes.

    Up to DENSE_MAX unknowns the matrices are dense arrays and LAPACK factors them: a small
    network's step then costs microseconds, where sparse calls cost tens."""

    def __init__(self, system, progress=None):
        super().__init__(system, progress, "radau", pattern=system.laws.pattern)
        self.laws = system.laws.permuted(self.perm)
        self.dense = self.E.shape[0] <= DENSE_MAX
        if self.dense:
            self.Em, self.Gm = self.E.toarray(), self.G.toarray()
            self.Bm = self.B.toarray()
            self.Lm = self.laws.L.toarray()
            self.used = LABEL.format(solver="dense LAPACK")
        else:
            self.Em, self.Gm, self.Bm, self.Lm = self.E, self.G, self.B, self.laws.L
            self.used = LABEL.format(solver=solver_name(self.band))
        self.rows = self.laws.rows
        self.jac_evals = self.newton_iters = 0
        self._x_guess = None

    # -- the nonlinear system in the stepper's order
    def f(self, t, x, left=False):
        """E·ẋ = f(t, x) = B·u(t) − G·x + S·g(L·x)."""
        return self.f_stages((t,), x[:, None], left)[:, 0]

    def f_stages(self, times, X, left=False):
        """f at several (t_i, X[:, i]) at once (a step's stages): one pass of the laws."""
        out = -(self.Gm @ X)
        g, _ = self.laws.batch.eval((self.Lm @ X).T)
        out[self.rows, :] += g.T
        if self.inputs.waves:
            U = np.column_stack([self.u(t, left and k == len(times) - 1) for k, t in enumerate(times)])
            out += self.Bm @ U
        return out

    def J(self, x):
        """J = G − S·diag(g'(L·x))·L, the derivative of −f (dense or sparse as the stepper)."""
        self.jac_evals += 1
        _, _, dg = self.laws.values(x)
        if not np.all(np.isfinite(dg)):
            self.laws.check_finite(x, float("nan"))
        if self.dense:
            J = self.Gm.copy()
            J[self.rows, :] -= dg[:, None] * self.Lm
            return J
        return (self.G - self.laws.jacobian(dg)).tocsr()

    def factor_with(self, a, J):
        """a·E + J factored (a real or complex): an object with `solve(b)`."""
        if self.dense:
            return _DenseLU(self.Em * a + J)
        return Factored((self.E * a + J).tocsc(), self.band)

    # -- restarts: the linear stepper's, with Newton for the backward-Euler steps
    def be(self, ex, t, h, left=False, guess=None):
        """One backward-Euler step from the stored quantities ex = E·x, by Newton:
        E·x/h + G·x − S·g(L·x) = ex/h + B·u(t + h)."""
        x = np.zeros(self.E.shape[0]) if guess is None else guess.copy()
        scale = None
        for it in range(50):
            res = -self.f(t + h, x, left) + self.E @ x / h - ex / h
            lu = self.factor_with(1.0 / h, self.J(x))
            dx = lu.solve(-res)
            x += dx
            if scale is None:
                scale = max(float(np.max(np.abs(x), initial=0.0)), 1e-300)
            if not np.all(np.isfinite(x)):
                break
            if np.max(np.abs(dx), initial=0.0) <= 1e-13 * max(scale, float(np.max(np.abs(x)))):
                return x
        self.laws.check_finite(x, t + h)
        raise SimulationError(f"Newton's method did not converge at the start of a stretch"
                              f" (t = {t + h:.6g} s): the laws of {_law_list(self.laws)} keep the"
                              " algebraic equations from a solution")

    def restart(self, ex, t, eps):
        x1 = self.be(ex, t - eps, eps, guess=self._x_guess)
        x2 = self.be(ex, t - 2 * eps, 2 * eps, guess=x1)
        return 2.0 * x1 - x2

    def run(self, grid, t_stop, rtol, atol=None):
        """Probe values on `grid`, each probe's error of the order of rtol × its peak."""
        from .fpenv import flush_subnormals

        grid = np.asarray(grid, float)
        with flush_subnormals() as self.ftz:
            t0 = _time.perf_counter()
            out = march(self, grid, t_stop, rtol, atol or 0.0)
            self.timing = {"march_s": _time.perf_counter() - t0}
            return out


class _DenseLU:
    """LAPACK's LU of a small dense matrix, with `solve(b)`."""

    def __init__(self, A):
        from scipy.linalg import lu_factor

        self.lu = lu_factor(A, check_finite=False)

    def solve(self, b):
        from scipy.linalg import lu_solve

        return lu_solve(self.lu, b, check_finite=False)


def _law_probes(st):
    """(Cx on the law unknowns, the laws they read) when probes read a law's value (f(B) of a
    law damper), else None. Such probes are sampled as g of the interpolated argument, not
    by interpolating g: a law with a kink (c·v·|v| at v = 0) is then as exact between the
    stages as its argument, where a cubic through g's stage values is not."""
    Cl = st.Cx[:, st.laws.rows].tocsc()
    used = np.flatnonzero(np.diff(Cl.indptr))
    if not used.size:
        return None
    n = st.E.shape[0]
    pick = sp.csr_matrix((np.ones(used.size), (np.arange(used.size), st.laws.rows[used])),
                         shape=(used.size, n))
    return Cl[:, used].tocsr(), used, st.laws.L[used], pick


def _law_sample(st, lawprobe, out, grid, g0, g1, t, h, x, w0, wc):
    """Replace, in the samples grid[g0:g1] of one step, the interpolated law values by the
    laws of the interpolated arguments (see `_law_probes`)."""
    Cl, used, Lu, pick = lawprobe
    Lg, _ = lagrange((grid[g0:g1] - t) / h)
    z = RadauMarch._stages(Lu, x, w0, wc) @ Lg             # the arguments, interpolated
    held = RadauMarch._stages(pick, x, w0, wc) @ Lg        # the law unknowns, interpolated
    zfull = np.zeros((z.shape[1], len(st.laws.rows)))
    zfull[:, used] = z.T
    g, _ = st.laws.batch.eval(zfull)
    out[:, g0:g1] += Cl @ (g[:, used].T - held)


def _law_list(laws) -> str:
    names = laws.names[:5]
    return ", ".join(names) + (" ..." if len(laws.names) > 5 else "")


class _Scales:
    """Running peaks of the probes and states; tolerances rtol × peak with floors of 1e-3 of
    the largest peak of the same kind of state (across, through, integral), as the linear
    stepper's (`Stepper._state_tol`), plus atol."""

    def __init__(self, st, rtol, atol):
        self.rtol, self.atol = rtol, atol
        names = st.names or [""] * st.E.shape[0]
        kinds = np.array([nm.split("(", 1)[0] for nm in names])
        self.groups = [kinds == k for k in set(kinds.tolist())]
        self.px = np.zeros(st.E.shape[0])
        self.pp = np.zeros(st.Cx.shape[0])

    def see(self, x, p):
        np.maximum(self.px, np.abs(x), out=self.px)
        np.maximum(self.pp, np.abs(p), out=self.pp)

    def tols(self, x_new, p_new=None):
        """(probe tolerances, state tolerances) with the candidate state (and its probes)
        counted."""
        px = np.maximum(self.px, np.abs(x_new))
        sc = px.copy()
        top = float(px.max(initial=0.0))
        for sel in self.groups:
            g = float(px[sel].max(initial=0.0)) or top
            sc[sel] = np.maximum(px[sel], 1e-3 * g)
        stol = self.rtol * sc + self.atol + 1e-300
        pp = self.pp if p_new is None else np.maximum(self.pp, np.abs(p_new))
        ptop = float(pp.max(initial=0.0))
        ptol = self.rtol * np.maximum(pp, 1e-3 * ptop) + self.atol + 1e-300
        return ptol, stol


def march(st, grid, t_stop, rtol, atol):
    """Step over [0, t_stop]; probe values on `grid` (m_probes × len(grid))."""
    out = np.empty((st.Cx.shape[0], grid.size))
    h_max = max(min(t_stop / 16, MAX_OUT * (grid[1] - grid[0]) if grid.size > 1 else t_stop), 1e-300)
    eps = 1e-7 * h_max
    h0 = st.ladder(h_max * 2.0 ** -6, h_max)
    sc = _Scales(st, rtol, atol)
    tir, tic = TI[0], TI[1] + 1j * TI[2]
    E = st.Em
    lawprobe = _law_probes(st)
    prev = {"X": None, "t1": None, "h": None}   # the last step's nodes 0, c1, c2, 1 (full state)
    tstart = _time.monotonic()
    now = {"t": 0.0, "gi": 0, "h_prev": None}
    fac = {}                                   # h -> (real, complex) for the current Jacobian
    jac = {"now": None, "fresh": False}

    def factors(h, x):
        if jac["now"] is None:
            jac["now"] = st.J(x)
            jac["fresh"] = True          # taken at this step's start
            fac.clear()
        f = fac.get(h)
        if f is None:
            if len(fac) > 6:
                fac.pop(next(iter(fac)))
            f = fac[h] = (st.factor_with(GAMMA / h, jac["now"]), st.factor_with(MU / h, jac["now"]))
        return f

    def enter(x, seg):
        st._x_guess = x
        prev["X"] = None
        x = st.restart(st.e_start.copy() if x is None else E @ x, now["t"], eps)
        jac["now"] = None
        sc.see(x, st.Cx @ x)
        return x

    def newton(x, t, h, lands):
        """The converged stages (w0, wc) of one step, or None when Newton fails; the start
        is the previous step's collocation polynomial continued (`prev`), else zero."""
        real, cplx = factors(h, x)
        n = x.size
        times = (t + h * C[0], t + h * C[1], t + h)
        if prev["X"] is not None and prev["t1"] == t:
            s_ = 1.0 + (h / prev["h"]) * C                     # the new nodes, in the old step
            Lg, _ = lagrange(s_)
            Z = prev["X"] @ Lg - x[:, None]
            w0, wc = Z @ tir, Z @ tic
        else:
            w0, wc = np.zeros(n), np.zeros(n, complex)
            Z = np.zeros((n, 3))
        d_old, theta = None, 1.0
        for it in range(MAX_NEWTON):
            st.newton_iters += 1
            F = st.f_stages(times, x[:, None] + Z, lands)
            if not np.all(np.isfinite(F)):
                return None, None, theta
            r0 = F @ tir - (GAMMA / h) * (E @ w0)
            rc = F @ tic - (MU / h) * (E @ wc)
            d0 = real.solve(r0)
            dc = np.asarray(cplx.solve(rc))
            w0 = w0 + d0
            wc = wc + dc
            dz = np.column_stack([d0, dc.real, dc.imag]) @ T.T
            Z = Z + dz
            if d_old is None:             # the scales, with the first iterate's stages counted
                stol = sc.tols(np.max(np.abs(x[:, None] + Z), axis=1))[1]
            dnorm = float(np.max(np.abs(dz) / stol[:, None], initial=0.0))
            if d_old is not None:
                theta = dnorm / d_old if d_old > 0 else 0.0
                if theta >= 0.99:
                    return None, None, theta
                if theta / (1 - theta) * dnorm <= KAPPA:
                    return w0, wc, theta
            elif dnorm <= 1e-3 * KAPPA:
                return w0, wc, 0.0
            d_old = dnorm
        return None, None, theta

    def advance(x, seg):
        edge, t, gi, h_prev = seg.b, now["t"], now["gi"], now["h_prev"]
        h = h0 if h_prev is None else max(h0, st.ladder(h_prev / 4, h_max))
        while t < edge:
            h_try = min(h, edge - t)
            landing = edge - t - h_try < 1e-9 * h_try
            if landing:
                h_try = edge - t
            if edge - t <= 1e-13 * t_stop:      # (the rest of a stretch within rounding)
                t = edge
                break
            lands = landing and edge < t_stop
            w0, wc, theta = newton(x, t, h_try, lands)
            if w0 is None:                        # Newton failed: fresh Jacobian, half the step
                st.rejected += 1
                if not jac["fresh"]:
                    jac["now"] = None
                else:
                    h = st.ladder(h_try / 2, h_max)
                    jac["now"] = None
                if h_try < 1e-12 * t_stop:
                    st.laws.check_finite(x, t)
                    raise SimulationError(f"Newton's method failed at t = {t:.6g} s even with"
                                          f" tiny steps: the laws of {_law_list(st.laws)}")
                continue
            wv = np.column_stack([wc.real, wc.imag])
            x_new = x + T[2, 0] * w0 + wv @ T[2, 1:]
            real, _ = factors(h_try, x)
            dz = wv @ (DDT[1:] / h_try) + (DDT[0] / h_try) * w0
            err_v = real.solve(E @ dz + st.f(t, x))
            P = RadauMarch._stages(st.Cx, x, w0, wc)
            Q = RadauMarch._stages(st.Cd, x, w0, wc) if st.Cd.nnz else None
            p_end = P[:, -1] if Q is None else P[:, -1] + (Q @ _DL1) / h_try
            ptol, stol = sc.tols(x_new, p_end)
            e_probe = np.abs(st.Cx @ err_v)
            if st.Cd.nnz:
                e_probe = e_probe + np.abs(st.Cd @ err_v) / h_try
            err = max(float(np.max(e_probe / ptol, initial=0.0)),
                      float(np.max(np.abs(err_v) / stol, initial=0.0)))
            if err > 1.0 and h_try > 1e-12 * t_stop:
                st.rejected += 1
                h = st.ladder(h_try * max(0.125, 0.9 * err ** -0.25), h_max)
                continue
            h = st.ladder(h_try * min(4.0, 0.9 * max(err, 1e-8) ** -0.25), h_max)
            if theta > JAC_REUSE:
                jac["now"] = None                    # the next step takes a fresh Jacobian
            t_new = edge if landing else t + h_try
            closing = t_stop if edge == t_stop else edge - 1e-12 * t_stop
            hi = min(t_new + 1e-12 * t_stop, closing)
            g1 = gi
            while g1 < grid.size and grid[g1] <= hi:
                g1 += 1
            if g1 > gi:
                _sample(st, out, grid, gi, g1, t, h_try, P, Q)
                if lawprobe is not None:          # probes of a law's value: g of the argument's
                    _law_sample(st, lawprobe, out, grid, gi, g1, t, h_try, x, w0, wc)
                gi = g1
            Zs = np.column_stack([w0, wc.real, wc.imag]) @ T.T
            prev.update(X=np.column_stack([x, x[:, None] + Zs]), t1=t_new, h=h_try)
            t, x = t_new, x_new
            jac["fresh"] = False
            sc.see(x, p_end)
            h_prev = h_try
            st.steps += 1
            if st.progress and st.steps % 200 == 0 and _time.monotonic() - tstart > 1:
                st.progress(t)
        if not np.all(np.isfinite(x)):
            raise SimulationError(f"the solution is not finite at t = {t:.6g} s")
        now.update(t=t, gi=gi, h_prev=h_prev)
        return x

    x = piecewise(st.inputs, None, t_stop, None, enter, advance)
    gi = now["gi"]
    while gi < grid.size:
        out[:, gi] = st.probes(x, np.zeros_like(x), grid[gi])
        gi += 1
    return out

