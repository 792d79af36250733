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


def _port_nodes(el) -> list:
    """The (p, n) node pair of each port of `el` (its nodes, two per port)."""
    nodes = el.nodes
    return [nodes[k:k + 2] for k in range(0, len(nodes), 2)]


def _join(uf, el) -> bool:
    """Join the two nodes of each port of `el` in `uf`; True if any pair was apart."""
    return any([uf.union(a, b) for a, b in _port_nodes(el)])


def states(net) -> dict:
    """The state variables the network will have, by kind, with the dependent stores named.

    An across store (A) is a state unless across sources and earlier across stores already
    fix its across difference (a loop); a through store (T) is a state unless through sources
    and other through stores alone fix its through variable (a cut-set, e.g. springs in series
    through a massless node). Integrals are the x(...) the probes and initial values read.

    Parameters
    ----------
    net : Network

    Returns
    -------
    dict
        ``across`` and ``through``: (state label, element name) of the states;
        ``fixed_across``, ``fixed_through``: the same of the stores that are not states;
        ``integrals``: the x(...) labels; ``order``: how many states.
    """
    els = list(net.elements.values())
    ua = UnionFind()
    for el in els:
        if el.kind == kinds.ACROSS_SOURCE:
            _join(ua, el)
    across, fixed_a = [], []
    for el in els:
        if kinds.KINDS[el.kind].state == kinds.ACROSS_STORE:
            for a, b in _port_nodes(el):
                label = f"v({a})" if b == "ground" else f"v({a},{b})"
                (across if ua.union(a, b) else fixed_a).append((label, el.name))
    from ..model.library import domains

    sym = {d: dom.through["symbol"] for d, dom in domains().items()}
    ut = UnionFind()
    for el in els:
        if el.kind in (kinds.A, kinds.D, kinds.ACROSS_SOURCE):
            _join(ut, el)
    through, fixed_t = [], []
    for el in els:
        if kinds.KINDS[el.kind].state == kinds.THROUGH_STORE:
            label = f"{sym.get(el.domain, 'f')}({el.name})"
            (fixed_t if _join(ut, el) else through).append((label, el.name))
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
