"""Radau IIA of order 5 with simplified Newton, for networks with laws (extension B1):
`E·ẋ + G·x − S·g(L·x) = B·u` on the sparse descriptor system, index 1.

Why: a law makes the stage equations nonlinear, so the linear march's one exact solve per
step (radau5.py) becomes Newton's iteration on the same transformed stages (Hairer &
Wanner, Solving ODEs II, IV.8). The Jacobian J = G − S·diag(g'(L·x))·L comes from the laws'
exact derivatives (never differences); the real and complex matrices γ/h·E + J and
(α − iβ)/h·E + J (a small network: the real 3n matrix of the stages, A⁻¹/h ⊗ E + I ⊗ J,
`newton_march._DenseSteps`) are factored once and kept while Newton converges fast (its
contraction θ below JAC_REUSE), so a nearly linear network pays nearly the linear price. A step whose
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
from .radau5 import _sample, fill_last, lagrange
from .segments import piecewise
from .sparse import PILOT, Stepper

DENSE_MAX = 120        # up to this many unknowns: dense matrices and LAPACK
MAX_OUT = 64           # the longest step, in output steps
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
        self._algebraic()

    # -- dense output of the algebraic unknowns
    def _algebraic(self):
        """The algebraic equations (rows of E that are zero) and unknowns (its zero columns)
        of a small index-1 system, for `project`; None where they do not pair up."""
        self.alg = None
        if not self.dense:
            return
        rows = np.flatnonzero(~np.any(self.Em != 0.0, axis=1))
        cols = np.flatnonzero(~np.any(self.Em != 0.0, axis=0))
        if not rows.size or rows.size != cols.size:
            return
        GA = self.Gm[np.ix_(rows, cols)]
        # each law's part of J on them: e_row ⊗ L restricted (laws outside: zero)
        at = {r: k for k, r in enumerate(rows)}
        ML = np.zeros((len(self.rows), rows.size, cols.size))
        for l, r in enumerate(self.rows):
            if r in at:
                ML[l, at[r]] = self.Lm[l, cols]
        self.alg = (rows, cols, GA, ML)

    def project(self, X, times):
        """The algebraic unknowns of the states X (n × m, e.g. read from a step's collocation
        polynomial) re-solved at their times, the others held: a source-driven algebraic node
        between steps is then as exact as the interpolated stores, where the polynomial alone
        misses a sine's curvature over a long step. X is changed in place."""
        if self.alg is None or not X.size:
            return X
        rows, cols, GA, ML = self.alg
        for _ in range(4):
            F = self.f_stages(tuple(times), X)[rows]                    # (k, m): should be 0
            _, dg = self.laws.batch.eval((self.Lm @ X).T)               # (m, n_laws)
            JA = GA[None] - np.einsum("ml,lij->mij", dg, ML)
            d = np.linalg.solve(JA, F.T[:, :, None])[:, :, 0].T          # J·Δ = f (J = −∂f)
            X[cols] += d
            if np.max(np.abs(d), initial=0.0) <= 1e-13 * max(np.max(np.abs(X[cols]), initial=0.0), 1e-300):
                break
        return X

    # -- the nonlinear system in the stepper's order
    def f(self, t, x, left=False):
        """E·ẋ = f(t, x) = B·u(t) − G·x + S·g(L·x)."""
        return self.f_stages((t,), x[:, None], left)[:, 0]

    def f_stages(self, times, X, left=False, BU=None):
        """f at several (t_i, X[:, i]) at once (a step's stages): one pass of the laws.
        `BU`: B·u at those times when the caller has it (`forcing`: Newton's iterations of
        one step share their stage times)."""
        out = -(self.Gm @ X)
        g, _ = self.laws.batch.eval((self.Lm @ X).T)
        out[self.rows, :] += g.T
        if BU is None:
            BU = self.forcing(times, left)
        if BU is not None:
            out += BU
        return out

    def forcing(self, times, left=False):
        """B·u(t_i) at the times (columns), None without sources (`sources`)."""
        U = self.sources(times, left)
        return None if U is None else self.Bm @ U.T

    def sources(self, times, left=False):
        """u(t_i) at a step's few times (rows), None without sources; the last one's left
        limit with `left` (the step lands on a breakpoint). Time by time: the scalar path is
        several times cheaper than the vectorised one for three or four times."""
        if not self.inputs.waves:
            return None
        u = self.u
        return np.array([u(s) for s in times[:-1]] + [u(times[-1], left)])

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
            seed = self.pilot_peaks(grid, t_stop)
            t1 = _time.perf_counter()
            out = march(self, grid, t_stop, rtol, atol or 0.0, seed)
            self.timing = {"pilot_s": t1 - t0, "march_s": _time.perf_counter() - t1}
            return out

    def pilot_peaks(self, grid, t_stop):
        """(probe peaks, state peaks in this stepper's order) from the linear stepper's coarse
        pilot pass on the network linearised at its start (each law by its slope there): the
        scales the tolerances start from, as the linear march's, where running peaks alone
        would hold the first steps of a growing response to a tolerance of its first, small
        values (a chain driven from rest took 5× the steps). None where the pilot fails (a
        law of slope 0 leaves a free store): then running peaks alone."""
        from dataclasses import replace

        s = self.s
        G = (s.G - s.laws.jacobian(s.laws.values(s.x0)[2])).tocsr()
        try:
            lin = Stepper(replace(s, G=G, laws=None), None, "radau")
            h_out = float(np.min(np.diff(grid))) if grid.size > 1 else t_stop
            steps = max(1, min(PILOT, int(round(t_stop / h_out))))
            px = np.zeros(s.n)
            pp = lin._pilot(t_stop, steps, px)
        except (SimulationError, ValueError, ArithmeticError):
            return None
        natural = np.empty_like(px)
        natural[lin.perm] = px
        return pp, natural[self.perm]


