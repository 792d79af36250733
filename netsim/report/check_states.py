"""The state variables a network will have, by kind, as `netsim check` lists them.

An element whose kind stores its across difference (A) is a state unless across sources and
earlier across stores already fix that difference (a loop); one that stores its through
variable (T) is a state unless through sources and other through stores alone fix it (a
cut-set, e.g. springs in series through a massless node). Counted with the engine's own
disjoint sets (`netsim.engine.topology.UnionFind`), without assembling anything.
"""
from __future__ import annotations

from ..engine.topology import UnionFind
from ..model import kinds


def states(net) -> dict:
    """The state variables the network will have, by kind, with the dependent stores named.

    An A-kind element is a state unless across sources and earlier A-kind elements already
    fix its across difference (a loop); a T-kind element is a state unless through sources and
    other T-kind elements alone fix its through variable (a cut-set, e.g. springs in series
    through a massless node). Integrals are the x(...) the probes and initial values read.
    """
    els = list(net.elements.values())
    ua = UnionFind()
    for el in els:
        if el.kind == kinds.ACROSS_SOURCE:
            ua.union(*el.nodes)
    across, fixed_a = [], []
    for el in els:
        if el.kind == kinds.A:
            a, b = el.nodes
            label = f"v({a})" if b == "ground" else f"v({a},{b})"
            (across if ua.union(a, b) else fixed_a).append((label, el.name))
    from ..model.library import domains

    sym = {d: dom.through["symbol"] for d, dom in domains().items()}
    ut = UnionFind()
    for el in els:
        if el.kind in (kinds.A, kinds.D, kinds.ACROSS_SOURCE):
            ut.union(*el.nodes)
    through, fixed_t = [], []
    for el in els:
        if el.kind == kinds.T:
            label = f"{sym.get(el.domain, 'f')}({el.name})"
            (fixed_t if ut.union(*el.nodes) else through).append((label, el.name))
    wanted = list(net.probes)
    tr = net.analyses.get("transient")
    wanted += [pr for pr, _, _ in getattr(tr, "initial", [])]
    integrals = []
    for pr in wanted:
        if pr.ref.letter != "x":
            continue
        for t in (pr.ref.targets if not pr.ref.element else pr.ref.targets[:1]):
            label = f"x({t})"
            if t != "ground" and label not in integrals:
                integrals.append(label)
    return {"across": across, "through": through, "integrals": integrals,
            "fixed_across": fixed_a, "fixed_through": fixed_t,
            "order": len(across) + len(through)}
