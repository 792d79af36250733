"""Exponential integration of the reduced ODE ẏ = A·y + b(t) for small networks.

Over a step of length h the homogeneous part is exact, y ← e^{Ah}·y, and the forcing is
integrated exactly against the source's Gauss–Legendre interpolant:

    ∫₀ʰ e^{A(h−s)} b(s) ds  ≈  Σ_j W_j · b(c_j h),   W_j = Σ_i a_ji · i! · h · φ_{i+1}(hA),

with the φ-functions from one matrix exponential of a block matrix (Van Loan), computed
once per distinct step length. The forcing is known in advance (it does not depend on y),
so it is evaluated for every step at once; only y ← Φy + g is a loop. Stiffness costs
nothing; the only error is the interpolation of b, estimated by repeating each segment
with two more nodes and halving the step until every probe is within rtol × its peak.

The work is bounded. Memory: a pass holds at most WORK numbers of forcing at once (long
segments are marched in chunks, with the same arithmetic). Time: a halved pass over a
segment takes at most MAX_SUBSTEPS substeps, and the halvings of a run RUN_SUBSTEPS in all
(one substep per output step is always allowed); a drive too fast to resolve within them
is a SimulationError that says so, not hours and a MemoryError. Long
passes of many substeps per output step add the forcing of one output step's substeps
first (y ← e^{A·span}·y + Σ_j Φ^{m−1−j}·g_j, vectorised over the output steps), so the loop
in Python runs once per output step, not once per substep.

Below rtol 1e-10 the weights come without the cancellation of the Lagrange coefficients
a_ji (about 7·10³ for eight nodes, so W had relative errors near 1e-12 and halving could
never bring the estimate below that): i!·φ_{i+1}(Z) = Σ_{k<d} i!/(i+1+k)!·Z^k + i!·Z^d·φ_{i+1+d}(Z),
and Σ_i a_ji·i!/(i+1+k)! = ∫ ℓ_j(σ)(1−σ)^k/k! dσ = w_j (1−c_j)^k/k!, the Gauss weights
exactly. Where the estimate still stops falling when the step is halved (a quadrature error
falls by 2^12 per halving), it is the rounding of the recurrence itself: the result is
accepted there, as accurate as double precision allows.
"""
from __future__ import annotations

import math

import numpy as np
import scipy.linalg as la

from ...errors import SimulationError
from .segments import piecewise

NODES = 6            # Gauss–Legendre nodes per step (the check uses NODES + 2)
MAX_HALVINGS = 12
WORK = 2 ** 20       # forcing numbers (states or inputs × substeps × nodes) a march holds at once
MAX_SUBSTEPS = 2 ** 20   # substeps of one pass over one segment
RUN_SUBSTEPS = 2 ** 24   # substeps the halvings of a whole run may add, every pass counted
BLOCKED = 2 ** 15    # passes of more substeps than this (and ≥ 2 per output step) are blocked
ACCURATE_RTOL = 1e-10    # below this rtol the weights are computed without cancellation
TAYLOR = 4           # terms split off the φ-functions for the accurate weights
ROUNDING = 1e-10     # an estimate below this (of the peaks) that halving does not lower is rounding


def _gauss(q: int):
    """Nodes on [0, 1] and the monomial coefficients of their Lagrange polynomials."""
    x, _ = np.polynomial.legendre.leggauss(q)
    c = (x + 1.0) / 2.0
    V = np.vander(c, q, increasing=True)          # V[j, i] = c_j^i
    coef = np.linalg.inv(V)                       # ℓ_j(σ) = Σ_i coef[i, j] σ^i
    return c, coef


class Propagator:
    """Φ = e^{Ah} and the quadrature weights W_j for one step length h (cached by h).

    `accurate`: the weights without the cancellation of the Lagrange coefficients (where
    ‖hA‖₁ ≤ 1; a stiffer step keeps the plain formula)."""

    def __init__(self, A: np.ndarray, q: int, accurate: bool = False):
        self.A, self.q, self.accurate = A, q, accurate
        self.c, self.coef = _gauss(q)
        self.w = np.polynomial.legendre.leggauss(q)[1] / 2.0
        self.cache: dict = {}

    def at(self, h: float):
        hit = self.cache.get(h)
        if hit is not None:
            return hit
        r, q = self.A.shape[0], self.q
        Z = self.A * h
        d = TAYLOR if self.accurate and np.abs(Z).sum(axis=0).max(initial=0.0) <= 1.0 else 0
        nb = q + 1 + d
        M = np.zeros((r * nb, r * nb))
        M[:r, :r] = Z
        eye = np.eye(r)
        for k in range(nb - 1):
            M[k * r:(k + 1) * r, (k + 1) * r:(k + 2) * r] = eye
        X = la.expm(M)
        phi = [X[:r, k * r:(k + 1) * r] for k in range(nb)]   # φ_0 = e^{Ah}, φ_k(hA)
        if d == 0:
            # ∫₀ʰ e^{A(h−s)} (s/h)^i ds = i!·h·φ_{i+1}(hA)
            mono = [math.factorial(i) * h * phi[i + 1] for i in range(q)]
            W = [sum(self.coef[i, j] * mono[i] for i in range(q)) for j in range(q)]
        else:
            powers = [eye]
            for _ in range(d):
                powers.append(powers[-1] @ Z)
            W = []
            for j in range(q):
                head = sum(self.w[j] * (1.0 - self.c[j]) ** k / math.factorial(k) * powers[k]
                           for k in range(d))
                rest = sum(self.coef[i, j] * math.factorial(i) * phi[i + 1 + d] for i in range(q))
                W.append(h * (head + powers[d] @ rest))
        if len(self.cache) > 256:
            self.cache.clear()
        self.cache[h] = (phi[0], np.stack(W))                   # W: q × r × r
        return self.cache[h]


