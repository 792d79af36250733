"""One mode configuration of a switched network: its linear system, reduced exactly, built
once (`Configs` caches them by the modes of every switched element).

A configuration holds what the run needs of that linear network: the assembled system, its
reduction ẏ = A·y + Σ B_k·u⁽ᵏ⁾, x = T·y + Σ W_k·u⁽ᵏ⁾, the probe map of the netlist's probes
and of the guards, the exponential integrator (engine/integrators/expo.py), a propagator
kept for locating events (its cache apart from the march's), and the consistent restart
from the unknowns x at any instant (keeping the stored quantities E·x: reduce's
consistent_start).
"""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import scipy.sparse as sp

from ...errors import SimulationError
from ...model.kinds import KINDS
from ..integrators.expo import NODES, Exponential, Propagator
from .guards import GuardSet
from .stamp import word


# the most states a configuration may have: engine/transient.MAX_EXPO_STATES, the exponential
# integrator's own bound (not imported: transient imports this package; a test keeps them equal)
MAX_STATES = 150


class _Expo(Exponential):
    """The exponential integrator, remembering how many substeps per knot interval its last
    accepted pass took (`last_m`): an event is located with as many."""

    last_m = 1

    def states(self, y, knots, spans, m, q):
        self.last_m = m
        return super().states(y, knots, spans, m, q)


