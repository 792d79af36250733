"""The state variables a network will have, by kind, as `netsim check` lists them.

An element whose kind stores its across difference (A) is a state unless across sources and
earlier across stores already fix that difference (a loop); one that stores its through
variable (T) is a state unless through sources and other through stores alone fix it (a
cut-set, e.g. springs in series through a massless node). Counted with the engine's own
disjoint sets (`netsim.engine.topology.UnionFind`), without assembling anything.

Couplers, controlled sources and couplings break those rules (a gear makes one of two
inertias redundant; a DC motor's inductor is a state with no A/D path around it): for a
network with any of them the order comes from the engine's exact reduction, and the stores
that are states are picked by rank on it (`exact_states`).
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
        ``integrals``: the x(...) labels; ``order``: how many states; ``method``:
        ``"graph"`` (the rules above) or ``"reduction"`` (`exact_states`, for a network
        with couplers, controlled sources or couplings); ``failed``: why the reduction
        could not run, or None.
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
        if el.kind in _PATHS:        # (a law damper or capacitor is a path as the linear one)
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
    graph = {"across": across, "through": through, "integrals": integrals,
             "fixed_across": fixed_a, "fixed_through": fixed_t,
             "order": len(across) + len(through), "method": "graph", "failed": None}
    if any(kinds.KINDS[el.kind].modes for el in els):
        return mode_states(net, graph)
    return exact_states(net, graph) if has_couplers(net) else graph


# the kinds that join a through store's nodes by another path than through stores (so that
# its through variable is not fixed by a cut-set)
_PATHS = (kinds.A, kinds.D, kinds.ACROSS_SOURCE, kinds.LAW_A, kinds.LAW_D)


def mode_states(net, graph: dict) -> dict:
    """The states of a network with switched elements (B2), which depend on their modes: a
    stop's deflection is a state in every mode, a stuck friction or a conducting ideal diode
    fixes an across difference. Counted exactly in the modes the run starts in (given by
    `initial: state(E)`, else from the initial values, as the run finds them), by the
    engine's reduction of that configuration; each store is then a state when its row of the
    reduction's map on the states raises the rank (as in `exact_states`).

    Returns
    -------
    dict
        As `states`, with ``method`` ``"modes"``, ``modes`` {element: mode} of the start,
        ``deflections`` (label, stop name) and ``fixed_deflections``; when the
        configuration cannot be built ``method`` is ``"graph"``, ``failed`` says why,
        ``order`` is None (the graph rules do not see switched elements: their count would
        be wrong), the stores are listed as the graph rules take them, and a singular
        start (the run fails there too) is the `SimulationError` ``error``, which `netsim
        check` reports as the topology's.
    """
    import numpy as np

    from ..errors import InputError, SimulationError

    stops = [el for el in net.elements.values() if el.kind == kinds.STOP]
    laws = [el.name for el in net.elements.values() if el.kind in kinds.LAWS.values()]
    if laws:                    # integrated whole, mode by mode: no reduction to count on
        return dict(graph, method="graph", per_mode=True, modes={}, deflections=[],
                    fixed_deflections=[], order=None,
                    failed=f"with laws ({', '.join(laws[:3])}{', ...' if len(laws) > 3 else ''})"
                           " beside switched elements the run integrates the whole equations,"
                           " not a reduction")
    try:
        cfg, modes = _start(net)
    except (SimulationError, InputError) as exc:      # (the run fails there too)
        out = dict(graph, method="graph", failed=str(exc).splitlines()[0], per_mode=True,
                   modes={}, deflections=[], fixed_deflections=[], order=None)
        return dict(out, error=exc) if isinstance(exc, SimulationError) else out
    red, index = cfg.red, {nm: i for i, nm in enumerate(cfg.system.names)}
    order = red.A.shape[0]
    stores = [("across", lab, name) for lab, name in graph["across"] + graph["fixed_across"]]
    stores += [("through", lab, name) for lab, name in graph["through"] + graph["fixed_through"]]
    rank = {name: i for i, name in enumerate(net.elements)}
    stores.sort(key=lambda s: rank[s[2]])
    stores += [("deflections", f"d({el.name})", el.name) for el in stops]
    # the integrals for x probes are states of the reduction too, counted apart (last)
    stores += [("integrals", nm, nm) for nm in index if nm.startswith("x(")]
    T = np.asarray(red.T, float)
    W = [np.asarray(w, float) for w in red.Wk]

    def row(M, side, lab, name):
        if side == "integrals":
            return M[index[name]]
        el = net.elements[name]
        if side == "across":
            a, b = el.nodes[:2]
            return sum(sg * M[index[f"v({n})"]] for n, sg in ((a, 1), (b, -1)) if n != "ground")
        own = f"f({name}#1)" if side == "deflections" or el.kind == kinds.LAW_T else f"f({name})"
        return M[index[own]]

    Py = np.array([row(T, *s) for s in stores]).reshape(len(stores), order)
    Pk = [(k, np.array([row(w, *s) for s in stores]).reshape(len(stores), -1))
          for k, w in enumerate(W)]
    rows = _on_states(type("PM", (), {"Py": Py, "Pk": Pk}), order)
    out = dict(graph, across=[], through=[], fixed_across=[], fixed_through=[], order=order,
               method="modes", failed=None, per_mode=True, modes=modes, deflections=[],
               from_rest="transient" not in net.analyses,
               fixed_deflections=[], integrals=[], fixed_integrals=[])
    _sort_stores(out, stores, rows, order)
    out["order"] -= len(out["integrals"])
    out["integrals"] = graph["integrals"]
    del out["fixed_integrals"]
    return out


def _sort_stores(out, stores, rows, order):
    """Each store (side, label, name) under `out[side]` when its row on the states (`rows`)
    adds a new direction to those before it (at most `order`), else under `fixed_<side>`:
    the stores the states are, and those the others fix."""
    import numpy as np

    basis = np.zeros((0, order))
    for (side, lab, name), row in zip(stores, rows):
        rest = row - basis.T @ (basis @ row)
        new = np.linalg.norm(rest) > TOL and len(basis) < order
        if new:
            basis = np.vstack([basis, rest / np.linalg.norm(rest)])
        out[side if new else f"fixed_{side}"].append((lab, name))


def _start(net):
    """The configuration a switched network's transient starts in and its modes (contract
    words): the engine's own start (`netsim.engine.switched.run.start_modes`), for the
    netlist's transient, or from rest without one."""
    from types import SimpleNamespace

    from ..engine.switched.run import start_modes

    tr = net.analyses.get("transient") or SimpleNamespace(initial=[], modes={}, stop=1.0)
    return start_modes(net, tr)


