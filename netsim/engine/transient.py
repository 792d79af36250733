"""Transient analysis: integrate the reduced ODE between source breakpoints, record the probes.

The ODE `ẏ = A·y + Σ_k B_k·u⁽ᵏ⁾(t)` is integrated with scipy (DOP853 for non-stiff systems,
Radau for stiff ones) segment by segment: the solver stops on every breakpoint of every
waveform, applies the jump the inputs cause there, and restarts. Tolerances come from the
promise made to the user: each probe's error of the order of `rtol` × its peak, found by a
quick pilot run that measures the scales of the states and probes.
"""
from __future__ import annotations

import itertools
import time as _time

import numpy as np

from ..errors import SimulationError
from .signals import Inputs, ProbeMap, prepare

PILOT_RTOL = 1e-4
MAX_EXPO_STATES = 150   # `auto` integrates up to this many states exponentially (expo.py)
STIFF = 2e4          # |λ|max · t_stop above which an explicit method would be stability-bound
SCIPY_MIN_RTOL = 100 * np.finfo(float).eps   # the least rtol scipy's solvers take
METHOD_NAMES = {"dop853": "DOP853", "radau": "Radau", "bdf": "BDF", "lsoda": "LSODA"}


class Integrator:
    """Integrates the reduced system over [0, t_stop] and returns probe samples on a grid."""

    def __init__(self, system, red, method="auto", progress=None):
        self.sys, self.red = system, red
        self.inputs = Inputs(system.inputs)
        self.probes = ProbeMap(system, red)
        self.forcing = [(k, B) for k, B in enumerate(red.Bk) if np.any(B)]
        self.A = red.A
        self.method = self._choose(method)
        self.method_asked = method
        self.progress = progress
        self.nfev = 0

    def _choose(self, method):
        if method != "auto":
            return METHOD_NAMES[method]
        if self.A.size == 0:
            return "DOP853"
        return "auto"   # decided in run(), once t_stop is known

    def rhs(self, t, y):
        self.nfev += 1
        if self.progress and self.nfev % 4000 == 0:
            self.progress(t)
        dy = self.A @ y
        for k, B in self.forcing:
            dy += B @ self.inputs.at(t, k)
        return dy

    def segments(self, grid, t_stop):
        """(i, a, b, sel) per smooth stretch between breakpoints; sel marks the output times it
        records (right-continuous: a sample on a jump belongs to the stretch after it): a
        slice of the sorted grid (a mask if it is not sorted). The breakpoints are read as
        the stretches are integrated."""
        grid = np.asarray(grid, float)
        ordered = grid.size < 2 or not np.any(grid[1:] < grid[:-1])
        a = 0.0
        ends = itertools.chain(((b, False) for b in self.inputs.iter_breakpoints(t_stop)),
                               [(t_stop, True)])
        for i, (b, last) in enumerate(ends):
            if ordered:
                sel = slice(int(np.searchsorted(grid, a, "left")),
                            int(np.searchsorted(grid, b, "right" if last else "left")))
            else:
                sel = (grid >= a) & ((grid <= b) if last else (grid < b))
            yield i, a, b, sel
            a = b

    def across_jump(self, y, t):
        """y just after the breakpoint t: the regular part of the response to the impulses
        the inputs carry there (reduce.jump)."""
        from .reduce import jump

        K = len(self.red.Bk)
        du = {k: self.inputs.at(t, k) - self.inputs.at(t, k, left=True) for k in range(K - 1)}
        for d, row in enumerate(self.inputs.impulses(t)):
            if np.any(row):
                du[-1 - d] = row
        if not du:
            return y
        return y + jump(self.red, du)

    def start_state(self):
        from .reduce import consistent_start

        need = max(len(self.red.Wk), len(self.red.Hk))
        u0 = [self.inputs.at(0.0, k) for k in range(need)]
        return consistent_start(self.red, self.sys.x0, u0, self.sys.e0)

    def run(self, grid, t_stop, rtol, atol=None):
        """Probe values at `grid` (sorted, within [0, t_stop]), meeting `rtol` on every probe."""
        method = self.method
        if method == "auto":
            lam = np.abs(np.linalg.eigvals(self.A)).max(initial=0.0)
            method = "Radau" if lam * t_stop > STIFF else "DOP853"
        self.used = method
        y0 = self.start_state()
        r = len(y0)
        if r == 0:
            return self.probes.values(np.zeros((0, len(grid))), grid, self.inputs)
        if self.method_asked == "auto" and r <= MAX_EXPO_STATES:
            from .expo import Exponential

            self.used = "exponential"
            ex = Exponential(self)
            out = ex.run(grid, t_stop, rtol, atol)
            if ex.floor:   # rtol below what double precision allows here: said, not hidden
                self.used = f"exponential (at the rounding floor, about {ex.floor:.1g} of the peaks)"
            return out
        ysc, psc = self._pilot(y0, t_stop, method)
        tol_y = self._atol(ysc, psc, rtol, atol)
        # BDF's error estimate is the loosest of scipy's: it missed 0.1·rtol by 25x on an
        # undamped oscillator (tests/test_stiff_scales.py), so it is asked for ten times more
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
        from scipy.integrate import solve_ivp

        grid = np.asarray(grid, float)
        out = np.empty((self.probes.Py.shape[0], len(grid)))
        ys = np.empty((len(y0), len(grid))) if keep_y else None
        y = np.array(y0, float)
        for i, a, b, sel in self.segments(grid, t_stop):
            if i:
                y = self.across_jump(y, a)
            te = grid[sel]
            if b - a <= 0:
                continue
            t_eval = te if te.size and te[-1] == b else np.append(te, b)  # b: to restart from
            # LSODA takes its Jacobian only as a function (scipy tests `jac or ...`)
            A = self.A
            extra = ({"jac": A} if method in ("Radau", "BDF") else
                     {"jac": lambda _t, _y: A} if method == "LSODA" else {})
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
            y = sol.y[:, -1]
        return out, ys