class Config:
    """The linear network of one mode configuration (`modes`: {name: internal mode})."""

    def __init__(self, net, probes, initial, modes, els, start_d):
        from ..assemble import assemble
        from ..integrators.ode import Integrator
        from ..reduce import reduce_system
        from ..signals import ProbeMap

        self.modes = dict(modes)
        s = self.system = assemble(net, probes, initial, self.modes)
        start_d(s)
        self.red = red = reduce_system(s.E, s.G, s.B, s.names)
        if red.A.shape[0] > MAX_STATES:
            raise SimulationError(
                f"this network with switched elements has {red.A.shape[0]} states: netsim"
                f" integrates switched networks exactly only up to {MAX_STATES}",
                hint="fewer states, or replace the switched elements by smooth laws (B1)")
        self.probes = ProbeMap(s, red)
        self.ode = Integrator(s, red, "auto", None, self.probes)
        self.expo = _Expo(self.ode)
        self.inputs = self.ode.inputs
        self.gs = GuardSet(els, self.modes, s.names, s.B.shape[1], s.const)
        zero = sp.csr_matrix((self.gs.size, s.n))
        fake = SimpleNamespace(Cx=self.gs.Cg, Cd=zero, Du=self.gs.Dg, Du1=None)
        self.gmap = ProbeMap(fake, red)
        self.locator = Propagator(red.A, NODES + 2, accurate=True)
        self.need = max(len(red.Wk), len(red.Hk), len(red.Bk)) + 1

    # ---- states
    def u_derivs(self, t):
        """u⁽ᵏ⁾(t), right-continuous, for k = 0 .. as far as this system needs."""
        return [self.inputs.at(t, k) for k in range(self.need)]

    def x_of(self, y, t) -> np.ndarray:
        """The assembled unknowns x = T·y + Σ W_k·u⁽ᵏ⁾(t)."""
        x = self.red.T @ y
        for k, W in enumerate(self.red.Wk):
            if np.any(W):
                x = x + W @ self.inputs.at(t, k)
        return x

    def first(self) -> np.ndarray:
        """The start at t = 0 from the netlist's initial values (x0, e0 of the system)."""
        from ..reduce import consistent_start

        return consistent_start(self.red, self.system.x0, self.u_derivs(0.0), self.system.e0)

    def restart(self, x, t) -> np.ndarray:
        """y at t from the unknowns x of the configuration before: E·x kept as far as this
        configuration's constraints allow, then x itself (reduce.consistent_start)."""
        from ..reduce import consistent_start

        return consistent_start(self.red, x, self.u_derivs(t), self.system.E @ x)

    def rate(self, y, t) -> np.ndarray:
        """ẏ = A·y + Σ B_k·u⁽ᵏ⁾(t)."""
        dy = self.red.A @ y
        for k, B in enumerate(self.red.Bk):
            if np.any(B):
                dy = dy + B @ self.inputs.at(t, k)
        return dy

    # ---- what the run and the sampler ask of any configuration (LawConfig answers too)
    def eigenvalues(self) -> np.ndarray:
        """The eigenvalues of A: the rates the configuration can ring and decay at."""
        A = self.red.A
        return np.linalg.eigvals(A) if A.size else np.zeros(0)

    def segment(self, y, ks, rtol, atol) -> np.ndarray:
        """The states at the knots ks (ks[0] the time of y), as the exponential march gives
        them; `last_m` its substeps per knot interval."""
        Y = self.expo._segment(y, ks, rtol, atol)
        self.last_m = self.expo.last_m
        return Y

    def rates(self, Y, ks) -> np.ndarray:
        """ẏ at the states Y and times ks."""
        return self.red.A @ Y + self.expo.forcing(ks)

    def guard_rates(self, dY, ks) -> np.ndarray:
        """The guard rows' rates for the state rates dY at the times ks."""
        drows = self.gmap.Py @ dY
        for k, P in self.gmap.Pk:
            drows = drows + P @ self.inputs.at(ks, k + 1)
        return drows

    def unknowns(self, Y, dY, ks):
        """(X, Ẋ): the assembled unknowns and their rates at the states Y, dY."""
        X, dX = self.red.T @ Y, self.red.T @ dY
        for k, W in enumerate(self.red.Wk):
            if np.any(W):
                X = X + W @ self.inputs.at(ks, k)
                dX = dX + W @ self.inputs.at(ks, k + 1)
        return X, dX

    def jump(self, y, t) -> np.ndarray:
        """The state just after the sources' breakpoint t (their jumps applied exactly)."""
        return self.ode.across_jump(y, t)

    @property
    def n_probes(self) -> int:
        return self.probes.Py.shape[0]

    def probe_values(self, Y, times) -> np.ndarray:
        return self.probes.values(Y, times, self.inputs)

    @property
    def floor(self) -> float:
        """The rounding floor the exponential march reached (0: none), of the peaks."""
        return self.expo.floor or 0.0

    label = "exponential"

    # ---- guards
    def guard_rows(self, Y, times) -> np.ndarray:
        """The guard rows' values at states Y (r × m) at `times` (m,)."""
        return self.gmap.values(Y, np.asarray(times, float), self.inputs)

    def guard_now(self, y, t):
        """(values, rates, scales) of every guard at one instant: the value (min of its
        rows), the rate of its least row, and the size of the terms of that row (what a
        value or a rate is small against)."""
        rows = self.guard_rows(y[:, None], [t])[:, 0]
        dy = self.rate(y, t)
        rate = self.gmap.Py @ dy
        size = np.abs(self.gmap.Py) @ np.abs(y)
        dsize = np.abs(self.gmap.Py) @ np.abs(dy)
        for k, P in self.gmap.Pk:
            rate = rate + P @ self.inputs.at(t, k + 1)
            size = size + np.abs(P) @ np.abs(self.inputs.at(t, k))
            dsize = dsize + np.abs(P) @ np.abs(self.inputs.at(t, k + 1))
        which = self.gs.argmin_rows(rows) if self.gs.guards else []
        vals = self.gs.values(rows[:, None])[:, 0] if which else np.zeros(0)
        return vals, rate[which], size[which], dsize[which]

    def guard_derivatives(self, y, t, order):
        """The guard rows' time derivatives of orders 0 .. `order` at one instant, exact on
        this mode's solution, and the sizes of the terms each is made of (what it is small
        against): (D, S), each (order + 1) × rows.

        y⁽ʲ⁺¹⁾ = A·y⁽ʲ⁾ + Σ B_k·u⁽ᵏ⁺ʲ⁾ and rows⁽ʲ⁾ = Py·y⁽ʲ⁾ + Σ P_k·u⁽ᵏ⁺ʲ⁾: the sign of a
        guard that is zero with zero rate at a restart is that of its first derivative that
        is not (two diodes of a bridge's pair released at once: the second one's current has
        a double zero there)."""
        Py = self.gmap.Py
        D = np.empty((order + 1, Py.shape[0]))
        S = np.empty_like(D)
        yj = np.asarray(y, float)
        for j in range(order + 1):
            if j:
                yj = self._derivative(yj, t, j)
            D[j], S[j] = Py @ yj, np.abs(Py) @ np.abs(yj)
            for k, P in self.gmap.Pk:
                u = self.inputs.at(t, k + j)
                D[j] += P @ u
                S[j] += np.abs(P) @ np.abs(u)
        return D, S

    def _derivative(self, yj, times, j):
        """y⁽ʲ⁾ from y⁽ʲ⁻¹⁾ on this mode's reduced ODE: A·y⁽ʲ⁻¹⁾ + Σ B_k·u⁽ᵏ⁺ʲ⁻¹⁾ at `times`
        (one instant, or the knots as columns)."""
        nxt = self.red.A @ yj
        for k, B in enumerate(self.red.Bk):
            if np.any(B):
                nxt = nxt + B @ self.inputs.at(times, k + j - 1)
        return nxt

    def higher(self, dY, ks, order):
        """The assembled unknowns' derivatives of orders 2 .. `order` at the knots ks, from
        the state rates dY there: [Ẍ, ...] (what a guard's higher derivatives are small
        against, as `unknowns` gives Ẋ for its rate)."""
        out, yj = [], dY
        for j in range(2, order + 1):
            yj = self._derivative(yj, ks, j)
            X = self.red.T @ yj
            for k, W in enumerate(self.red.Wk):
                if np.any(W):
                    X = X + W @ self.inputs.at(ks, k + j)
            out.append(X)
        return out

    def evaluate(self, y, t, tau, m):
        """The exact state at t + tau from y at t: e^{Aτ} and the forcing's Gauss quadrature
        on m equal substeps (as many as the march's accepted pass)."""
        if tau <= 0.0:
            return y
        h = tau / m
        Phi, W = self.locator.at(h)
        c = self.locator.c
        for i in range(m):
            t0 = t + i * h
            b = self.expo.forcing(t0 + h * c)                  # r × q
            y = Phi @ y + np.einsum("jab,bj->a", W, b)
        return y


