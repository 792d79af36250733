"""The operating point (extension B3): a network's static equilibrium, as the user reads it.

Equilibrium is every source held at its value at t = 0 and every derivative zero: A-kind
elements carry no through (masses and capacitors are open), T-kind elements no across
(springs and inductors are shorted), laws sit on their curves and switched elements in
the modes consistent with the solution. On the electrical side that is SPICE's DC
operating point, inductor currents from KCL (several inductors sharing a current split it
by their flux linkages from rest, as parallel springs share a load by stiffness).

The equations and their solution are `netsim.engine.static` (with `static_modes` for the
switched elements): node integrals X (displacements, flux linkages) are unknowns beside
the across and through variables, so a mass's static sag under a force source of −m·g is
m·g/k summed down its springs. This module names the results in probe syntax, each in its
domain's own symbols (`v(n)`, `w(n)`, `i(R1)`, `tau(K)`), SI values:

- `across`: every node's across variable;
- `integral`: the integral of the nodes whose integral is static, those that through
  stores, stops or displacement sources tie together, where the across is 0 (a node at a
  DC voltage has a flux linkage growing as v·t: no static value, so none is reported);
- `through`: every element's through variable (per port for couplers);
- `modes`: every switched element's mode (the contract's words);
- `law_args`, `law_slopes`: each law's argument z and its exact slope dg/dz there (what a
  linearisation at the point stamps);
- `free`: the unknowns the equilibrium leaves free and the smallest solution chose (a
  free body under zero net force stays at its rest place, at rest).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..model.probes import GROUND


@dataclass
class OperatingPoint:
    """A network's operating point: the dictionaries of this module's docstring, and the
    engine's solution (`static`, an `engine.static.Static`) for `state`."""

    across: dict
    integral: dict
    through: dict
    modes: dict
    law_slopes: dict = field(default_factory=dict)
    law_args: dict = field(default_factory=dict)
    free: list = field(default_factory=list)
    units: dict = field(default_factory=dict)       # probe text -> its SI unit
    static: object = None

    def state(self, system, initial=()) -> tuple:
        """(x0, e0): the start vector of an assembled `system` at this point, with the
        transient's `initial` values applied on top (`engine.static.start_state`)."""
        from ..engine.static import start_state

        return start_state(self.static, system, initial)

    def as_dict(self) -> dict:
        """What `run --json` gives as `analyses.operating_point`."""
        out = {"across": self.across, "integral": self.integral, "through": self.through,
               "modes": self.modes}
        if self.free:
            out["free"] = list(self.free)
        return out

    def table(self) -> str:
        """The summary's aligned table: probe, value, unit; then the modes."""
        rows = [(k, v) for part in (self.across, self.integral, self.through)
                for k, v in part.items()]
        if not rows:
            return "  (no nodes or elements)"
        w = max(len(k) for k, _ in rows)
        lines = [f"  {k:<{w}}  {v:>14.6g} {self.units.get(k, '')}".rstrip() for k, v in rows]
        if self.modes:
            lines.append("  modes: " + ", ".join(f"{k} {m}" for k, m in self.modes.items()))
        if self.free:
            lines.append("  left free by the equilibrium (taken at rest): " + ", ".join(self.free))
        return "\n".join(lines)


def _symbol(dom, var: str, letter: str) -> str:
    """A domain's own probe symbol for a variable (`w` for a rotational across), else the
    generic letter."""
    return str(getattr(dom, var).get("symbol") or letter)


def _snapped(values: dict) -> dict:
    """The values with rounding noise set to 0: those below 1e-14 of the largest (and of 1e-6
    in SI), what the least-squares solve leaves of an exact zero (a velocity at rest)."""
    tiny = 1e-14 * max([abs(v) for v in values.values()] + [1e-6])
    return {k: (0.0 if abs(v) <= tiny else v) for k, v in values.items()}


def operating_point(net) -> OperatingPoint:
    """The static equilibrium of a network.

    Parameters
    ----------
    net : Network
        A loaded network (its sources are evaluated at t = 0).

    Returns
    -------
    OperatingPoint

    Raises
    ------
    SimulationError
        No unique equilibrium (a free body under a net force, a constant velocity across
        springs, a friction that would slide forever), or Newton not converging (naming the
        laws), or no consistent set of switched modes.
    """
    from ..engine.assemble import assemble
    from ..engine.static import inputs_at_rest
    from ..engine.static_modes import solve_static
    from ..engine.switched.stamp import word
    from ..engine.topology import check
    from ..model.analyses import Probe
    from ..model.library import domains
    from ..model.probes import ProbeRef

    check(net)
    st = solve_static(net)
    doms = domains()
    x = st.x
    index = {nm: i for i, nm in enumerate(st.system.names)}
    across, integral, units = {}, {}, {}
    for nd in net.nodes:
        dom = doms[net.node_domain[nd]]
        key = f"{_symbol(dom, 'across', 'v')}({nd})"
        across[key] = float(x[index[f"v({nd})"]])
        units[key] = dom.probe_unit("v")
    across = _snapped(across)
    for nd, X in st.X.items():
        dom = doms[net.node_domain[nd]]
        if across[f"{_symbol(dom, 'across', 'v')}({nd})"] == 0.0:
            key = f"{_symbol(dom, 'integral', 'x')}({nd})"
            integral[key] = X
            units[key] = dom.probe_unit("x")
    probes = []
    for el in net.elements.values():
        ports = el.etype.ports
        for k, pt in enumerate(ports):
            dom = doms[pt.domain]
            name = el.name if len(ports) == 1 else f"{el.name}.{pt.name}"
            text = f"{_symbol(dom, 'through', 'f')}({name})"
            ref = ProbeRef(text, "f", (el.name,), port=None if len(ports) == 1 else k)
            probes.append(Probe(ref, dom.probe_unit("f"), pt.domain, el.pos))
    sysp = assemble(net, probes, (), st.modes or None)
    u0, _ = inputs_at_rest(sysp)
    vals = sysp.Cx @ x + sysp.Du @ u0
    through = _snapped({pr.text: float(v) for pr, v in zip(probes, vals)})
    units.update((pr.text, pr.unit) for pr in probes)
    modes = {name: word(m) for name, m in st.modes.items()}
    free = [nm for nm in st.free if not nm.startswith("x(") or nm[2:-1] != GROUND]
    return OperatingPoint(across, integral, through, modes, st.law_slopes, st.law_args,
                          free, units, st)

