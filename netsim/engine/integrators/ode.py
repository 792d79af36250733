"""The reduced ODE and scipy's solve_ivp on it (methods dop853, radau, bdf, lsoda).

`Integrator` holds the exactly reduced system ``ẏ = A·y + Σ_k B_k·u⁽ᵏ⁾(t)`` with what every
integrator of it needs (the inputs, the probe map, the consistent start, the jump across a
breakpoint: `reduce.jump`), and integrates it with scipy segment by segment (the loop of
`segments.piecewise`). Tolerances come from the promise made to the user: each probe's
error of the order of `rtol` × its peak, found by a quick pilot run that measures the
scales of the states and probes. The exponential integrator (expo.py) borrows the rest.
"""
from __future__ import annotations

import itertools

import numpy as np

from ...errors import SimulationError
from ..signals import Inputs, ProbeMap
from .segments import piecewise, segments

PILOT_RTOL = 1e-4
STIFF = 2e4          # |λ|max · t_stop above which an explicit method would be stability-bound
SCIPY_MIN_RTOL = 100 * np.finfo(float).eps   # the least rtol scipy's solvers take
SCIPY_NAMES = ("DOP853", "Radau", "BDF", "LSODA")


def stiff_choice(A, t_stop) -> str:
    """scipy's method for `auto` on the reduced ODE: Radau when |λ|max·t_stop > STIFF (an
    explicit method would be bound by stability, not accuracy), else DOP853."""
    lam = np.abs(np.linalg.eigvals(A)).max(initial=0.0)
    return "Radau" if lam * t_stop > STIFF else "DOP853"


