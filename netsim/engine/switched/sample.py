"""The guards sampled: their values and rates at the detection knots, the guards that
fire at one instant, and the rounding scales a guard's zero is judged against.

A guard is zero (rounding) within TOL of the largest values its terms have had in the run
(`Sampler.seen`), per class of unknowns (across variables, through variables, the other
own unknowns and integrals): a sine source's sin(π) is 1e-16 of its amplitude, and a
diode that never conducted measures its current against the network's currents. The
switches' time guards (their waveform − 0.5, by left limits: the stretch ends at a
breakpoint, where a jump is applied) follow the state guards.

A guard that is zero with zero rate at an instant just resolved (the second diode of a
bridge's pair, whose current in the mode between has a double zero where the first one was
released) is judged by its first derivative that is not zero, up to the `ORDER`-th, exact
on the new mode's solution (`Config.guard_derivatives`), each against TOL of the same two
scales: its terms there and the largest derivatives of that order the run has seen.
"""
from __future__ import annotations

import numpy as np

TOL = 1e-9              # a guard within TOL of its terms' size is zero (rounding)
ORDER = 3               # the highest derivative a guard at a double zero is judged by


class Sampler:
    """The guard sampling of one run (`switches`: its switch elements, in order)."""

    def __init__(self, switches):
        self.switches = list(switches)
        self.xs = self.dxs = self.us = None   # the largest |x|, |ẋ|, |u| seen, by class
        self.hxs = None                       # ... and |x⁽ʲ⁾|, j = 2 .. ORDER
        self._classes = None

    def start(self, cfg, x0):
        """The scales at t = 0: the start's own values."""
        self.xs, self.dxs = self.by_class(cfg, np.abs(x0)), np.zeros_like(x0)
        self.hxs = [np.zeros_like(x0) for _ in range(2, ORDER + 1)]
        self.us = np.abs(cfg.inputs.at(0.0, 0))

    def firing(self, cfg, y, t, held, zero=False) -> list:
        """The guards that are positive at (y, t), or zero and rising: [(element, mode)]
        (with `zero`: those that are zero and not rising)."""
        vals, rates, size, dsize = cfg.guard_now(y, t)
        seen = abs(cfg.gs.Cg) @ self.xs + abs(cfg.gs.Dg) @ self.us
        dseen = abs(cfg.gs.Cg) @ self.dxs
        flat = None                 # the higher derivatives, once a guard needs them
        out = []
        for g, v, r, s, ds in zip(cfg.gs.guards, vals, rates, size, dsize):
            if g.name in held:
                continue
            rows = list(g.rows)
            s = max(s, float(seen[rows].max(initial=0.0)))
            ds = max(ds, float(dseen[rows].max(initial=0.0)))
            tol, dtol = TOL * s + 1e-300, TOL * ds + 1e-300
            fires = v > tol or (v > -tol and r > dtol)
            if not fires and abs(v) <= tol and abs(r) <= dtol:
                if flat is None:
                    flat = self._derivatives(cfg, y, t, seen, dseen)
                if flat is not None:
                    fires = self._rises(rows, *flat) > 0
            if fires if not zero else (not fires and v > -tol):
                out.append((g.name, g.target))
        return out

    def _derivatives(self, cfg, y, t, seen0, seen1):
        """(D, S, seen): the guard rows' derivatives of orders 0 .. ORDER at (y, t) (rows
        of D), the sizes of their terms there (S) and, per order, the rows' largest
        derivatives of that order seen in the run (what each is rounding against, as the
        value and the rate are: `seen0`, `seen1`, as `firing` has them); None where the
        configuration cannot give them exactly (a configuration with laws: the second
        derivative needs the laws' curvature)."""
        exact = getattr(cfg, "guard_derivatives", None)
        if exact is None:
            return None
        D, S = exact(y, t, ORDER)
        Cg = abs(cfg.gs.Cg)
        seen = [seen0, seen1] + [Cg @ h for h in (self.hxs or [])]
        seen += [np.zeros(D.shape[1])] * (D.shape[0] - len(seen))
        return D, S, seen

    @staticmethod
    def _rises(rows, D, S, seen) -> int:
        """The guard's sign just after the instant (+1 rising, −1 falling, 0 flat to ORDER):
        the least over its rows of each row's first derivative that is not zero."""
        sign = 1
        for i in rows:
            row = 0
            for j in range(D.shape[0]):
                tol = TOL * max(S[j, i], float(seen[j][rows].max(initial=0.0))) + 1e-300
                if abs(D[j, i]) > tol:
                    row = 1 if D[j, i] > 0 else -1
                    break
            sign = min(sign, row)
        return sign

    def series(self, cfg, Y, ks):
        """Guard values and rates at the knots (guards × knots), the switches' time guards
        after the state guards."""
        rows = cfg.guard_rows(Y, ks)
        dY = cfg.rates(Y, ks)
        drows = cfg.guard_rates(dY, ks)
        G = np.empty((len(cfg.gs.guards) + len(self.switches), ks.size))
        dG = np.empty_like(G)
        self.seen(cfg, Y, dY, ks)
        for j, g in enumerate(cfg.gs.guards):
            sel = list(g.rows)
            pick = np.argmin(rows[sel], axis=0)
            G[j] = rows[sel].min(axis=0)
            dG[j] = drows[sel][pick, np.arange(ks.size)]
        # at the first knot (an instant just resolved) a rate within rounding of the terms it
        # is made of is zero: a guard that touches zero there (a released diode's voltage,
        # tangent to zero) is no graze
        dseen = abs(cfg.gs.Cg) @ self.dxs
        for j, g in enumerate(cfg.gs.guards):
            if abs(dG[j, 0]) <= TOL * float(dseen[list(g.rows)].max(initial=0.0)):
                dG[j, 0] = 0.0
        off = len(cfg.gs.guards)
        for j, el in enumerate(self.switches):
            s = 1.0 if cfg.modes[el.name] == "open" else -1.0
            # left limits: the stretch ends at a breakpoint, where the change is applied
            G[off + j] = s * (el.waveform(ks, 0, True) - 0.5)
            dG[off + j] = s * el.waveform(ks, 1, True)
        return G, dG

    def seen(self, cfg, Y, dY, ks):
        """Keep the largest |x|, |ẋ| and |u| met (what a guard's rounding is measured
        against, in any configuration: a sine source's sin(π) is 1e-16 of its amplitude)."""
        X, dX = cfg.unknowns(Y, dY, ks)
        U = np.abs(cfg.inputs.at(ks, 0)).max(axis=1, initial=0.0)
        xs = self.by_class(cfg, np.abs(X).max(axis=1))
        dxs = self.by_class(cfg, np.abs(dX).max(axis=1))
        higher = getattr(cfg, "higher", None)
        hxs = ([self.by_class(cfg, np.abs(H).max(axis=1)) for H in higher(dY, ks, ORDER)]
               if higher is not None else [np.zeros_like(xs) for _ in range(2, ORDER + 1)])
        if self.xs is None:
            self.xs, self.dxs, self.us, self.hxs = xs, dxs, U, hxs
        else:
            self.xs, self.dxs = np.maximum(self.xs, xs), np.maximum(self.dxs, dxs)
            self.us = np.maximum(self.us, U)
            self.hxs = [np.maximum(a, b) for a, b in zip(self.hxs or hxs, hxs)]

    def by_class(self, cfg, v):
        """Per unknown, the largest of `v` over its class: the across variables, the through
        variables, the other own unknowns and the integrals (a diode that never conducted
        measures its current's rounding against the network's currents)."""
        if getattr(self, "_classes", None) is None:
            cls = [0 if nm.startswith("v(") else 2 if "#" in nm or nm.startswith("x(") else 1
                   for nm in cfg.system.names]
            self._classes = [np.array([c == k for c in cls]) for k in range(3)]
        out = np.empty_like(v)
        for mask in self._classes:
            if mask.any():
                out[mask] = v[mask].max()
        return out

    def fire_of(self, cfg, j):
        """(element, target mode) of guard j (a state guard, then the time guards)."""
        off = len(cfg.gs.guards)
        if j < off:
            g = cfg.gs.guards[j]
            return g.name, g.target
        el = self.switches[j - off]
        return el.name, "closed" if cfg.modes[el.name] == "open" else "open"

    def funcs(self, cfg, Y, ks, m):
        """funcs(j, i): guard j's value τ after knot i, on the exact solution."""
        off = len(cfg.gs.guards)

        def funcs(j, i):
            t0, y0 = float(ks[i]), Y[:, i]
            if j >= off:
                el = self.switches[j - off]
                s = 1.0 if cfg.modes[el.name] == "open" else -1.0
                return lambda tau: s * (el.waveform(t0 + tau, 0, True) - 0.5)
            rows = list(cfg.gs.guards[j].rows)
            return lambda tau: float(cfg.guard_rows(cfg.evaluate(y0, t0, tau, m)[:, None],
                                                    [t0 + tau])[rows, 0].min())
        return funcs

