"""Radau IIA of order 5 on the sparse descriptor system `E·ẋ + G·x = B·u`, for large
index-1 networks: an L-stable, stiffly accurate collocation method with three stages.

Why: the trapezoidal rule's phase error grows as (ωh)²/12 per unit time, so a wave that
travels down a long chain collects it over every section, and matching a fine fixed-step
run needs ten times more steps than its local error suggests. Radau IIA's error is of
order h⁵ and its stages satisfy the algebraic constraints exactly, so a 10⁴-mass chain is
as accurate as ngspice's 10⁴ trapezoidal steps in about a thousand steps.

How (Hairer & Wanner, Solving ODEs II, IV.8): the network is linear, so the stage
equations `(A⁻¹/h ⊗ E + I ⊗ G)·Z = −1 ⊗ G·xₙ + U` are solved exactly, not iterated. A⁻¹
has one real eigenvalue γ and a complex pair α ± iβ: after the change of basis T the
system splits into one real solve with `γ/h·E + G` and one complex solve with
`(α − iβ)/h·E + G`, both factored once per step size (binary ladder, as the trapezoid's).
The local error comes from Radau5's embedded formula (one more solve with the real
matrix), measured on the probes (rtol × each probe's peak) and on every state against its
own peak (a wave that has not reached a probe yet still counts). Steps longer than 16
output steps (up to 64) must also bring the estimate down as (16Δt/h)³: the error a long
step makes in a travelling wave adds up over every later step (a 10⁴-mass chain's far end
was 11× off its promise with plain control at 64Δt, within it with this rule). Output
samples come from the collocation polynomial, evaluated in probe space.
"""
from __future__ import annotations

import math
import time as _time

import numpy as np

from ...errors import SimulationError
from .segments import piecewise

MAX_OUT = 64             # the longest step, in output steps
UNIT_POW = 3.0          # beyond 16 output steps the estimate must also fall as (16Δt/h)^3
HOLD = 8                 # accepted steps without growth after a rejection
START = 6                # the first step after a restart: the longest / 2**START
LOCAL = 1.0              # the embedded estimate's tolerance, as a fraction of rtol × peak
LABEL = "radau5 (sparse Radau IIA, {solver})"
_S6 = math.sqrt(6.0)
C = np.array([(4 - _S6) / 10, (4 + _S6) / 10, 1.0])                 # collocation nodes
A = np.array([[(88 - 7 * _S6) / 360, (296 - 169 * _S6) / 1800, (-2 + 3 * _S6) / 225],
              [(296 + 169 * _S6) / 1800, (88 + 7 * _S6) / 360, (-2 - 3 * _S6) / 225],
              [(16 - _S6) / 36, (16 + _S6) / 36, 1 / 9]])
DD = np.array([-(13 + 7 * _S6) / 3, (-13 + 7 * _S6) / 3, -1 / 3])   # embedded error weights


def _basis():
    """T with A⁻¹·T = T·diag(γ, [[α, β], [−β, α]]), its inverse, γ and α − iβ."""
    lam, V = np.linalg.eig(np.linalg.inv(A))
    ir = int(np.argmin(np.abs(lam.imag)))
    ic = next(i for i in range(3) if i != ir and lam[i].imag > 0)
    T = np.column_stack([V[:, ir].real, V[:, ic].real, V[:, ic].imag])
    return T, np.linalg.inv(T), float(lam[ir].real), complex(np.conj(lam[ic]))


T, TI, GAMMA, MU = _basis()
# the error estimate's weights on Z = T·W, folded: Σ DD_i·Z_i = Σ_j (DD·T)_j W_j
DDT = DD @ T
# the Lagrange basis of the collocation polynomial on the nodes 0, c1, c2, 1 (in units of h)
_NODES = np.concatenate([[0.0], C])
_VANDER_INV = np.linalg.inv(np.vander(_NODES, 4, increasing=True))


def lagrange(s):
    """Values and s-derivatives of the four Lagrange polynomials at s (each shape (4, len(s))).

    The powers are laid out by hand (s, s·s, (s·s)·s: numpy's vander's products, in its
    order) rather than by vander and column_stack, whose per-call checks cost more than the
    arithmetic: the steppers call this once for each step's samples."""
    s = np.asarray(s, float).reshape(-1)
    V, dV = np.empty((s.size, 4)), np.empty((s.size, 4))
    V[:, 0], V[:, 1], dV[:, 0], dV[:, 1] = 1.0, s, 0.0, 1.0
    np.multiply(s, s, out=V[:, 2])
    np.multiply(V[:, 2], s, out=V[:, 3])
    np.multiply(2, s, out=dV[:, 2])
    np.multiply(3 * s, s, out=dV[:, 3])
    return (V @ _VANDER_INV).T, (dV @ _VANDER_INV).T