class Exponential:
    """Integrates the reduced system exactly but for the forcing's interpolation."""

    def __init__(self, integrator):
        self.it = integrator            # an ode.Integrator: inputs, probes, forcing, start, jumps
        self.A = integrator.A
        self.props = {q: Propagator(self.A, q) for q in (NODES, NODES + 2)}
        self.width = max(self.A.shape[0], len(integrator.inputs.waves), 1)
        self.substeps = 0               # the halvings' substeps in this run, both passes
        self._full: dict = {}           # e^{A·span} of the blocked passes
        self.floor = None               # the largest estimate accepted as rounding (of the peaks)

    def forcing(self, times: np.ndarray) -> np.ndarray:
        """b(t) = Σ_k B_k·u⁽ᵏ⁾(t) at many times at once: r × len(times)."""
        out = np.zeros((self.A.shape[0], times.size))
        for k, B in self.it.forcing:
            out += B @ self.it.inputs.at(times, k)
        return out

    def march(self, y, starts, hs, q):
        """States after each step (lengths hs, from the start times): r × (n + 1)."""
        prop = self.props[q]
        r, n = self.A.shape[0], starts.size
        times = (starts[:, None] + hs[:, None] * prop.c[None, :]).ravel()
        b = self.forcing(times).reshape(r, n, q)
        g = np.empty((r, n))
        phis = [None] * n
        for h in np.unique(hs):
            Phi, W = prop.at(float(h))
            sel = np.nonzero(hs == h)[0]
            g[:, sel] = np.einsum("jab,bnj->an", W, b[:, sel, :])   # Σ_j W_j b(t + c_j h)
            for k in sel:
                phis[k] = Phi
        Y = np.empty((r, n + 1))
        Y[:, 0] = y
        for k in range(n):
            Y[:, k + 1] = phis[k] @ Y[:, k] + g[:, k]
        return Y

    def run(self, grid, t_stop, rtol, atol=None):
        """Probe values on `grid`, each within rtol × its peak (interpolation error checked)."""
        it = self.it
        if rtol < ACCURATE_RTOL:
            self.props = {q: Propagator(self.A, q, accurate=True) for q in (NODES, NODES + 2)}
        grid = np.asarray(grid, float)
        out = np.empty((it.probes.Py.shape[0], grid.size))

        def advance(y, seg):
            te = grid[seg.sel]
            knots = np.unique(np.concatenate([[seg.a], te, [seg.b]]))
            Yk = self._segment(y, knots, rtol, atol)
            # probes at the grid points (knots include them)
            pos = np.searchsorted(knots, te)
            if te.size:
                out[:, seg.sel] = it.probes.values(Yk[:, pos], te, it.inputs)
            return Yk[:, -1]

        piecewise(it.inputs, grid, t_stop, it.start_state(), it.enter, advance)
        return out

    @property
    def used(self) -> str:
        """The method's name for the result (and what it could not reach, said, not hidden)."""
        if self.floor:   # rtol below what double precision allows here
            return f"exponential (at the rounding floor, about {self.floor:.1g} of the peaks)"
        return "exponential"

    def states(self, y, knots, spans, m, q):
        """States at the knots after m equal substeps per span, q nodes each: r × len(knots).

        Up to BLOCKED substeps (or with one per span) the march of every substep, in chunks
        of at most WORK forcing numbers (the arithmetic of one march over all of them);
        beyond, the blocked march."""
        n = spans.size
        if m > 1 and n * m > BLOCKED:
            return self._blocked(y, knots, spans, m, q)
        out = np.empty((self.A.shape[0], n + 1))
        out[:, 0] = y
        per = max(1, WORK // (q * self.width * m))      # spans per chunk
        progress = self.it.progress
        for i0 in range(0, n, per):
            if progress is not None:        # the run's progress; a caller may stop it there
                progress(float(knots[i0]))
            sp = spans[i0:i0 + per]
            starts = (knots[i0:i0 + sp.size, None] + sp[:, None] * (np.arange(m)[None, :] / m)).ravel()
            hs = np.repeat(sp / m, m)
            Y = self.march(out[:, i0], starts, hs, q)
            out[:, i0 + 1:i0 + 1 + sp.size] = Y[:, m::m]
        return out

    def _blocked(self, y, knots, spans, m, q):
        """states() for many substeps per span: the forcing of a span's m substeps summed
        first, G = Σ_j Φ^{m−1−j}·g_j (one matrix product per substep index, for all spans at
        once), then y ← e^{A·span}·y + G once per span."""
        prop = self.props[q]
        r, n = self.A.shape[0], spans.size
        out = np.empty((r, n + 1))
        out[:, 0] = y
        frac = np.arange(m) / m
        per = max(1, WORK // (q * self.width * m))
        progress = self.it.progress
        for i0 in range(0, n, per):
            if progress is not None:
                progress(float(knots[i0]))
            sp = spans[i0:i0 + per]
            c = sp.size
            hs = sp / m
            starts = knots[None, i0:i0 + c] + sp[None, :] * frac[:, None]          # m × c
            times = starts[None, :, :] + hs[None, None, :] * prop.c[:, None, None]  # q × m × c
            b = self.forcing(times.ravel()).reshape(r, q, m, c)
            G = np.empty((r, c))
            full = [None] * c
            for h in np.unique(hs):
                Phi, W = prop.at(float(h))
                sel = np.nonzero(hs == h)[0]
                bs = b if sel.size == c else b[:, :, :, sel]
                # g[a, j, k] = Σ_l W_l · b(node l of substep j of span k)
                g = sum(W[l] @ bs[:, l].reshape(r, -1) for l in range(q)).reshape(r, m, sel.size)
                acc = g[:, 0, :].copy()
                for j in range(1, m):
                    acc = Phi @ acc
                    acc += g[:, j, :]
                G[:, sel] = acc
                span = float(sp[sel[0]])
                E = self._full.get(span)
                if E is None:
                    if len(self._full) > 256:
                        self._full.clear()
                    E = self._full[span] = la.expm(self.A * span)
                for k in sel:
                    full[k] = E
            for k in range(c):
                out[:, i0 + k + 1] = full[k] @ out[:, i0 + k] + G[:, k]
        return out

    def _segment(self, y, knots, rtol, atol):
        """States at the knots of one smooth segment, substeps halved until converged."""
        it = self.it
        # grid spacings differ in their last bits; one propagator serves them all
        spans = np.array([float(f"{h:.11g}") for h in np.diff(knots)])
        best = prev = None
        for m_exp in range(MAX_HALVINGS + 1):
            m = 2 ** m_exp
            n_sub = spans.size * m
            if m > 1 and (n_sub > MAX_SUBSTEPS or self.substeps + 2 * n_sub > RUN_SUBSTEPS):
                self._refuse(knots, rtol, m_exp, prev, n_sub)
            if m > 1:
                self.substeps += 2 * n_sub
            Y1 = self.states(y, knots, spans, m, NODES)
            Y2 = self.states(y, knots, spans, m, NODES + 2)
            P1 = it.probes.Py @ Y1
            P2 = it.probes.Py @ Y2
            scale = np.abs(P2).max(axis=1, keepdims=True)
            floor = max(float(scale.max(initial=0.0)), 1e-300) * 1e-3 * rtol + (atol or 0.0)
            err = np.abs(P1 - P2) / (rtol * scale + floor) if P1.size else np.zeros(1)
            e = float(err.max(initial=0.0))
            if e <= 0.1:
                return Y2
            if not np.isfinite(e):    # the solution overflows: no step cures that (the caller says so)
                return Y2
            # halving no longer helps (a quadrature error would have fallen 4096-fold) and
            # the estimate is at the rounding level: what double precision allows, accepted
            if prev is not None and e > 0.5 * prev and e * rtol <= ROUNDING:
                low, Y = min(best, (e, Y2), key=lambda p: p[0])
                self.floor = max(self.floor or 0.0, low * rtol)
                return Y
            if best is None or e < best[0]:
                best = (e, Y2)
            prev = e
        self._refuse(knots, rtol, MAX_HALVINGS + 1, prev, None)

    def _refuse(self, knots, rtol, halvings, est, n_sub):
        """The promise cannot be kept within the bounds: say where, how far and why."""
        a, b = float(knots[0]), float(knots[-1])
        got = f"; the error estimate is still {est * rtol:.2g} of the probes' peaks" if est else ""
        if n_sub is None:
            why = f"the step halved {halvings - 1} times"
        elif n_sub > MAX_SUBSTEPS:
            why = (f"halving the step {halvings} times would take {n_sub:.3g} substeps in one pass"
                   f" (at most {MAX_SUBSTEPS:.3g})")
        else:
            why = (f"the run has taken {self.substeps:.3g} substeps and the next halving would"
                   f" pass {RUN_SUBSTEPS:.3g}")
        raise SimulationError(
            f"the sources vary too fast to integrate to rtol {rtol:g} between t = {a:.6g} s and"
            f" {b:.6g} s: {why}{got}",
            hint="a larger rtol, a shorter stop, or a slower source (the substeps needed grow with"
                 " the stop time times the fastest source frequency)")