class Integrator:
    """Integrates the reduced system over [0, t_stop] and returns probe samples on a grid.

    `method`: one of scipy's `SCIPY_NAMES`, or "auto" (`stiff_choice` once t_stop is known;
    DOP853 when nothing moves)."""

    def __init__(self, system, red, method="auto", progress=None, probe_map=None):
        self.sys, self.red = system, red
        self.inputs = Inputs(system.inputs)
        self.probes = probe_map if probe_map is not None else ProbeMap(system, red)
        self.forcing = [(k, B) for k, B in enumerate(red.Bk) if np.any(B)]
        self.A = red.A
        self.method = "DOP853" if method == "auto" and self.A.size == 0 else method
        self.used = self.method
        self.progress = progress
        self.nfev = 0

    def rhs(self, t, y):
        self.nfev += 1
        if self.progress and self.nfev % 4000 == 0:
            self.progress(t)
        dy = self.A @ y
        for k, B in self.forcing:
            dy += B @ self.inputs.at(t, k)
        return dy

    def segments(self, grid, t_stop):
        """`segments.segments` of this system's inputs: (i, a, b, sel) per smooth stretch."""
        return segments(self.inputs, grid, t_stop)

    def across_jump(self, y, t):
        """y just after the breakpoint t: the regular part of the response to the impulses
        the inputs carry there (reduce.jump)."""
        from ..reduce import jump

        K = len(self.red.Bk)
        du = {k: self.inputs.at(t, k) - self.inputs.at(t, k, left=True) for k in range(K - 1)}
        for d, row in enumerate(self.inputs.impulses(t)):
            if np.any(row):
                du[-1 - d] = row
        if not du:
            return y
        return y + jump(self.red, du)

    def enter(self, y, seg):
        """The state just after the start of a stretch: the start itself, or across its jump
        (the `enter` of `segments.piecewise` for every integrator of the reduced ODE)."""
        return self.across_jump(y, seg.a) if seg.index else y

    def start_state(self):
        from ..reduce import consistent_start

        need = max(len(self.red.Wk), len(self.red.Hk))
        u0 = [self.inputs.at(0.0, k) for k in range(need)]
        return consistent_start(self.red, self.sys.x0, u0, self.sys.e0)

    def run(self, grid, t_stop, rtol, atol=None):
        """Probe values at `grid` (sorted, within [0, t_stop]), meeting `rtol` on every probe."""
        method = self.method
        if method == "auto":
            method = stiff_choice(self.A, t_stop)
        self.used = method
        y0 = self.start_state()
        if len(y0) == 0:
            return self.probes.values(np.zeros((0, len(grid))), grid, self.inputs)
        ysc, psc = self._pilot(y0, t_stop, method)
        tol_y = self._atol(ysc, psc, rtol, atol)
        # BDF's error estimate is the loosest of scipy's: it missed 0.1·rtol by 25x on an
        # undamped oscillator (tests/engine/test_scale_free_reduction.py), so it is asked for ten times more
        tighter = 0.1 if method == "BDF" else 1.0
        return self._sweep(y0, grid, t_stop, method, tighter * 0.1 * rtol, tighter * tol_y)[0]

    def _atol(self, ysc, psc, rtol, atol):
        """Absolute tolerance per state so each probe stays within rtol × its peak."""
        big = max(ysc.max(initial=0.0), 1e-300)
        out = np.maximum(ysc, 1e-6 * big)
        Py = np.abs(self.probes.Py)
        for p in range(Py.shape[0]):
            row = Py[p]
            nz = np.count_nonzero(row > 1e-14 * row.max(initial=0))
            target = max(psc[p], atol or 0.0) if rtol else psc[p]
            if target <= 0 or nz == 0:
                continue
            mask = row > 0
            out[mask] = np.minimum(out[mask], target / (row[mask] * nz))
        return 0.1 * rtol * np.maximum(out, 1e-300)

    def _pilot(self, y0, t_stop, method):
        """A loose run that measures the peak of every state and probe."""
        grid = np.linspace(0.0, t_stop, 401)
        guess = np.abs(y0).max(initial=0.0)
        bps = list(itertools.islice(self.inputs.iter_breakpoints(t_stop), 64))
        for b in bps:   # the kicks the inputs give (impulses)
            guess = max(guess, np.abs(self.across_jump(np.zeros_like(y0), b)).max(initial=0.0))
        bmax = 0.0
        for tt in np.concatenate([np.linspace(0, t_stop, 64), bps]):   # right after each jump
            bmax = max(bmax, np.abs(self.rhs(tt, np.zeros_like(y0))).max(initial=0.0))
        self.nfev = 0
        # nothing moves and nothing drives (a step after the run): the answer is 0, at any atol
        atol = max(guess, bmax * t_stop) * 1e-6 or 1.0
        P, Y = self._sweep(y0, grid, t_stop, method, PILOT_RTOL, atol, keep_y=True)
        return np.abs(Y).max(axis=1), np.abs(P).max(axis=1)

    def _sweep(self, y0, grid, t_stop, method, rtol, atol, keep_y=False):
        """Probe values (and with `keep_y` the states) at `grid` from solve_ivp, stretch by
        stretch."""
        from scipy.integrate import solve_ivp

        grid = np.asarray(grid, float)
        out = np.empty((self.probes.Py.shape[0], len(grid)))
        ys = np.empty((len(y0), len(grid))) if keep_y else None
        # LSODA takes its Jacobian only as a function (scipy tests `jac or ...`)
        A = self.A
        extra = ({"jac": A} if method in ("Radau", "BDF") else
                 {"jac": lambda _t, _y: A} if method == "LSODA" else {})

        def advance(y, seg):
            a, b, sel = seg.a, seg.b, seg.sel
            if b - a <= 0:
                return y
            te = grid[sel]
            t_eval = te if te.size and te[-1] == b else np.append(te, b)  # b: to restart from
            # scipy raises rtol to 100·eps itself, with a warning on the user's terminal
            sol = solve_ivp(self.rhs, (a, b), y, method=method, t_eval=t_eval,
                            rtol=max(rtol, SCIPY_MIN_RTOL), atol=atol, **extra)
            if sol.status != 0:
                raise SimulationError(f"the solver failed at t = {sol.t[-1]:.6g} s: {sol.message}")
            if te.size:
                Y = sol.y[:, : te.size]
                out[:, sel] = self.probes.values(Y, te, self.inputs)
                if keep_y:
                    ys[:, sel] = Y
            return sol.y[:, -1]

        piecewise(self.inputs, grid, t_stop, np.array(y0, float), self.enter, advance)
        return out, ys
