"""One mode configuration of a switched network that also has laws (B1 with B2): not linear
within a mode, so not reduced and not integrated exponentially, but marched by Radau IIA
with simplified Newton (integrators.newton) on its descriptor system, its state the
assembled unknowns x themselves.

It answers what the switched run asks of a configuration (`modes.Config`): the states at
the detection knots (`segment`: the march lands on every knot), the state τ after a knot
(`evaluate`: a march of its own from that knot, so Brent's method locates an event on a
solution as accurate as the run's rtol), rates (`rates`: ẋ of the index-1 system, the
algebraic rows differentiated), the consistent restart keeping E·x, and the probes and
guards as linear forms of x and the inputs. Exactness between events is then the rtol of
the march, not the rounding of the exponential: the laws make it so.
"""
from __future__ import annotations

import numpy as np

from ..integrators.newton import MAX_OUT, LawStepper
from ..integrators.newton_march import Marcher
from ..signals import Inputs
from .guards import GuardSet


class LawConfig:
    """The network with laws in one mode configuration (`modes`: {name: internal mode})."""

    label = "radau5-newton"
    floor = 0.0
    last_m = 1

    def __init__(self, net, probes, initial, modes, els, start_d, shared):
        from ..assemble import assemble

        self.modes = dict(modes)
        s = self.system = assemble(net, probes, initial, self.modes)
        start_d(s)
        self.shared = shared                 # the run's settings and scales, one per run
        self.st = LawStepper(s)
        self.perm = self.st.perm
        self.inputs = Inputs(s.inputs)
        self.gs = GuardSet(els, self.modes, s.names, s.B.shape[1], s.const)
        self.E, self.G, self.B = (m.toarray() for m in (s.E, s.G, s.B))
        self.alg = ~np.any(self.E != 0.0, axis=1)      # the algebraic rows (no ẋ)
        self.Cx, self.Cd, self.Du = s.Cx.tocsr(), s.Cd.tocsr(), s.Du.tocsr()
        self.Du1 = s.Du1.tocsr() if s.Du1 is not None else None
        self._marcher = None
        J0 = self.G.copy()
        if s.laws is not None:
            J0 -= s.laws.jacobian(s.laws.values(np.zeros(s.n))[2]).toarray()
        if np.linalg.cond(0.7373 * self.E + J0) > 1e14:     # a singular mode: Configs names it
            from ...errors import SimulationError

            raise SimulationError("the equations of this mode are singular")

    # ---- the march
    @property
    def marcher(self) -> Marcher:
        if self._marcher is None:
            sh = self.shared
            step = sh["step"]
            h_max = max(min(sh["t_stop"] / 16, MAX_OUT * step), 1e-300)
            if sh.get("scales") is None:
                from ..integrators.newton_march import Scales

                sh["scales"] = Scales(self.st, sh["rtol"], sh["atol"] or 0.0)
            self._marcher = Marcher(self.st, sh["rtol"], sh["atol"] or 0.0, h_max,
                                    sh["t_stop"], sh["scales"])
        return self._marcher

    def _to(self, x):
        return np.asarray(x, float)[self.perm]

    def _back(self, xp):
        out = np.empty_like(xp)
        out[self.perm] = xp
        return out

    def first(self) -> np.ndarray:
        """The consistent start at t = 0 from the netlist's initial values."""
        return self._back(self.marcher.enter(None, 0.0))

    def restart(self, x, t) -> np.ndarray:
        """The consistent state at t keeping the stored quantities E·x of `x`."""
        return self._back(self.marcher.enter(self._to(x), t))

    def jump(self, y, t) -> np.ndarray:
        """After a breakpoint of the sources: the restart onto their values at t⁺."""
        return self.restart(y, t)

    def x_of(self, y, t) -> np.ndarray:
        return y

    def segment(self, y, ks, rtol, atol) -> np.ndarray:
        """The states at the knots ks: the march takes the steps its accuracy needs, landing
        on the last knot only, and the knots between are read from each step's collocation
        polynomial (and their rates from its slope, kept for `rates`)."""
        from ..integrators.radau5 import lagrange

        mr = self.marcher
        rate0 = self.rate(y, float(ks[0]))
        outp = np.empty((y.size, ks.size))      # in the stepper's order, laid out at the end
        doutp = np.empty_like(outp)
        at = {"i": 1}

        def collect(step):
            i = at["i"]
            j = i
            while j < ks.size and ks[j] <= step.t1 * (1 + 1e-15) + 1e-300:
                j += 1
            if j == i:
                return
            X = step.X                                                   # nodes 0, c1, c2, 1
            Lg, dLg = lagrange((ks[i:j] - step.t) / step.h)
            outp[:, i:j] = X @ Lg
            doutp[:, i:j] = (X @ dLg) / step.h
            at["i"] = j

        xp = mr.advance(self._to(y), float(ks[0]), float(ks[-1]), collect, lands_edge=True)
        out, dout = self._back(outp), self._back(doutp)
        out[:, 0], dout[:, 0] = y, rate0
        out[:, -1] = self._back(xp)
        self._rates_of = (ks, dout)
        return out

    def evaluate(self, y, t, tau, m=1):
        """The state τ after (t, y), by a march of its own from there."""
        if tau <= 0.0:
            return y
        mr = self.marcher
        keep = (mr.prev, mr.h)
        mr.prev, mr.h = None, None
        xp = mr.advance(self._to(y), t, t + tau, lands_edge=True)
        mr.prev, mr.h = keep
        return self._back(xp)

    # ---- rates: ẋ of the index-1 system
    def rate(self, y, t) -> np.ndarray:
        """ẋ at (t, x): E·ẋ = f on the differential rows; on the algebraic rows (no ẋ)
        d/dt of 0 = f, i.e. J·ẋ = B·u̇ (J = G − S·g'·L, the laws' exact slopes)."""
        s = self.system
        f = -(self.G @ y)
        if s.laws is not None:
            f += s.laws.force(y)
        u = self.inputs.at(t, 0) if self.inputs.waves else np.zeros(0)
        if u.size:
            f += self.B @ u
        M = self.E.copy()
        rhs = f
        if np.any(self.alg):
            J = self._J(y)
            M[self.alg] = J[self.alg]
            du = self.B @ self.inputs.at(t, 1) if u.size else np.zeros_like(f)
            rhs = f.copy()
            rhs[self.alg] = du[self.alg]
        try:
            return np.linalg.solve(M, rhs)
        except np.linalg.LinAlgError:
            return np.linalg.lstsq(M, rhs, rcond=None)[0]

    def _J(self, y) -> np.ndarray:
        """G − S·diag(g'(L·y))·L, dense (a small network)."""
        J = self.G.copy()
        laws = self.system.laws
        if laws is not None:
            if not hasattr(self, "_Ld"):
                self._Ld = laws.L.toarray()
            J[laws.rows] -= laws.values(y)[2][:, None] * self._Ld
        return J

    def rates(self, Y, ks) -> np.ndarray:
        kept = getattr(self, "_rates_of", None)
        if kept is not None:                              # the last segment's, from its steps
            if kept[0] is ks:
                return kept[1]
            pos = np.searchsorted(kept[0], ks)
            if pos.size and pos.max() < kept[0].size and np.array_equal(kept[0][pos], ks):
                return kept[1][:, pos]
        return np.column_stack([self.rate(Y[:, i], float(t)) for i, t in enumerate(ks)]) \
            if ks.size else np.zeros_like(Y)

    def eigenvalues(self) -> np.ndarray:
        """The finite eigenvalues of the pencil (E, −J) at rest: the rates the configuration
        rings and decays at, for the detection grid (the laws' slopes at rest)."""
        import scipy.linalg as la

        lam = la.eigvals(-self._J(np.zeros(self.G.shape[0])), self.E)
        return lam[np.isfinite(lam)]

    def unknowns(self, Y, dY, ks):
        return Y, dY

    # ---- probes and guards: linear forms of x, ẋ and the inputs
    def _u(self, times, k):
        return self.inputs.at(np.asarray(times, float), k) if self.inputs.waves else None

    def probe_values(self, Y, times) -> np.ndarray:
        out = self.Cx @ Y
        if self.Cd.nnz:
            out = out + self.Cd @ self.rates(Y, np.asarray(times, float))
        u = self._u(times, 0)
        if u is not None:
            out = out + self.Du @ u
            if self.Du1 is not None and self.Du1.nnz:
                out = out + self.Du1 @ self._u(times, 1)
        return out

    @property
    def n_probes(self) -> int:
        return self.Cx.shape[0]

    def guard_rows(self, Y, times) -> np.ndarray:
        out = self.gs.Cg @ Y
        u = self._u(times, 0)
        return out + self.gs.Dg @ u if u is not None else out

    def guard_rates(self, dY, ks) -> np.ndarray:
        out = self.gs.Cg @ dY
        u1 = self._u(ks, 1)
        return out + self.gs.Dg @ u1 if u1 is not None else out

    def guard_now(self, y, t):
        """(values, rates, scales) of every guard at one instant (as `modes.Config`)."""
        rows = self.guard_rows(y[:, None], [t])[:, 0]
        dy = self.rate(y, t)
        Cg, Dg = self.gs.Cg, self.gs.Dg
        rate = Cg @ dy
        size = abs(Cg) @ np.abs(y)
        dsize = abs(Cg) @ np.abs(dy)
        if self.inputs.waves:
            u0, u1 = self.inputs.at(t, 0), self.inputs.at(t, 1)
            rate = rate + Dg @ u1
            size = size + abs(Dg) @ np.abs(u0)
            dsize = dsize + abs(Dg) @ np.abs(u1)
        which = self.gs.argmin_rows(rows) if self.gs.guards else []
        vals = self.gs.values(rows[:, None])[:, 0] if which else np.zeros(0)
        return vals, rate[which], size[which], dsize[which]
