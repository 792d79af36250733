"""The steps of Radau IIA with simplified Newton (integrators.newton): one `Marcher` per run
holds the Jacobian and its factors, the scales and the last step's collocation polynomial,
and marches a state from t to any later time exactly onto it (`advance`), handing each
accepted step to a callback (the run samples its probes there; a switched run collects the
state at its detection knots).

Newton (Hairer & Wanner IV.8): the stage increments Z = (T ⊗ I)·W solve, in the basis of
A⁻¹'s eigenvectors, one real system with γ/h·E + J and one complex with (α − iβ)/h·E + J
(a small, dense network: the one real 3n system of the stages instead, `_DenseSteps`),
J = G − S·diag(g')·L taken at a step's start and kept while Newton contracts faster than
JAC_REUSE. Its start is the last step's collocation polynomial continued; it stops when its
estimated remaining error is below KAPPA of the tolerance, and a step whose Newton does not
converge in MAX_NEWTON iterations is tried again with a fresh Jacobian, then at half the
length. The local error is Radau5's embedded estimate on the probes and the states.
"""
from __future__ import annotations

import math
import time as _time
from types import SimpleNamespace

import numpy as np

from ...errors import SimulationError
from .radau5 import DD, DDT, GAMMA, MU, A, C, RadauMarch, T, TI, lagrange

MAX_NEWTON = 8         # iterations of one step's simplified Newton before it is retried
KAPPA = 0.03           # Newton stops when its estimated remaining error is below κ × the tolerance
JAC_REUSE = 0.1       # keep the Jacobian for the next step while Newton contracts faster than this
_DL1 = lagrange(1.0)[1][:, 0]     # the collocation polynomial's slope at the step's end
_TIR = TI[0]
_AI = np.linalg.inv(A)            # the stage equations (A⁻¹/h ⊗ E)·Z = F(x + Z), stage-major


def _by_tic(M):
    """M @ (TI[1] + i·TI[2]) as two real products: numpy's float-by-complex matmul takes a
    slow loop, 200 times slower on states near underflow (a wave front's tail)."""
    return (M @ TI[1]) + 1j * (M @ TI[2])


def _times_complex(A, w):
    """A @ w for a real (sparse or dense) A and a complex w, as two real products."""
    return (A @ w.real) + 1j * (A @ w.imag)


class Scales:
    """Running peaks of the probes and states; tolerances rtol × peak with floors of 1e-3 of
    the largest peak of the same kind of state (across, through, integral), as the linear
    stepper's (`Stepper._state_tol`), plus atol."""

    def __init__(self, st, rtol, atol):
        self.rtol, self.atol = rtol, atol
        names = st.names or [""] * st.E.shape[0]
        kinds = np.array([nm.split("(", 1)[0] for nm in names])
        self.groups = [np.flatnonzero(kinds == k) for k in sorted(set(kinds.tolist()))]
        # for one pass: the states in group order, each group's start there, each one's group
        self._order = np.concatenate(self.groups) if self.groups else np.zeros(0, int)
        self._starts = np.cumsum([0] + [g.size for g in self.groups[:-1]])
        self._gid = np.empty(self._order.size, int)
        for k, sel in enumerate(self.groups):
            self._gid[sel] = k
        self.px = np.zeros(st.E.shape[0])
        self.pp = np.zeros(st.Cx.shape[0])
        self._px = self._seen = None

    def see(self, x, p):
        """Count the state x and its probes p in the peaks (as `tols` did, if for them)."""
        seen = self._seen
        if seen is not None and seen[0] is x and seen[1] is p:
            self.px, self.pp = seen[2], seen[3]
        else:
            np.maximum(self.px, np.abs(x), out=self.px)
            np.maximum(self.pp, np.abs(p), out=self.pp)
        self._seen = None

    def tols(self, x_new, p_new=None):
        """(probe tolerances, state tolerances) with the candidate state (and its probes)
        counted."""
        stol = self.state_tols(x_new)
        pp = self.pp if p_new is None else np.maximum(self.pp, np.abs(p_new))
        self._seen = (x_new, p_new, self._px, pp)
        ptop = float(pp.max(initial=0.0))
        return self._floor(self.rtol * np.maximum(pp, 1e-3 * ptop)), stol

    def _floor(self, tol):
        """tol + atol + 1e-300 (an atol of 0 is not added: tol ≥ 0, so it changes nothing)."""
        return (tol + self.atol if self.atol else tol) + 1e-300

    def state_tols(self, x_new):
        """The state tolerances of `tols`."""
        px = self._px = np.maximum(self.px, np.abs(x_new))
        if px.size:
            gm = np.maximum.reduceat(px[self._order], self._starts)   # each group's peak
            top = gm.max()
            gm[gm <= 1e-9 * top] = top      # a kind at rounding level only: the largest peak
            sc = np.maximum(px, 1e-3 * gm[self._gid])
        else:
            sc = px
        return self._floor(self.rtol * sc)


