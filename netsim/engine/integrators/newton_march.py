"""The steps of Radau IIA with simplified Newton (integrators.newton): one `Marcher` per run
holds the Jacobian and its factors, the scales and the last step's collocation polynomial,
and marches a state from t to any later time exactly onto it (`advance`), handing each
accepted step to a callback (the run samples its probes there; a switched run collects the
state at its detection knots).

Newton (Hairer & Wanner IV.8): the stage increments Z = (T ⊗ I)·W solve, in the basis of
A⁻¹'s eigenvectors, one real system with γ/h·E + J and one complex with (α − iβ)/h·E + J,
J = G − S·diag(g')·L taken at a step's start and kept while Newton contracts faster than
JAC_REUSE. Its start is the last step's collocation polynomial continued; it stops when its
estimated remaining error is below KAPPA of the tolerance, and a step whose Newton does not
converge in MAX_NEWTON iterations is tried again with a fresh Jacobian, then at half the
length. The local error is Radau5's embedded estimate on the probes and the states.
"""
from __future__ import annotations

import time as _time
from types import SimpleNamespace

import numpy as np

from ...errors import SimulationError
from .radau5 import DDT, GAMMA, MU, C, RadauMarch, T, TI, lagrange

MAX_NEWTON = 8         # iterations of one step's simplified Newton before it is retried
KAPPA = 0.03           # Newton stops when its estimated remaining error is below κ × the tolerance
JAC_REUSE = 0.1       # keep the Jacobian for the next step while Newton contracts faster than this
_DL1 = lagrange(1.0)[1][:, 0]     # the collocation polynomial's slope at the step's end
_TIR = TI[0]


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
            g = float(px[sel].max(initial=0.0))
            if g <= 1e-9 * top:          # a kind of state at rounding level only (velocities
                g = top                  # at rest): held against the largest peak instead
            sc[sel] = np.maximum(px[sel], 1e-3 * g)
        stol = self.rtol * sc + self.atol + 1e-300
        pp = self.pp if p_new is None else np.maximum(self.pp, np.abs(p_new))
        ptop = float(pp.max(initial=0.0))
        ptol = self.rtol * np.maximum(pp, 1e-3 * ptop) + self.atol + 1e-300
        return ptol, stol


class Marcher:
    """Adaptive steps of one LawStepper `st` (its matrices, laws and inputs)."""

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
            f = self.fac[h] = (st.factor_with(GAMMA / h, self.jac), st.factor_with(MU / h, self.jac))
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

    def advance(self, x, t, edge, on_step=None, lands_edge=None):
        """March x from t exactly onto `edge` (a breakpoint, an output time, a knot); each
        accepted step goes to `on_step(step)` (t, h, t1, x, x_new, w0, wc, P, Q, edge).
        `lands_edge`: the sources' values at the edge are their left limits (a breakpoint
        there); by default, unless the edge is the run's stop."""
        st, t_stop, h_max = self.st, self.t_stop, self.h_max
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
            w0, wc, theta = self.newton(x, t, h_try, lands)
            if w0 is None:                        # Newton failed: fresh Jacobian, half the step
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
            wv = np.column_stack([wc.real, wc.imag])
            x_new = x + T[2, 0] * w0 + wv @ T[2, 1:]
            real, _ = self.factors(h_try, x)
            dz = wv @ (DDT[1:] / h_try) + (DDT[0] / h_try) * w0
            err_v = real.solve(st.Em @ dz + st.f(t, x))
            P = RadauMarch._stages(st.Cx, x, w0, wc)
            Q = RadauMarch._stages(st.Cd, x, w0, wc) if st.Cd.nnz else None
            p_end = P[:, -1] if Q is None else P[:, -1] + (Q @ _DL1) / h_try
            ptol, stol = self.sc.tols(x_new, p_end)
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
                self.jac = None                    # the next step takes a fresh Jacobian
            t_new = edge if landing else t + h_try
            if on_step is not None:
                on_step(SimpleNamespace(t=t, h=h_try, t1=t_new, x=x, x_new=x_new, w0=w0,
                                        wc=wc, P=P, Q=Q, edge=edge))
            Zs = wv @ T[:, 1:].T + np.outer(w0, T[:, 0])
            self.prev = (t_new, h_try, np.column_stack([x, x[:, None] + Zs]))
            t, x = t_new, x_new
            self.fresh = False
            self.sc.see(x, p_end)
            st.steps += 1
            if st.progress and st.steps % 200 == 0 and _time.monotonic() - self.tstart > 1:
                st.progress(t)
        if not np.all(np.isfinite(x)):
            raise SimulationError(f"the solution is not finite at t = {t:.6g} s")
        self.h = h
        return x
