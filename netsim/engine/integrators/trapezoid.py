"""The adaptive trapezoidal rule on `E·ẋ + G·x = B·u` (`method: trapezoid`), one scheme of
the sparse stepper (sparse.py lends it factorizations, inputs, probe maps and restarts).

The local error of each step is estimated from the third divided difference of the
solution and controlled on the probes (each within rtol × its peak, the contract's
promise) with a looser guard on the whole state. Only the probes are recorded,
interpolated onto the output grid with cubic Hermite polynomials.
"""
from __future__ import annotations

import math
import time as _time

import numpy as np

from ...errors import SimulationError
from .segments import piecewise

STATE_GUARD = 30.0       # whole-state error may be this many times looser than the probes'
LOCAL = 0.03             # local error per step, as a fraction of the promised global error
LABEL = "trapezoid ({solver})"


def march(st, grid, t_stop, ptol, stol, rtol):
    """Step over [0, t_stop] with the trapezoidal rule; probe values on `grid`, the local
    error per step kept well below the promise `ptol` (about the global error); `stol`,
    the states' tolerance, is radau5's concern only."""
    return TrapezoidMarch(st, grid, t_stop, LOCAL * ptol, rtol).run()


class TrapezoidMarch:
    """The march of one Stepper: the state between stretches (t, x, ẋ, next output sample)
    and one stretch's steps (`advance`)."""

    def __init__(self, st, grid, t_stop, ptol, rtol):
        self.st, self.grid, self.t_stop, self.ptol, self.rtol = st, grid, t_stop, ptol, rtol
        self.out = np.empty((st.Cx.shape[0], grid.size))
        self.h_max = max(min(t_stop / 16, 16 * (grid[1] - grid[0]) if grid.size > 1 else t_stop), 1e-300)
        self.eps = 1e-7 * self.h_max
        self.xd, self.t, self.gi = np.zeros(st.E.shape[0]), 0.0, 0
        self.h0 = st.ladder(self.h_max * min(2.0 ** -10, math.sqrt(rtol) / 4), self.h_max)
        self.tstart = _time.monotonic()
        self._herm_key, self._herm = None, None

    def run(self):
        st, grid = self.st, self.grid
        x = piecewise(st.inputs, None, self.t_stop, None, self.enter, self.advance)
        while self.gi < grid.size:
            self.out[:, self.gi] = st.probes(x, self.xd, grid[self.gi])
            self.gi += 1
        return self.out

    def enter(self, x, seg):
        """Restart: keep the stored quantities E·x, let the algebraic unknowns follow u(t+)
        (a backward-Euler step of negligible length eps onto the constraints); samples at t
        wait for ẋ(t+)."""
        st = self.st
        return st.restart(st.e_start.copy() if x is None else st.E @ x, self.t, self.eps)

    def advance(self, x, seg):
        """The steps of one stretch, to its breakpoint `seg.b`; x there."""
        st, grid, out, t_stop, ptol, rtol = self.st, self.grid, self.out, self.t_stop, self.ptol, self.rtol
        h_max, edge = self.h_max, seg.b
        xd, t, gi = self.xd, self.t, self.gi
        h = self.h0
        hist = []                        # (t, x) since the last restart, for the error estimate
        restart = True
        while t < edge:
            h_try = min(h, edge - t)
            if edge - t - h_try < 1e-9 * h_try:
                h_try = edge - t         # land on the breakpoint
            if h_try <= 1e-13 * t_stop:  # rounding left a sliver: we are on the edge
                t = edge
                break
            lands = t + h_try >= edge and edge < t_stop
            # the trapezoid from a consistent state (x_restart solved the algebraic part
            # for u(t+)), so no backward-Euler start and no ringing
            rhs = st.explicit(h_try) @ x
            if st.inputs.waves:
                rhs += 0.5 * (st.B @ (st.u(t) + st.u(t + h_try, lands)))
            x_new = st.factor(h_try, 0.5).solve(rhs)
            if hist:   # ẋ from the quadratic through the last three points (second order)
                (_, xp), h1, h2 = hist[-1], t - hist[-1][0], h_try
                xd_new = ((x_new - x) * (2 * h2 + h1) / (h2 * (h1 + h2))
                          - (x - xp) * h2 / (h1 * (h1 + h2)))
            else:
                xd_new = (x_new - x) / h_try
            err = (self._error(hist[-2:] + [(t, x), (t + h_try, x_new)], h_try, ptol, rtol)
                   if not restart and len(hist) >= 2 else 0.1)
            if err > 1.0 and h_try > 1e-12 * t_stop:
                st.rejected += 1
                h = st.ladder(h_try * max(0.2, 0.9 * err ** (-1 / 3)), h_max)
                continue
            h = st.ladder(h_try * min(2.0, 0.9 * max(err, 1e-6) ** (-1 / 3)), h_max)
            t_new = t + h_try if t + h_try < edge else edge
            closing = t_stop if edge == t_stop else edge - 1e-12 * t_stop  # a jump's sample waits
            if restart:          # record nothing yet: ẋ at the restart needs one more step
                pass
            else:
                if len(hist) == 1:   # the samples of the restart step, with a second-order ẋ
                    (t0, x0), h1 = hist[0], t - hist[0][0]
                    d0 = (-(2 * h1 + h_try) / (h1 * (h1 + h_try)) * x0
                          + (h1 + h_try) / (h1 * h_try) * x - h1 / (h_try * (h1 + h_try)) * x_new)
                    d1 = ((x - x0) * h_try / (h1 * (h1 + h_try))
                          + (x_new - x) * h1 / (h_try * (h1 + h_try)))
                    xd = d1
                    while gi < grid.size and grid[gi] <= t0 + 1e-12 * t_stop:
                        out[:, gi] = st.probes(x0, d0, grid[gi])
                        gi += 1
                    while gi < grid.size and grid[gi] <= min(t + 1e-12 * t_stop, closing):
                        out[:, gi] = self._hermite(grid[gi], t0, t, x0, x, d0, d1)
                        gi += 1
                while gi < grid.size and grid[gi] <= min(t_new + 1e-12 * t_stop, closing):
                    out[:, gi] = self._hermite(grid[gi], t, t_new, x, x_new, xd, xd_new)
                    gi += 1
            hist.append((t, x))
            if len(hist) > 3:
                hist.pop(0)
            t, x, xd = t_new, st.flush(x_new), xd_new
            restart = False
            st.steps += 1
            if st.progress and st.steps % 500 == 0 and _time.monotonic() - self.tstart > 1:
                st.progress(t)
        if len(hist) == 1:   # the segment was a single (restart) step: first-order ẋ
            (t0, x0) = hist[0]
            while gi < grid.size and grid[gi] <= t + 1e-12 * t_stop and (
                    edge == t_stop or grid[gi] < edge - 1e-12 * t_stop):
                out[:, gi] = self._hermite(grid[gi], t0, t, x0, x, xd, xd)
                gi += 1
        if not np.all(np.isfinite(x)):
            raise SimulationError(f"the solution is not finite at t = {t:.6g} s")
        self.xd, self.t, self.gi = xd, t, gi
        return x

    def _error(self, pts, h, ptol, rtol):
        """Local error of the last trapezoid step, from the third divided difference."""
        (t0, x0), (t1, x1), (t2, x2), (t3, x3) = pts
        d1 = [(x1 - x0) / (t1 - t0), (x2 - x1) / (t2 - t1), (x3 - x2) / (t3 - t2)]
        d2 = [(d1[1] - d1[0]) / (t2 - t0), (d1[2] - d1[1]) / (t3 - t1)]
        d3 = (d2[1] - d2[0]) / (t3 - t0)
        lte = 0.5 * h ** 3 * d3            # (h³/12)·x''' with x''' = 6·d3
        st = self.st
        pe = np.abs(st.Cx @ lte)
        if st.Cd.nnz:                      # derivative probes: the 3-point xdot errs by ~ 2h^2*d3
            pe = pe + np.abs(st.Cd @ (4.0 * lte / h))
        e_probe = float(np.max(pe / ptol)) if pe.size else 0.0
        scale = np.abs(x3).max(initial=0.0) + 1e-300
        e_state = float(np.abs(lte).max(initial=0.0) / (STATE_GUARD * rtol * scale))
        return max(e_probe, e_state)

    def _hermite(self, tq, ta, tb, xa, xb, da, db):
        """Probe values at tq from the cubic Hermite polynomial of the step [ta, tb].

        The polynomial is linear in the states, so it is built on the probes (Cx·x, Cd·ẋ)
        of the two ends: a few numbers per sample instead of the whole state.
        """
        key = (ta, tb)
        if self._herm_key != key:
            Cx, Cd = self.st.Cx, self.st.Cd
            self._herm_key = key
            self._herm = (Cx @ xa, Cx @ xb, Cx @ da, Cx @ db, Cd @ xa, Cd @ xb, Cd @ da, Cd @ db)
        pa, pb, pda, pdb, qa, qb, qda, qdb = self._herm
        h = tb - ta
        s = (tq - ta) / h if h > 0 else 1.0
        h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
        g00, g10, g01, g11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
        p = h00 * pa + h10 * h * pda + h01 * pb + h11 * h * pdb
        if self.st.Cd.nnz:
            p = p + ((g00 * qa + g01 * qb) / h + g10 * qda + g11 * qdb if h > 0 else qdb)
        return p + self.st.feedthrough(tq)
