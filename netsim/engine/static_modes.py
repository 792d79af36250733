"""The equilibrium's modes and its failures (B3): switched elements solved, checked and flipped.

`netsim.engine.static` writes and solves the static equations of one configuration of
modes; this module finds the configuration. Switched elements start in their most
constrained mode (a stop in contact on the bound nearer rest, a friction stuck, a diode
off as SPICE starts, a switch by its waveform at t = 0); after each solve the modes that
the solution contradicts are flipped (a stop in contact that would pull is free, a free
stop past its bound is in contact, a stuck friction whose holding force exceeds its
breakaway slides, a sliding one whose relative velocity does not agree sticks, a diode
off with v > vf is on, one on with a negative current off), bounded and never revisiting a
configuration. A configuration without a solution whose free group touches a free stop or
a blocking diode closes it; else it is no equilibrium, said from the left null vector.
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp

from ..errors import SimulationError
from ..model.kinds import DIODE, FRICTION, KINDS, STOP, SWITCH
from .static import MAX_DENSE, Equations, NewtonFailure, Static, _norm, _solve_levels, start_state


def _free_group(eqs, null, F):
    """The left null direction that carries the residual: (weights per row, net residual)."""
    w = null @ (null.T @ (eqs.rs * F))
    if not np.any(w):
        return w, 0.0
    w = w / np.max(np.abs(w))
    return w, float(w @ (eqs.rs * F))


def _inconsistent(net, eqs, w, system):
    """The SimulationError of equations least squares cannot satisfy, said from the rows
    that the left null vector `w` weighs (KCL rows: a free body under a net force; others:
    a constant across difference over through stores)."""
    big = np.flatnonzero(np.abs(w) > 1e-6)
    nodes = [eqs.what[r][2:-1] for r in big if r < len(net.nodes)]
    if nodes and all(r < len(net.nodes) for r in big):
        w = w * np.sign(w[big[np.argmax(np.abs(w[big]))]])
        force = float(np.sum(w[big] * eqs.b[big]))     # b of a KCL row: the through entering
        bodies = [el.name for el in net.elements.values()
                  if KINDS[el.kind].state == "across" and any(nd in nodes for nd in el.nodes)]
        from ..model.library import domains

        unit = domains()[net.node_domain[nodes[0]]].probe_unit("f", False)
        who = ", ".join(bodies) if bodies else "node " + ", ".join(nodes)
        verb = "is" if len(bodies) == 1 or (not bodies and len(nodes) == 1) else "are"
        return SimulationError(f"no unique equilibrium: {who} {verb} free under a net force of"
                               f" {force:.6g} {unit} (nothing holds "
                               f"{'it' if len(nodes) == 1 else 'them'} to the reference: no"
                               " through store, contact or across source)",
                               hint="tie it to the reference by a T-kind element, or balance"
                                    " the through sources")
    names = [eqs.what[r] for r in big]
    return SimulationError("no equilibrium: the sources hold a constant nonzero across difference"
                           " over through stores, whose stored quantity then grows without end"
                           f" (rows: {', '.join(names[:6])})",
                           hint="a constant nonzero across difference over T-kind elements has"
                                " no operating point; hold the across source at 0")


def solve_mode(net, modes):
    """The static solution in one mode configuration: (eqs, z, residual norm, w, right)
    with w the left null direction carrying the residual (zeros when none) and right the
    right null basis (the directions the equations leave free); the SVD that gives them
    only where the solve found a rank deficiency or a residual."""
    from .assemble import assemble

    system = assemble(net, [], (), modes or None)
    eqs = Equations(net, system)
    try:
        z, F = _solve_levels(eqs)
    except NewtonFailure:
        _structural(eqs)
        raise
    r = _norm(eqs, F)
    _, J = eqs.residual(z)
    _, rank = eqs.step(F, J)
    w, right = np.zeros(len(F)), np.zeros((eqs.m, 0))
    if rank < eqs.m or r > 1e-9:
        if eqs.m > MAX_DENSE:
            raise SimulationError(f"the operating point of {eqs.m} unknowns has no unique"
                                  " solution, and netsim analyses that (which bodies are"
                                  f" free) densely only up to {MAX_DENSE} unknowns")
        null, right = eqs.spaces(J)
        w, _ = _free_group(eqs, null, F)
    return eqs, z, r, w, right


def _structural(eqs) -> None:
    """Where Newton failed: the SimulationError of a network that has no equilibrium
    whatever its laws' slopes (a free body under a net force), found with every law's slope
    replaced by a generic positive value; nothing when such slopes give a solution (then
    the laws are to blame)."""
    if eqs.m > MAX_DENSE or eqs.laws is None:
        return
    rng = np.random.default_rng(12345)
    slopes = rng.uniform(0.5, 2.0, eqs.laws.count) / np.maximum(eqs.rs[eqs.laws.rows], 1e-300)
    Jl = eqs.laws.jacobian(slopes).toarray()
    J = eqs.A.toarray()
    J[: eqs.n, : eqs.n] -= Jl
    J = sp.csr_matrix(J)
    z, _ = eqs.step(-eqs.b, J)                  # a step from 0: J·z = b in least squares
    F = J @ z - eqs.b
    if _norm(eqs, F) > 1e-9:
        null, _ = eqs.spaces(J)
        w, _ = _free_group(eqs, null, F)
        raise _inconsistent(eqs.net, eqs, w, eqs.s)


def _first_modes(net) -> dict:
    """The most constrained start: a stop in contact on the bound nearer rest, a friction
    stuck, a diode off (as SPICE starts), a switch by its waveform at t = 0."""
    from .switched.stamp import values

    out = {}
    for el in net.elements.values():
        k = el.kind
        if k == STOP:
            v = values(el)
            out[el.name] = "contact+" if abs(v["upper"]) <= abs(v["lower"]) else "contact-"
        elif k == FRICTION:
            out[el.name] = "stuck"
        elif k == DIODE:
            out[el.name] = "off"
        elif k == SWITCH:
            out[el.name] = "closed" if float(el.waveform(0.0)) > 0.5 else "open"
    return out


def _flips(net, eqs, z, modes) -> dict:
    """The modes the solution z contradicts, with the mode each should take instead."""
    from .switched.stamp import values

    s = eqs.s
    index = {nm: i for i, nm in enumerate(s.names)}

    def val(name):
        return z[index[name]] if name in index else 0.0

    out = {}
    for name, mode in modes.items():
        el = net.elements[name]
        v, j = values(el), val(f"f({name})")
        dv = val(f"v({el.nodes[0]})") - val(f"v({el.nodes[1]})")
        if el.kind == STOP:
            d = val(f"f({name}#1)")
            span = max(1.0, abs(d)) * 1e-12
            if mode == "free" and d > v["upper"] + span:
                out[name] = "contact+"
            elif mode == "free" and d < v["lower"] - span:
                out[name] = "contact-"
            elif mode == "contact+" and j < -span * v["k"]:
                out[name] = "free"
            elif mode == "contact-" and j > span * v["k"]:
                out[name] = "free"
        elif el.kind == FRICTION:
            if mode == "stuck" and abs(j) > v["static"] * (1 + 1e-12):
                out[name] = "sliding+" if j > 0 else "sliding-"
            elif mode.startswith("sliding") and dv * (1 if mode == "sliding+" else -1) <= 0:
                small = 1e-12 * max(1.0, abs(dv))
                out[name] = ("stuck" if abs(dv) <= small else   # it slides the other way
                             "sliding-" if mode == "sliding+" else "sliding+")
        elif el.kind == DIODE:
            if mode == "off" and dv > v["vf"] * (1 + 1e-12) + 1e-15:
                out[name] = "on"
            elif mode == "on" and j < -1e-15 * max(1.0, abs(j)):
                out[name] = "off"
    return out


def _release(net, eqs, w, modes) -> dict:
    """An inconsistent configuration whose free group an open switched element touches: the
    free stops there in contact (on the side the net force drives them), blocking diodes on."""
    group = {eqs.what[r][2:-1] for r in np.flatnonzero(np.abs(w) > 1e-6) if r < len(net.nodes)}
    out = {}
    for name, mode in modes.items():
        el = net.elements[name]
        if not group & set(el.nodes):
            continue
        if el.kind == STOP and mode == "free":
            from .switched.stamp import values

            v = values(el)
            out[name] = "contact+" if math.isfinite(v["upper"]) else "contact-"
        elif el.kind == DIODE and mode == "off":
            out[name] = "on"
    index = {nm: i for i, nm in enumerate(eqs.s.names)}
    for name, mode in modes.items():      # a stuck friction whose row carries the residual: a
        row = index.get(f"f({name})")     # belt under it moves on, so it slides
        if mode == "stuck" and row is not None and abs(w[row]) > 1e-6:
            out[name] = "sliding+"
    return out


def solve_static(net) -> Static:
    """The network's equilibrium (the static equations of this module's docstring), the
    switched elements' modes found by solving, checking and flipping (bounded, no cycle)."""
    modes = _first_modes(net)
    seen = set()
    for _ in range(4 * len(modes) + 4):
        key = tuple(sorted(modes.items()))
        if key in seen:
            break
        seen.add(key)
        eqs, z, r, w, right = solve_mode(net, modes)
        if r > 1e-9:
            change = _release(net, eqs, w, modes)
            if not change:
                sliding = [n for n, m in modes.items() if m.startswith("sliding")]
                if sliding:
                    raise SimulationError(f"no equilibrium: {', '.join(sliding)} would slide"
                                          " forever (its holding force exceeds its breakaway"
                                          " force and nothing else balances it)")
                raise _inconsistent(net, eqs, w, eqs.s)
            modes.update(change)
            continue
        change = _flips(net, eqs, z, modes)
        if not change:
            return _result(net, eqs, z, modes, right)
        modes.update(change)
    raise SimulationError("the operating point: no consistent set of modes for "
                          + ", ".join(modes) + " (solve, check and flip cycled)")


