"""The sparse transient engine for large index-1 networks, on `E·ẋ + G·x = B·u` directly:
what both sparse schemes share (unknowns in reverse Cuthill–McKee order, a coarse pilot
pass for the scales of probes and states, consistent restarts at source breakpoints,
inputs, probe maps, factorization caches). The schemes themselves: the adaptive
trapezoidal rule (trapezoid.py, `method: trapezoid`) and Radau IIA of order 5 (radau5.py,
the default).

- Steps come from a binary ladder h_max·2⁻ᵏ, so a handful of matrices are factored once
  and reused; a step that lands on a source breakpoint (pulse corner, pwl point) is the
  only irregular one. At t = 0 and after a breakpoint the state restarts from the stored
  quantities E·x alone, which keeps charges and momenta and lets the algebraic unknowns
  jump as the sources demand (`restart`, each scheme's `enter` of segments.piecewise).
"""
from __future__ import annotations

import heapq
import importlib
import math
import time as _time

import numpy as np

from ...errors import SimulationError
from ..signals import Inputs
from .linsolve import Factored, Pencil, cache_limit, rcm_ordering, solver_name

PILOT = 128              # steps of the fixed-step pass that measures the scales
TINY = 1e-30             # states below this fraction of their scale are flushed to zero
TINY_ABS = 1e-200        # ... and below this absolute value before the scales are known
SCHEMES = {"radau": "radau5", "trapezoid": "trapezoid"}   # scheme -> its module here