class Marcher:
    """Adaptive steps of one LawStepper `st` (its matrices, laws and inputs); a dense
    stepper's steps by `_DenseSteps`, a sparse one's on the transformed systems (n × n)."""

    def __init__(self, st, rtol, atol, h_max, t_stop, scales=None):
        self.st, self.h_max, self.t_stop = st, h_max, t_stop
        self.eps = 1e-7 * h_max
        self.h0 = st.ladder(h_max * 2.0 ** -6, h_max)
        self.sc = scales if scales is not None else Scales(st, rtol, atol)
        self.fac: dict = {}                   # h -> (real, complex) for the current Jacobian
        self.jac, self.fresh = None, False
        self.prev = None                      # (t1, h, X): the last step's nodes 0, c1, c2, 1
        self.h = None                         # the step the next advance starts with
        self.tstart = _time.monotonic()
        self.dense = _DenseSteps(st) if st.dense else None
        self.Cx, self.Cd = (self.dense.Cx, self.dense.Cd) if st.dense else (st.Cx, st.Cd)

    def factors(self, h, x):
        if self.jac is None:
            self.jac = self.st.J(x)
            self.fresh = True                 # taken at this step's start
            self.fac.clear()
        f = self.fac.get(h)
        if f is None:
            if len(self.fac) > 6:
                self.fac.pop(next(iter(self.fac)))
            st = self.st
            real = st.factor_with(GAMMA / h, self.jac)
            other = self.dense.stages(h, self.jac) if self.dense else st.factor_with(MU / h, self.jac)
            f = self.fac[h] = (real, other)
        return f

    def enter(self, x, t, ex=None):
        """The consistent state at t⁺ keeping the stored quantities (E·x of `x`, or `ex`, or
        the system's start when both are None); the step history is forgotten."""
        st = self.st
        st._x_guess = x
        self.prev, self.jac, self.h = None, None, None
        if ex is None:
            ex = st.e_start.copy() if x is None else st.Em @ x
        x = st.restart(ex, t, self.eps)
        self.sc.see(x, st.Cx @ x)
        return x

    def newton(self, x, t, h, lands):
        """The converged stages (w0, wc, θ) of one step, or (None, None, θ) when Newton
        fails; its start is the previous step's collocation polynomial continued."""
        st, E = self.st, self.st.Em
        real, cplx = self.factors(h, x)
        n = x.size
        times = (t + h * C[0], t + h * C[1], t + h)
        if self.prev is not None and self.prev[0] == t:
            _, h_old, X = self.prev
            Lg, _ = lagrange(1.0 + (h / h_old) * C)        # the new nodes, in the old step
            Z = X @ Lg - x[:, None]
            w0, wc = Z @ _TIR, _by_tic(Z)
        else:
            w0, wc = np.zeros(n), np.zeros(n, complex)
            Z = np.zeros((n, 3))
        d_old, theta, stol = None, 1.0, None
        BU = st.forcing(times, lands)            # the iterations share the stage times
        for _ in range(MAX_NEWTON):
            st.newton_iters += 1
            F = st.f_stages(times, x[:, None] + Z, lands, BU)
            if not np.all(np.isfinite(F)):
                return None, None, theta
            d0 = real.solve(F @ _TIR - (GAMMA / h) * (E @ w0))
            dc = np.asarray(cplx.solve(_by_tic(F) - (MU / h) * _times_complex(E, wc)))
            w0 = w0 + d0
            wc = wc + dc
            dz = np.column_stack([d0, dc.real, dc.imag]) @ T.T
            Z = Z + dz
            if stol is None:              # the scales, with the first iterate's stages counted
                stol = self.sc.tols(np.abs(x[:, None] + Z).max(axis=1))[1]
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

    def _try(self, x, t, h, lands):
        """One step from (t, x) of length h: None when Newton fails, else (θ, x(t+h), the
        embedded error vector, the probes' stage values P (and Q of the derivative probes,
        or None), the nodes X = [x, X₁, X₂, X₃] (n × 4))."""
        if self.dense is not None:
            return self.dense.step(self, x, t, h, lands)
        st = self.st
        w0, wc, theta = self.newton(x, t, h, lands)
        if w0 is None:
            return None
        wv = np.column_stack([wc.real, wc.imag])
        x_new = x + T[2, 0] * w0 + wv @ T[2, 1:]
        real, _ = self.factors(h, x)
        dz = wv @ (DDT[1:] / h) + (DDT[0] / h) * w0
        err_v = real.solve(st.Em @ dz + st.f(t, x))
        P = RadauMarch._stages(st.Cx, x, w0, wc)
        Q = RadauMarch._stages(st.Cd, x, w0, wc) if st.Cd.nnz else None
        Zs = wv @ T[:, 1:].T + np.outer(w0, T[:, 0])
        return theta, x_new, err_v, P, Q, np.column_stack([x, x[:, None] + Zs])

    def advance(self, x, t, edge, on_step=None, lands_edge=None):
        """March x from t exactly onto `edge` (a breakpoint, an output time, a knot); each
        accepted step goes to `on_step(step)` (t, h, t1, x, x_new, X: the nodes [x, X₁, X₂,
        X₃] of its collocation polynomial, P, Q, edge). `lands_edge`: the sources' values at
        the edge are their left limits (a breakpoint there); by default, unless the edge is
        the run's stop."""
        st, t_stop, h_max, sc = self.st, self.t_stop, self.h_max, self.sc
        Cx, Cd = self.Cx, self.Cd
        has_d = st.Cd.nnz > 0
        if lands_edge is None:
            lands_edge = edge < t_stop
        h = self.h0 if self.h is None else max(self.h0, min(self.h, h_max))
        while t < edge:
            h_try = min(h, edge - t)
            landing = edge - t - h_try < 1e-9 * h_try
            if landing:
                h_try = edge - t
            if edge - t <= 1e-13 * t_stop:      # (the rest of a stretch within rounding)
                break
            lands = landing and lands_edge
            tried = self._try(x, t, h_try, lands)
            if tried is None:                     # Newton failed: fresh Jacobian, half the step
                st.rejected += 1
                if self.fresh:
                    h = st.ladder(h_try / 2, h_max)
                self.jac = None
                if h_try < 1e-12 * t_stop:
                    st.laws.check_finite(x, t)
                    raise SimulationError(f"Newton's method failed at t = {t:.6g} s even with"
                                          " tiny steps: the laws of"
                                          f" {', '.join(st.laws.names[:5])} keep it from converging")
                continue
            theta, x_new, err_v, P, Q, X = tried
            p_end = P[:, -1] if Q is None else P[:, -1] + (Q @ _DL1) / h_try
            ptol, stol = sc.tols(x_new, p_end)
            e_probe = np.abs(Cx @ err_v)
            if has_d:
                e_probe = e_probe + np.abs(Cd @ err_v) / h_try
            err = max(float((e_probe / ptol).max(initial=0.0)),
                      float((np.abs(err_v) / stol).max(initial=0.0)))
            if err > 1.0 and h_try > 1e-12 * t_stop:
                st.rejected += 1
                h = st.ladder(h_try * max(0.125, 0.9 * err ** -0.25), h_max)
                continue
            h = st.ladder(h_try * min(4.0, 0.9 * max(err, 1e-8) ** -0.25), h_max)
            if theta > JAC_REUSE:
                self.jac = None                    # the next step takes a fresh Jacobian
            t_new = edge if landing else t + h_try
            if on_step is not None:
                on_step(SimpleNamespace(t=t, h=h_try, t1=t_new, x=x, x_new=x_new, X=X, P=P,
                                        Q=Q, edge=edge))
            self.prev = (t_new, h_try, X)
            t, x = t_new, x_new
            self.fresh = False
            sc.see(x, p_end)
            st.steps += 1
            if st.progress and st.steps % 200 == 0 and _time.monotonic() - self.tstart > 1:
                st.progress(t)
        if not np.all(np.isfinite(x)):
            raise SimulationError(f"the solution is not finite at t = {t:.6g} s")
        self.h = h
        return x