class RadauMarch:
    """The Radau IIA march of one Stepper (it lends factorizations, inputs and probe maps).

    A step costs one real and one complex solve, one more real solve for the error, two
    sparse products and about fifteen passes over the state; the stage values are kept
    in probe space only (a few numbers each), the new state in full.
    """

    def __init__(self, stepper):
        st = self.st = stepper
        self.cache: dict = {}
        # the rows of B that any source drives, and B on them (dense: a few numbers)
        rows = np.unique(st.B.tocoo().row)
        self.rows, self.Bsub = rows, st.B[rows].toarray()
        self.tir, self.tic = TI[0], TI[1] + 1j * TI[2]      # rows of TI for W₀ and W₁ + iW₂
        self.has_d = st.Cd.nnz > 0

    def factors(self, h):
        """(γ/h·E + G, (α − iβ)/h·E + G) factored, cached by h (least recently used out
        first; as many as about 600 MB of factors hold, at least 4, at most 24)."""
        f = self.cache.pop(h, None)
        if f is not None:
            self.cache[h] = f            # most recently used last
        else:
            from .linsolve import Factored, cache_limit

            st = self.st
            while len(self.cache) >= cache_limit(st.E.nnz + st.G.nnz, 3, 6e8):
                self.cache.pop(next(iter(self.cache)))
            real = Factored(st.pencil.combine(GAMMA / h, 1.0), st.band)
            cplx = Factored(st.pencil.combine(MU / h, 1.0), st.band)
            f = self.cache[h] = (real, cplx)
        return f

    def known(self, h, h_max):
        """h, or a step size already factored (a rung of the ladder or an earlier landing
        step) within rounding of it: landing steps differ in their last bits."""
        for k in [self.st.ladder(h * (1 + 1e-9), h_max), *self.cache]:
            if abs(k - h) <= 1e-9 * h:
                return k
        return h

    def step(self, x, t, h, lands, fine):
        """One step from (t, x): x(t+h), the error vector, and the probe-space stage values
        (Cx·[x, X₁, X₂, X₃], and Cd·[...] when derivative probes exist)."""
        st = self.st
        real, cplx = self.factors(h)
        gx = st.G @ x
        # right-hand sides R_i = −G·x + B·u(t + c_i h), in the basis T: TI·R
        r0 = gx * -self.tir.sum()
        rc = gx * -self.tic.sum()
        if st.inputs.waves:
            U = np.column_stack([st.u(t + C[0] * h), st.u(t + C[1] * h), st.u(t + h, lands)])
            r0[self.rows] += self.Bsub @ (U @ self.tir)
            rc[self.rows] += self.Bsub @ (U @ self.tic)
        w0 = real.solve(r0)
        wc = np.ascontiguousarray(cplx.solve(rc))
        wv = wc.view(np.float64).reshape(-1, 2)               # columns W₁, W₂: one BLAS pass
        x_new = wv @ T[2, 1:]
        x_new += T[2, 0] * w0
        x_new += x
        # Radau5's embedded estimate: (γ/h·E + G)⁻¹·(f(t, x) + E·Σ DD_i Z_i / h)
        dz = wv @ (DDT[1:] / h)
        dz += (DDT[0] / h) * w0
        ez = st.E @ dz
        ez -= gx
        if st.inputs.waves:
            ez[self.rows] += self.Bsub @ st.u(t)
        err = real.solve(ez)
        if fine:   # first step or after a rejection: filter the stiff part once more
            ez -= st.G @ err
            err = real.solve(ez)
        stages = self._stages(st.Cx, x, w0, wc)
        dstages = self._stages(st.Cd, x, w0, wc) if self.has_d else None
        return x_new, err, stages, dstages

    @staticmethod
    def _stages(Cm, x, w0, wc):
        """Cm·[x, X₁, X₂, X₃] from Cm·x and Cm·W (X_i = x + Σ_j T_ij W_j; wc = W₁ + iW₂)."""
        cc = Cm @ wc                                          # contiguous, no copies of views
        cw = np.column_stack([Cm @ w0, cc.real, cc.imag])     # (m, 3)
        cx = Cm @ x
        return np.column_stack([cx, cx[:, None] + cw @ T.T])  # (m, 4)