MAX_SEGMENTS = 10 ** 7   # smooth stretches between breakpoints a run may have (each about 1 ms)
MANY_SEGMENTS = 10 ** 5  # `netsim check` says how many above this


def segment_count(net, t_stop):
    """(segments, [(breakpoints, element), ...] most first): the smooth stretches between
    source breakpoints a run of `net` to `t_stop` has, counted without generating them
    (about, for very many; sources whose breakpoints coincide are merged when the sum
    passes MAX_SEGMENTS)."""
    srcs = [(el.waveform.count_breakpoints(t_stop), el) for el in net.elements.values()
            if getattr(el, "waveform", None) is not None]
    srcs.sort(key=lambda p: -p[0])
    total = sum(c for c, _ in srcs)
    if total > MAX_SEGMENTS and len(srcs) > 1:   # several sources: their union counts
        if srcs[0][0] > MAX_SEGMENTS:
            total = srcs[0][0]                   # at least the largest's
        else:                                    # counted, up to the bound
            total = 0
            for _ in Inputs([el.waveform for _, el in srcs]).iter_breakpoints(t_stop):
                total += 1
                if total > MAX_SEGMENTS:
                    break
    return total + 1, srcs


def _count(n) -> str:
    """A count as people read it: 100,001 or 6.67e+11."""
    return f"{n:,}" if n < 10 ** 9 else f"{n:.3g}"


def refuse_many_segments(net, t_stop):
    """segment_count(), or an InputError at the waveform with the most breakpoints when the
    run would have more than MAX_SEGMENTS segments (refused before anything is generated)."""
    from ..errors import InputError

    n, srcs = segment_count(net, t_stop)
    if n > MAX_SEGMENTS:
        c, el = srcs[0]
        raise InputError(f"{el.name}'s waveform has about {_count(c)} breakpoints before stop ="
                         f" {t_stop:g} s: the run would integrate {_count(n)} smooth segments one"
                         f" by one, more than the {_count(MAX_SEGMENTS)} netsim allows",
                         net.where_element(el, "waveform"), "a larger period or a shorter stop")
    return n, srcs


SPARSE_MIN = 400   # unknowns above which `auto` prefers the sparse stepper (dense SVDs grow as n³)


def _sparse(net, system, method, t_stop) -> bool:
    """Use the sparse stepper (radau5 or trapezoid)? Asked for, or `auto` on a large
    index-1 network. Not where an input carries a Dirac impulse (a displacement that jumps):
    only the reduced ODE applies those exactly (reduce.jump)."""
    from ..errors import InputError
    from .topology import index_one

    if method in ("radau5", "trapezoid"):
        if not index_one(net):
            raise InputError(f"method {method} needs an index-1 network: an across source meets"
                             " an A-kind element, or a through source a T-kind one", net.where(),
                             "use method auto")
        if Inputs(system.inputs).has_impulses(t_stop):
            raise InputError(f"method {method} cannot apply the impulse of a source whose"
                             " waveform jumps while its derivative drives the network (a"
                             " displacement step)", net.where(), "use method auto")
        return True
    return (method == "auto" and system.n > SPARSE_MIN and index_one(net)
            and not Inputs(system.inputs).has_impulses(t_stop))


def simulate_transient(net, tr, probes=None, progress=None):
    """Run one transient analysis of a network; returns a results.TransientResult."""
    from ..model.results import TransientResult
    from .topology import index_one

    t0 = _time.perf_counter()
    refuse_many_segments(net, tr.stop)
    prep = prepare(net, probes, tr.initial, reduce=False)
    system = prep.system
    grid = tr.grid()
    # a sample within ulps of a breakpoint is evaluated just after it (right-continuity),
    # while its time keeps its exact decimal value
    at = Inputs(system.inputs).snap(grid, tr.stop)
    sparse = _sparse(net, system, tr.method, tr.stop)
    red = None
    if not sparse:
        red = prep.reduced().red
        # between the exponential integrator's reach and the sparse threshold, an index-1
        # network is also best served by radau5 (scipy's DOP853 on the reduced ODE missed
        # rtol 1e-4 by 26x on a 100-mass chain, taking 12x as long)
        sparse = (tr.method == "auto" and red.A.shape[0] > MAX_EXPO_STATES and index_one(net)
                  and not Inputs(system.inputs).has_impulses(tr.stop))
    if sparse:
        from .stepper import Stepper

        integ = Stepper(system, progress, "trapezoid" if tr.method == "trapezoid" else "radau")
    else:
        integ = Integrator(system, red, tr.method, progress)
    values = integ.run(at, tr.stop, tr.rtol, tr.atol)
    if not np.all(np.isfinite(values)):
        raise SimulationError("the solution is not finite (the network is unstable or the solver diverged)")
    probes = system.probes
    return TransientResult(net.name, net.title, grid, [p.text for p in probes],
                           [p.unit for p in probes], values, method=integ.used,
                           seconds=_time.perf_counter() - t0)