def _result(net, eqs, z, modes, right) -> Static:
    """The Static of a solved configuration; the right null basis names the free values."""
    s = eqs.s
    free = []
    if right.shape[1]:
        names = list(s.names) + [f"x({nd})" for nd in eqs.xn]
        big = np.max(np.abs(right), axis=1)
        free = [names[i] for i in np.flatnonzero(big > 1e-8 * max(np.max(big), 1e-300))]
    z = z.copy()       # rounding noise of an exact zero (a velocity at rest) made that zero
    z[np.abs(z) <= 1e-15 * np.max(np.abs(z), initial=0.0)] = 0.0
    X = {nd: float(z[eqs.n + k]) for k, nd in enumerate(eqs.xn)}
    out = Static(net, s, z[: eqs.n].copy(), X, dict(modes), free)
    if s.laws is not None:
        args, _, dg = s.laws.values(out.x)
        out.law_args = dict(zip(s.laws.names, map(float, args)))
        out.law_slopes = dict(zip(s.laws.names, map(float, dg)))
    return out


def start_at_equilibrium(net, system, initial=(), st=None):
    """Set the start (x0, e0) of an assembled transient `system` in place to the network's
    equilibrium `st` (solved here when not given: `static_modes.solve_static`), with the
    `initial` values applied on top: `transient: {initial: equilibrium}` (B3). Returns `st`
    (a switched run assembles one system per mode configuration and solves once)."""
    if st is None:
        st = solve_static(net)
    x0, e0 = start_state(st, system, initial)
    system.x0[:] = x0
    system.e0 = e0
    return st