def describe(modes, net) -> str:
    """The switched elements' modes in words: 'D1 off, D2 off'."""
    return ", ".join(f"{name} {word(m)}" for name, m in modes.items())


def dependent_rows(E, G, s=0.7373):
    """Combinations of the equations that cancel in the pencil s·E + G (rows over the
    equations): the left singular vectors of its negligible singular values, after
    balancing (reduce.ruiz_scaling). Names the culprits of a singular mode whatever step
    of the reduction found it."""
    import scipy.linalg as la

    from ..reduce import RANK_TOL, ruiz_scaling

    E, G = E.toarray(), G.toarray()
    dr, dc = ruiz_scaling(E, G)
    M = (s * E + G) * dr[:, None] * dc[None, :]
    U, sv, _ = la.svd(M)
    small = sv <= RANK_TOL * max(sv.max(initial=0.0), 1e-300)
    return (U[:, small] * dr[:, None]).T


class Configs:
    """The configurations of one run, each built once (`get`); a singular one is a
    SimulationError that names the elements' modes and the time."""

    def __init__(self, net, probes, initial, start_d):
        self.net, self.probes, self.initial, self.start_d = net, probes, initial, start_d
        self.els = [el for el in net.elements.values() if KINDS[el.etype.kind].modes]
        self.cache: dict = {}
        # with laws too, each configuration is marched by Newton (law_config.LawConfig);
        # `shared`: the run's settings (t_stop, step, rtol, atol) and its scales
        self.laws = any(KINDS[el.etype.kind].law_row for el in net.elements.values())
        self.shared: dict = {}

    def _named(self, exc, modes) -> str:
        """The reduction's message, naming the equations that cancel where it did not."""
        from ..assemble import assemble
        from ..reduce import _singular_message

        text = str(exc)
        if ":" in text:
            return text
        s = assemble(self.net, self.probes, self.initial, modes)
        rows = dependent_rows(s.E, s.G)
        return _singular_message(rows, s.names) if rows.size else text

    def get(self, modes: dict, t: float) -> Config:
        key = tuple(modes[el.name] for el in self.els)
        hit = self.cache.get(key)
        if isinstance(hit, SimulationError):
            raise hit
        if hit is None:
            try:
                if self.laws:
                    from .law_config import LawConfig

                    hit = LawConfig(self.net, self.probes, self.initial, modes, self.els,
                                    self.start_d, self.shared)
                else:
                    hit = Config(self.net, self.probes, self.initial, modes, self.els, self.start_d)
            except SimulationError as exc:
                if "states: netsim integrates" in str(exc):
                    raise
                self.cache[key] = err = SimulationError(
                    f"at t = {t:.9g} s, with the switched elements {describe(modes, self.net)},"
                    f" {self._named(exc, modes)}",
                    hint="in its modes a switched element may fix an across difference or cut"
                         " a path: a finite r_on or r_off, or an element in series or to"
                         " ground, keeps every mode solvable")
                raise err from None
            self.cache[key] = hit
        return hit