def has_couplers(net) -> bool:
    """Does `net` have a coupler, a controlled source or a coupling (a mutual inductance)?
    Then the graph rules of `states` do not hold: a gear makes one of two inertias redundant,
    a motor's inductor is a state although the graph sees no A/D path around it."""
    for el in net.elements.values():
        k = kinds.KINDS[el.kind]
        if k.coupler or k.controlled or k.couples:
            return True
    return False


TOL = 1e-9     # a store's part on the states below this (rows and columns scaled) is rounding


def _on_states(pm, order):
    """Each store's row of the probe map on the reduced state y, scaled for a fair rank
    test: a row by its largest coefficient on y or on the inputs (a store a source fixes
    keeps only rounding on y), then a column by its largest entry (the states' units)."""
    import numpy as np

    Py = np.array(pm.Py, float)
    if not order or not Py.size:
        return np.zeros((Py.shape[0] if Py.ndim == 2 else 0, order))
    Pu = sum((np.abs(P) for _, P in pm.Pk), np.zeros((Py.shape[0], 1))).max(axis=1)
    rs = np.maximum(np.abs(Py).max(axis=1), Pu)
    Py = Py / np.where(rs > 0, rs, 1.0)[:, None]
    cs = np.abs(Py).max(axis=0)
    return Py / np.where(cs > TOL, cs, 1.0)


_LAST = [None, None]     # (network, its exact states): check and its stiffness note share one


def exact_states(net, graph: dict) -> dict:
    """The states of a network with couplers, controlled sources or couplings, from the
    engine's exact reduction (`netsim.engine.signals.prepare`).

    The order is the size of the reduced ODE. The stores (A and T kinds, as `graph` lists
    them) are then taken in netlist order, and one is a state when its stored variable is
    independent of the states already taken (its row of the probe map on the reduced
    state raises the rank); the others are fixed by them and the sources (the second of two
    inertias on a gear).

    Parameters
    ----------
    net : Network
    graph : dict
        What the graph rules found (`states`): its labels, integrals and store order.

    Returns
    -------
    dict
        As `states`, with ``method`` ``"reduction"`` and ``scales``, the time scales
        1/|λ| of the reduced system's eigenvalues, ascending; when the reduction cannot run (a
        singular network, which `netsim check` reports apart) ``method`` is ``"graph"``,
        ``failed`` says why and ``error`` is the `SimulationError`.
    """
    if _LAST[0] is net:
        return _LAST[1]
    import numpy as np

    from ..engine.signals import prepare
    from ..errors import SimulationError
    from ..model.analyses import resolve_probe

    stores = [("across", lab, name) for lab, name in graph["across"] + graph["fixed_across"]]
    stores += [("through", lab, name) for lab, name in graph["through"] + graph["fixed_through"]]
    rank = {name: i for i, name in enumerate(net.elements)}
    stores.sort(key=lambda s: rank[s[2]])
    texts = [f"f({name})" if side == "through" else lab for side, lab, name in stores]
    pos = net.where()
    try:
        prep = prepare(net, [resolve_probe(net, t, pos) for t in texts])
    except SimulationError as exc:
        return dict(graph, method="graph", failed=str(exc).splitlines()[0], error=exc)
    A = prep.red.A
    order = A.shape[0]
    lam = np.abs(np.linalg.eigvals(A)) if order else np.zeros(0)
    scales = sorted(float(1.0 / x) for x in lam if x > 0 and np.isfinite(x))
    out = dict(graph, across=[], through=[], fixed_across=[], fixed_through=[], order=order,
               method="reduction", failed=None, scales=scales)
    rows = _on_states(prep.probe_map, order)
    rows = rows if len(rows) == len(stores) else np.zeros((len(stores), order))
    _sort_stores(out, stores, rows, order)
    _LAST[:] = [net, out]
    return out