class Stepper:
    """Integrates one assembled (index-1) system; `run(grid, t_stop, rtol, atol)` → probes."""

    def __init__(self, system, progress=None, scheme="radau", pattern=None):
        self.s = system
        # the unknowns in reverse Cuthill–McKee order once and for all, so that banded
        # solves need no gather and scatter of every right-hand side (`pattern`: entries the
        # matrices will have beyond G's, a law's derivative)
        G = system.G.tocsr()
        perm, self.band = rcm_ordering(system.E.tocsr(), G if pattern is None else abs(G) + pattern)
        self.perm = perm
        self.E = system.E.tocsr()[perm][:, perm].tocsr()
        self.G = system.G.tocsr()[perm][:, perm].tocsr()
        self.B = system.B.tocsr()[perm]
        self.Cx, self.Cd = system.Cx.tocsc()[:, perm].tocsr(), system.Cd.tocsc()[:, perm].tocsr()
        self.Du, self.Du1 = system.Du.tocsr(), system.Du1.tocsr()
        self.names = [system.names[i] for i in perm] if system.names else []
        self.e_start = (system.e0[perm].copy() if system.e0 is not None
                        else self.E @ np.asarray(system.x0, float)[perm])
        self.pencil = Pencil(self.E, self.G)
        self.inputs = Inputs(system.inputs)
        self.progress = progress
        self.cache: dict = {}
        self._explicit: dict = {}
        self.steps = self.rejected = 0
        self.scheme = scheme
        self.scheme_module = importlib.import_module(f".{SCHEMES[scheme]}", __package__)
        self.used = self.scheme_module.LABEL.format(solver=solver_name(self.band))
        self._u_cache: dict = {}
        self.tiny = TINY_ABS

    def factor(self, h: float, theta: float) -> Factored:
        """E/h + θ·G factored, cached by (h, θ): θ = 1/2 trapezoid, 1 backward Euler."""
        key = (h, theta)
        f = self.cache.get(key)
        if f is None:
            while len(self.cache) >= cache_limit(self.E.nnz + self.G.nnz, 2):
                self.cache.pop(next(iter(self.cache)))
            f = self.cache[key] = Factored(self.pencil.combine(1.0 / h, theta), self.band)
        return f

    def explicit(self, h: float):
        """E/h − G/2, the trapezoid's right-hand matrix, cached like the factorizations."""
        m = self._explicit.get(h)
        if m is None:
            while len(self._explicit) >= cache_limit(self.E.nnz + self.G.nnz, 1):
                self._explicit.pop(next(iter(self._explicit)))
            m = self._explicit[h] = (self.E / h - 0.5 * self.G).tocsr()
        return m

    def u(self, t, left=False):
        """u(t), remembered for the few times a step asks again (its start was the last end)."""
        if not self.inputs.waves:
            return np.zeros(0)
        key = (t, left)
        val = self._u_cache.get(key)
        if val is None:
            if len(self._u_cache) > 8:
                self._u_cache.clear()
            val = self._u_cache[key] = self.inputs.at(t, 0, left)
        return val

    def feedthrough(self, t):
        """Du·u(t) + Du1·u̇(t), the sources' direct part of the probes (t a time or an array)."""
        if not self.inputs.waves:
            return 0.0
        p = self.Du @ self.inputs.at(t, 0)
        if self.Du1.nnz:
            p = p + self.Du1 @ self.inputs.at(t, 1)
        return p

    def probes(self, x, xd, t):
        return self.Cx @ x + self.Cd @ xd + self.feedthrough(t)

    def be(self, ex, t, h, left=False):
        """One backward-Euler step from the stored quantities ex = E·x: returns x(t+h)
        (`left`: the step ends on a breakpoint, so the sources' values just before it)."""
        rhs = ex / h + (self.B @ self.u(t + h, left) if self.inputs.waves else 0.0)
        return self.factor(h, 1.0).solve(np.asarray(rhs, float))

    def restart(self, ex, t, eps):
        """The state at t⁺ that keeps the stored quantities ex = E·x and meets the algebraic
        constraints for u(t⁺): backward-Euler steps of lengths ε and 2ε onto t, extrapolated
        to zero length (one step alone would also advance the state by ε·ẋ)."""
        return 2.0 * self.be(ex, t - eps, eps) - self.be(ex, t - 2 * eps, 2 * eps)

    def run(self, grid, t_stop, rtol, atol=None):
        """Probe values on `grid`, each probe's error of the order of rtol × its peak."""
        from .fpenv import flush_subnormals

        with flush_subnormals() as self.ftz:
            return self._run(np.asarray(grid, float), t_stop, rtol, atol)

    def _run(self, grid, t_stop, rtol, atol):
        """run() with subnormals flushed: the pilot for the scales, then the march."""
        h_out = float(np.min(np.diff(grid))) if grid.size > 1 else t_stop
        # a coarse fixed-step pass (at most PILOT steps) only to learn the scales of the
        # probes and of every state
        peaks_x = np.zeros(self.E.shape[0])
        t_pilot = _time.perf_counter()
        n_pilot = max(1, min(PILOT, int(round(t_stop / h_out))))
        peak = self._pilot(t_stop, n_pilot, peaks_x)
        if self.inputs.waves and self._missed(t_stop, n_pilot):
            # the pilot's steps missed the drive (pulses shorter than its step): scales of
            # zero or of rounding made every error infinite, NaN or enormous (wrong results
            # after a hundred seconds); again, landing on every breakpoint
            peaks_x[:] = 0.0
            peak = self._pilot(t_stop, n_pilot, peaks_x, land=True)
        # (a floor of normal size: a subnormal one is zero while subnormals are flushed)
        floor = (atol or 0.0) + 1e-3 * rtol * max(peak.max(initial=0.0), 1e-280)
        ptol = rtol * np.maximum(peak, 0.0) + floor
        stol = self._state_tol(peaks_x, rtol)
        self.tiny = np.maximum(TINY / rtol * stol, 1e-300)
        self.timing = {"pilot_s": _time.perf_counter() - t_pilot, "pilot_steps": self.steps}
        self.steps = self.rejected = 0          # from here on: the steps of the run proper
        t_march = _time.perf_counter()
        out = self.scheme_module.march(self, grid, t_stop, ptol, stol, rtol)
        self.timing["march_s"] = _time.perf_counter() - t_march
        return out

    def _missed(self, t_stop, steps) -> bool:
        """Did the pilot's fixed steps see less than half of some input's largest value?
        A piecewise-linear drive (pulse, pwl) takes its extremes at its breakpoints, which
        are looked at a chunk at a time."""
        seen = np.abs(self.inputs.at(np.minimum(np.arange(steps + 1) * (t_stop / steps), t_stop), 0))
        seen = seen.max(axis=1)
        top = seen.copy()
        for chunk in self.inputs.breakpoint_chunks(t_stop):
            for left in (False, True):
                np.maximum(top, np.abs(self.inputs.at(chunk, 0, left)).max(axis=1), out=top)
        return bool(np.any(top > 2.0 * seen))

    def _pilot(self, t_stop, steps, peaks, land=False):
        """Each probe's peak (returned) and each state's (into `peaks`) from a coarse
        fixed-step trapezoidal pass: no error control and no landing on breakpoints, as
        only the scales matter; ẋ for derivative probes by backward differences.
        `land`: also step onto every breakpoint (for drives the fixed steps miss)."""
        h = t_stop / steps
        f, M = self.factor(h, 0.5), self.explicit(h)
        x = self.restart(self.e_start.copy(), 0.0, 1e-7 * h)
        xd = np.zeros_like(x)
        pk = np.abs(self.probes(x, xd, 0.0))
        waves = bool(self.inputs.waves)
        bu = self.B @ self.u(0.0) if waves else None
        ends = (min(k * h, t_stop) for k in range(1, steps + 1))
        if land:
            ends = heapq.merge(ends, self.inputs.iter_breakpoints(t_stop))
        t0 = 0.0
        for t1 in ends:
            if land:                 # a step of its own length, up to this end
                if t1 - t0 <= 1e-13 * t_stop:
                    continue
                h = t1 - t0
                f, M = self.factor(h, 0.5), self.explicit(h)
                t0 = t1
            rhs = M @ x
            if waves:
                bu_next = self.B @ self.u(t1)
                rhs += 0.5 * (bu + bu_next)
                bu = bu_next
            x_new = f.solve(rhs)
            if self.Cd.nnz:
                xd = (x_new - x) / h
            np.maximum(pk, np.abs(self.probes(x_new, xd, t1)), out=pk)
            np.maximum(peaks, np.abs(x_new), out=peaks)
            x = x_new
            self.steps += 1
        if not (np.all(np.isfinite(pk)) and np.all(np.isfinite(peaks))):
            raise SimulationError("the solution is not finite (the network is unstable or the solver diverged)")
        return pk

    def flush(self, x):
        """Set the states far below their scale to exact zeros, in place. Ahead of a wave
        front an implicit step leaves a tail decaying through 1e-300 into subnormal
        numbers, and arithmetic on subnormals is a hundred times slower."""
        x[np.abs(x) < self.tiny] = 0.0
        return x

    def _state_tol(self, peaks, rtol):
        """rtol × each state's peak, floored at 1e-3 of the largest peak of its kind
        (across, through, integral: the prefix of its name), so quiet states are not
        held to rounding level."""
        names = self.names
        kinds = np.array([nm.split("(", 1)[0] for nm in names]) if names else np.array([""] * peaks.size)
        top = float(peaks.max(initial=0.0)) or 1.0
        scale = peaks.copy()
        for k in set(kinds.tolist()):
            sel = kinds == k
            g = float(peaks[sel].max(initial=0.0)) or top
            scale[sel] = np.maximum(peaks[sel], 1e-3 * g)
        return rtol * scale

    @staticmethod
    def ladder(h: float, h_max: float) -> float:
        """The largest step of the binary ladder h_max·2⁻ᵏ not above h (so factors are reused)."""
        if h >= h_max:
            return h_max
        return h_max / 2.0 ** math.ceil(math.log2(h_max / h) - 1e-12)