class _DenseSteps:
    """The steps of a dense stepper (a small network), the stage equations in their own
    coordinates, stages as rows (3 × n): Z = X − x. Newton solves (A⁻¹/h ⊗ E + I ⊗ J)·ΔZ
    = F(x + Z) − (A⁻¹/h ⊗ E)·Z with LAPACK's LU of that real 3n matrix: the transformed
    method's iterates (Z = (T ⊗ I)·W is an exact change of basis), without the transforms
    and the complex arithmetic, a third of the calls per iteration, which is what a step
    of ten unknowns costs. The sources are evaluated once per time (the scalar path)."""

    def __init__(self, st):
        from scipy.linalg import lapack

        self.getrf, self.getrs = lapack.dgetrf, lapack.dgetrs
        self.st = st
        # X·[−Gᵀ, Lᵀ] = [(−G·X)ᵀ, the laws' arguments]: one product for both
        self.n = st.Gm.shape[0]
        self.GL = np.ascontiguousarray(np.hstack([-st.Gm.T, st.Lm.T]))
        self.BT = np.ascontiguousarray(st.Bm.T)
        r = st.rows
        contiguous = r.size and np.array_equal(r, np.arange(r[0], r[0] + r.size))
        self.rows = slice(int(r[0]), int(r[0]) + r.size) if contiguous else r   # plain indexing
        self.Cx, self.Cd = st.Cx.toarray(), st.Cd.toarray()
        self.pred: dict = {}                               # h/h_old -> the predictor's weights

    def stages(self, h, J):
        """(the LU of A⁻¹/h ⊗ E + I ⊗ J, A⁻¹/h ⊗ E) for the step size h."""
        K = np.kron(_AI / h, self.st.Em)
        lu, piv, info = self.getrf(K + np.kron(np.eye(3), J))
        if info > 0:
            raise SimulationError("the network's matrix is singular at this step size")
        return lu, piv, K

    def f(self, Xt, BUt):
        """The right side f at the stages Xt (rows), B·u there given (`BUt`, or None); inside
        `step`'s np.errstate."""
        both = Xt @ self.GL
        out = both[:, :self.n]
        g, _ = self.st.laws.batch.eval(both[:, self.n:], True)
        out[:, self.rows] += g
        if BUt is not None:
            out += BUt
        return out

    def forcing(self, times, lands):
        """B·u at the times (rows), the last one's left limit when it `lands`."""
        U = self.st.sources(times, lands)
        return None if U is None else U @ self.BT

    def newton(self, mr, x, t, h, lands, lu, piv, K):
        """The converged stage increments Z (3 × n), θ and f(t, x) (for the error estimate:
        evaluated with the first iterate's stages, one pass of the laws for both), or
        (None, θ, None)."""
        st, sc = self.st, mr.sc
        n = x.size
        times = (t, t + h * C[0], t + h * C[1], t + h)
        if mr.prev is not None and mr.prev[0] == t:
            _, h_old, X = mr.prev
            r = h / h_old
            Lt = self.pred.get(r)
            if Lt is None:
                if len(self.pred) > 32:
                    self.pred.clear()
                Lt = self.pred[r] = np.ascontiguousarray(lagrange(1.0 + r * C)[0].T)
            z = (Lt @ X.T - x).reshape(-1)               # the new nodes, in the old step
        else:
            z = np.zeros(3 * n)
        d_old, theta, stol, f0 = None, 1.0, None, None
        BU = self.forcing(times, lands)       # at t and the stage times, for every iteration
        getrs = self.getrs
        for _ in range(MAX_NEWTON):
            st.newton_iters += 1
            if f0 is None:                    # the first: the stages and the step's start
                Xa = np.empty((4, n))
                Xa[0] = x
                np.add(x, z.reshape(3, n), out=Xa[1:])
                Fa = self.f(Xa, BU)
                f0, F = Fa[0], Fa[1:]
                BU = None if BU is None else BU[1:]
            else:
                F = self.f(x + z.reshape(3, n), BU)
            dz = getrs(lu, piv, (F - (K @ z).reshape(3, n)).reshape(-1))[0]
            z = z + dz
            if stol is None:              # the scales, with the first iterate's stages counted
                stol = sc.state_tols(np.abs(x + z.reshape(3, n)).max(axis=0))
            dnorm = float((np.abs(dz.reshape(3, n)) / stol).max())
            if not math.isfinite(dnorm):  # F not finite (the LU's solves carry a nan or an
                return None, theta, None  # inf of F into Δ, and the max carries it on)
            if d_old is not None:
                theta = dnorm / d_old if d_old > 0 else 0.0
                if theta >= 0.99:
                    return None, theta, None
                if theta / (1 - theta) * dnorm <= KAPPA:
                    return z.reshape(3, n), theta, f0
            elif dnorm <= 1e-3 * KAPPA:
                return z.reshape(3, n), 0.0, f0
            d_old = dnorm
        return None, theta, None

    def step(self, mr, x, t, h, lands):
        """As `Marcher._try`, on the dense matrices (floating-point errors ignored: the laws
        give nan outside their domains, and Newton and the march test what they get)."""
        real, (lu, piv, K) = mr.factors(h, x)
        with np.errstate(all="ignore"):
            return self._step(mr, x, t, h, lands, real, lu, piv, K)

    def _step(self, mr, x, t, h, lands, real, lu, piv, K):
        Z, theta, f0 = self.newton(mr, x, t, h, lands, lu, piv, K)
        if Z is None:
            return None
        st = self.st
        Xt = np.empty((4, x.size))
        Xt[0] = x
        np.add(x, Z, out=Xt[1:])
        x_new = Xt[3].copy()                       # stiffly accurate: X₃ = x(t + h)
        err_v = real.solve(st.Em @ ((DD / h) @ Z) + f0)
        X = Xt.T
        P = self.Cx @ X
        Q = self.Cd @ X if st.Cd.nnz else None
        return theta, x_new, err_v, P, Q, X