class _DenseLU:
    """LAPACK's LU of a small dense matrix, with `solve(b)`."""

    def __init__(self, A):
        from scipy.linalg import lapack

        cplx = np.iscomplexobj(A)
        trf, self._trs = (lapack.zgetrf, lapack.zgetrs) if cplx else (lapack.dgetrf, lapack.dgetrs)
        self.lu, self.piv, info = trf(A)
        if info > 0:
            raise SimulationError("the network's matrix is singular at this step size")

    def solve(self, b):
        return self._trs(self.lu, self.piv, b)[0]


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


def _law_sample(st, lawprobe, out, grid, g0, g1, t, h, X):
    """Replace, in the samples grid[g0:g1] of one step, the interpolated law values by the
    laws of the interpolated arguments (see `_law_probes`); X: the step's nodes (n × 4)."""
    Cl, used, Lu, pick = lawprobe
    Lg, _ = lagrange((grid[g0:g1] - t) / h)
    z = (Lu @ X) @ Lg                                      # the arguments, interpolated
    held = (pick @ X) @ Lg                                 # the law unknowns, interpolated
    zfull = np.zeros((z.shape[1], len(st.laws.rows)))
    zfull[:, used] = z.T
    g, _ = st.laws.batch.eval(zfull)
    out[:, g0:g1] += Cl @ (g[:, used].T - held)


def _sample_projected(st, out, grid, g0, g1, step):
    """Probe values at grid[g0:g1] from the step's collocation polynomial in full state, its
    algebraic unknowns re-solved at each time (`LawStepper.project`)."""
    tq = grid[g0:g1]
    Xn = step.X                                                         # nodes 0, c1, c2, 1
    Lg, dLg = lagrange((tq - step.t) / step.h)
    X = st.project(Xn @ Lg, tq)
    vals = st.Cx @ X
    if st.Cd.nnz:
        vals = vals + st.Cd @ ((Xn @ dLg) / step.h)
    out[:, g0:g1] = vals + st.feedthrough(tq)


def _law_list(laws) -> str:
    names = laws.names[:5]
    return ", ".join(names) + (" ..." if len(laws.names) > 5 else "")


def march(st, grid, t_stop, rtol, atol, seed=None):
    """Step over [0, t_stop]; probe values on `grid` (m_probes × len(grid)); `seed`: the
    pilot's (probe peaks, state peaks) the scales start from."""
    from .newton_march import Marcher

    out = np.empty((st.Cx.shape[0], grid.size))
    h_max = max(min(t_stop / 16, MAX_OUT * (grid[1] - grid[0]) if grid.size > 1 else t_stop), 1e-300)
    mr = st.marcher = Marcher(st, rtol, atol, h_max, t_stop)
    if seed is not None and np.all(np.isfinite(seed[0])) and np.all(np.isfinite(seed[1])):
        mr.sc.see(seed[1], seed[0])
    lawprobe = _law_probes(st)
    now = {"t": 0.0, "gi": 0}

    def enter(x, seg):
        return mr.enter(x, now["t"])

    def sample(step):
        gi = now["gi"]
        closing = t_stop if step.edge == t_stop else step.edge - 1e-12 * t_stop
        hi = min(step.t1 + 1e-12 * t_stop, closing)
        g1 = gi
        while g1 < grid.size and grid[g1] <= hi:
            g1 += 1
        if g1 > gi:
            if st.alg is not None:            # small: the full state, algebraic parts re-solved
                _sample_projected(st, out, grid, gi, g1, step)
            else:
                _sample(st, out, grid, gi, g1, step.t, step.h, step.P, step.Q)
                if lawprobe is not None:      # probes of a law's value: g of the argument's
                    _law_sample(st, lawprobe, out, grid, gi, g1, step.t, step.h, step.X)
            now["gi"] = g1

    def advance(x, seg):
        x = mr.advance(x, now["t"], seg.b, sample)
        now["t"] = seg.b
        return x

    x = piecewise(st.inputs, None, t_stop, None, enter, advance)
    return fill_last(st, out, grid, now["gi"], x)