def march(st, grid, t_stop, ptol, stol, rtol=None):
    """Step over [0, t_stop] with Radau IIA; probe values on `grid` (m_probes × len(grid)),
    each probe's local error within LOCAL·ptol, each state's within LOCAL·stol (`rtol`, the
    trapezoid's concern, is not needed: the tolerances carry it)."""
    ptol, stol = LOCAL * ptol, LOCAL * stol
    rm = st.radau = RadauMarch(st)                 # kept for inspection (benchmarks)
    inv_stol = 1.0 / stol
    out = np.empty((st.Cx.shape[0], grid.size))
    h_max = max(min(t_stop / 16, MAX_OUT * (grid[1] - grid[0]) if grid.size > 1 else t_stop), 1e-300)
    h_unit = min(h_max, 16 * (grid[1] - grid[0]) if grid.size > 1 else h_max)
    eps = 1e-7 * h_max
    h0 = st.ladder(h_max * 2.0 ** -START, h_max)
    tstart = _time.monotonic()
    now = {"t": 0.0, "gi": 0, "h_prev": None}      # what one stretch hands the next

    def enter(x, seg):
        """Onto the constraints at t+, keeping the stored quantities E·x."""
        return st.restart(st.e_start.copy() if x is None else st.E @ x, now["t"], eps)

    def advance(x, seg):
        """The steps of one stretch, to its breakpoint `seg.b`; x there."""
        edge, t, gi, h_prev = seg.b, now["t"], now["gi"], now["h_prev"]
        h = h0 if h_prev is None else max(h0, st.ladder(h_prev / 4, h_max))
        fine, hold = True, 0
        while t < edge:
            h_try = min(h, edge - t)
            landing = edge - t - h_try < 1e-9 * h_try
            if landing:                 # this step ends on the breakpoint
                h_try = rm.known(edge - t, h_max)
            if h_try <= 1e-13 * t_stop:
                t = edge
                break
            lands = landing and edge < t_stop
            x_new, err_v, P, Q = rm.step(x, t, h_try, lands, fine)
            e_probe = np.abs(st.Cx @ err_v)
            if rm.has_d:
                e_probe = e_probe + np.abs(st.Cd @ err_v) / h_try
            np.abs(err_v, out=err_v)
            err_v *= inv_stol
            err = max(float(np.max(e_probe / ptol, initial=0.0)), float(err_v.max(initial=0.0)))
            q = 4.0                  # the estimate grows as h⁴
            if h_try > h_unit:       # beyond 16 output steps: also by (h/h_unit)^UNIT_POW
                err *= (h_try / h_unit) ** UNIT_POW
                q += UNIT_POW
            if err > 1.0 and h_try > 1e-12 * t_stop:
                st.rejected += 1
                h = st.ladder(h_try * max(0.125, 0.9 * err ** (-1 / q)), h_max)
                fine, hold = True, HOLD      # and no growth for a while: no rung see-saw
                continue
            h = st.ladder(h_try * min(4.0, 0.9 * max(err, 1e-8) ** (-1 / q)), h_max)
            if hold:
                h, hold = min(h, h_try), hold - 1
            fine = False
            t_new = edge if landing else t + h_try
            closing = t_stop if edge == t_stop else edge - 1e-12 * t_stop   # a jump's sample waits
            hi = min(t_new + 1e-12 * t_stop, closing)
            g1 = gi
            while g1 < grid.size and grid[g1] <= hi:
                g1 += 1
            if g1 > gi:
                _sample(st, out, grid, gi, g1, t, h_try, P, Q)
                gi = g1
            t, x = t_new, (x_new if st.ftz else st.flush(x_new))   # the processor flushes, or we do
            h_prev = h_try
            st.steps += 1
            if st.progress and st.steps % 200 == 0 and _time.monotonic() - tstart > 1:
                st.progress(t)
        if not np.all(np.isfinite(x)):
            raise SimulationError(f"the solution is not finite at t = {t:.6g} s")
        now.update(t=t, gi=gi, h_prev=h_prev)
        return x

    x = piecewise(st.inputs, None, t_stop, None, enter, advance)
    return fill_last(st, out, grid, now["gi"], x)


def fill_last(st, out, grid, gi, x):
    """The output times from grid[gi] on (those at the run's end, not yet sampled) from the
    final state x; returns `out`."""
    while gi < grid.size:
        out[:, gi] = st.probes(x, np.zeros_like(x), grid[gi])
        gi += 1
    return out


def _sample(st, out, grid, g0, g1, t, h, P, Q):
    """Probe values at grid[g0:g1] from the step's collocation polynomial, whose values at
    the nodes 0, c₁, c₂, 1 are P (= Cx·[x, X₁, X₂, X₃]) and Q (the same through Cd)."""
    tq = grid[g0:g1]
    L, dL = lagrange((tq - t) / h)
    vals = P @ L
    if Q is not None:
        vals = vals + (Q @ dL) / h
    out[:, g0:g1] = vals + st.feedthrough(tq)
