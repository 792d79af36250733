"""Topology checks on the network graph, before any matrix is built.

A network has no unique solution when a group of nodes has no path to ground (its across
variables float), when across sources form a loop (they fight), or when through sources
alone connect a group of nodes to the rest (a cut-set of through sources: the through
variable has nowhere to go). Each is reported in the user's terms, naming nodes and elements.

The connectivity is worked out with a union-find (small networks) or scipy's
`connected_components` (large ones); networkx is used only to name the loop in an error
message, and by `graph` for the callers that want a graph.
"""
from __future__ import annotations

from ..errors import SimulationError
from ..model.kinds import ACROSS_SOURCE, DX, KINDS, THROUGH_SOURCE, THROUGH_STORE, X
from ..model.probes import GROUND

LARGE = 2000        # elements above which the components come from scipy


class TopologyError(SimulationError):
    """A singular network explained by its topology (exit 3, as the contract lists it)."""


def graph(net, skip_kinds=()):
    """The network as a networkx MultiGraph: nodes, and one edge per port of each element
    (key = its name, and `.port` after it for the ports of a multi-port element)."""
    import networkx as nx

    g = nx.MultiGraph()
    g.add_node(GROUND)
    g.add_nodes_from(net.nodes)
    for el in net.elements.values():
        if el.kind not in skip_kinds:
            for key, port in _port_keys(el):
                g.add_edge(port.nodes[0], port.nodes[1], key=key, kind=el.kind)
    return g


def _port_keys(el):
    """(key, Port) per port of `el`: its name for a one-port element, NAME.PORT otherwise."""
    if len(el.ports) == 1:
        return [(el.name, el.ports[0])]
    return [(f"{el.name}.{pt.name}", port) for pt, port in zip(el.etype.ports, el.ports)]


def check(net):
    """Raise TopologyError if the network is singular by its structure (or, with couplers,
    controlled sources or couplings, by its matrices: `_pencil_check`)."""
    _across_loops(net)
    _graph_check(net)
    switched = any(KINDS[el.etype.kind].modes for el in net.elements.values())
    if _has_constraints(net) and not switched:
        _pencil_check(net)      # (a switched network's modes are checked one by one as each
                                # is built, naming the modes and the time: engine.switched)


def _has_constraints(net) -> bool:
    """Whether the network has couplers, controlled sources or couplings (constraints the
    graph of its ports does not show)."""
    return any(KINDS[el.etype.kind].coupler or KINDS[el.etype.kind].controlled
               or el.etype.couples for el in net.elements.values())


def _graph_check(net):
    """Floating nodes and cut-sets of through sources, named (the couplers among the elements
    that reach floating nodes named too: a port ties its two nodes to each other only)."""
    g = _Graph(net)
    labels = g.labels(lambda kind: kind != THROUGH_SOURCE)
    comp = g.first_floating(labels)
    if comp is None:
        return
    nodes = [n for n in net.nodes if n in comp]
    sources = [e.name for e in net.elements.values()
               if e.kind == THROUGH_SOURCE and (set(e.nodes) & comp)]
    first = net.elements[next(e for e in net.elements if set(net.elements[e].nodes) & comp)]
    shown = ", ".join(f"'{n}'" for n in nodes)
    if sources:
        msg = (f"node(s) {shown} connect to the rest of the network only through the source(s) "
               f"{', '.join(sources)}: a cut-set of through sources, whose through variable"
               " has nowhere to go")
    else:
        msg = f"node(s) {shown} have no path to ground, so their across variable floats"
    touching = [e.name for e in net.elements.values()
                if KINDS[e.etype.kind].coupler and set(e.nodes) & comp]
    if touching:
        msg += (f" (they meet the coupler(s) {', '.join(touching)}: a coupler's port fixes the"
                " difference of its two nodes, not their level)")
        first = net.elements[touching[0]]
    raise TopologyError(msg, first.pos, _hint(net, nodes))


def _pencil_check(net):
    """TopologyError naming the couplers and controlled sources of a network whose matrices
    are singular (`pencil.singular`: two transformers in parallel, a loop of controlled
    sources that fixes nothing)."""
    from .pencil import singular

    names = singular(net)
    if names is None:
        return
    el = net.elements[names[0]] if names else next(iter(net.elements.values()))
    raise TopologyError(f"the couplers or controlled sources {', '.join(names)} make the network"
                        " singular: their constraints leave it without a unique solution"
                        " (they fix the same across or through twice, or fix nothing)",
                        el.pos, "remove one of them, or put a passive element between them")


def _hint(net, nodes):
    """What would tie floating nodes of one domain to ground, in the library's type names:
    a grounded across store on one of them (a mass) or a through store or dissipator to
    ground; where no across store is grounded, a dissipator to ground (a large resistor)."""
    from ..model.library import domains

    doms = {net.node_domain[n] for n in nodes}
    dom = domains().get(next(iter(doms))) if len(doms) == 1 else None
    if dom is not None:
        by_kind: dict = {}
        for et in dom.types.values():
            by_kind.setdefault((et.kind, et.grounded), et.name)
        store = next((n for (k, g), n in by_kind.items() if g and KINDS[k].state), None)
        through = next((n for (k, g), n in by_kind.items() if KINDS[k].state == THROUGH_STORE), None)
        dissipator = next((n for (k, g), n in by_kind.items()
                           if not g and KINDS[k].passive and not KINDS[k].state), None)
        if store and through and dissipator:
            return f"add a {store} on one of them, or a {through} or {dissipator} to ground"
        if dissipator:
            return f"add a {dissipator} to ground (a large one will do)"
    return "connect them to ground with a passive element"


def _across_loops(net):
    """Across sources in a loop (or in parallel) over-determine the across variables."""
    uf = UnionFind()
    for el in _of_kind(net, ACROSS_SOURCE):
        for port in el.ports:
            if not uf.union(*port.nodes):
                _across_loop_error(net, el)


def _across_loop_error(net, culprit):
    """The loop that `culprit` closes, named as networkx's shortest path through the
    across sources before it gives it."""
    import networkx as nx

    forest = nx.Graph()
    for el in net.elements.values():
        if el is culprit:
            break
        if el.kind == ACROSS_SOURCE:
            for port in el.ports:
                forest.add_edge(*port.nodes, name=el.name)
    a, b = culprit.ports[0].nodes
    path = nx.shortest_path(forest, a, b)
    names = [forest.edges[u, v]["name"] for u, v in zip(path, path[1:])] + [culprit.name]
    raise TopologyError(
        f"the across sources {', '.join(names)} form a loop: they fix the same across"
        " difference twice", culprit.pos,
        "remove one of them, or put a passive element in series")


def index_one(net) -> bool:
    """True when the network has no loop of across sources and A-kind elements and no
    cut-set of through sources and T-kind elements: then E·ẋ + G·x = B·u is index 1.

    The same answer as `netsim.engine.stepper.index_one` (networkx), without building a graph.
    A network with couplers, controlled sources or couplings is not judged by its graph
    (their constraints tie ports the graph does not join): `pencil.index_one` decides on its
    matrices (False where it cannot tell)."""
    if _has_constraints(net):
        from .assemble import assemble
        from .pencil import index_one as pencil_index_one

        s = assemble(net, probes=[])        # (no probe integrals: they never feed back)
        G = s.G
        if s.laws is not None:              # a law's row as its slope at rest makes it
            G = (G - s.laws.jacobian(s.laws.values(s.x0)[2])).tocsr()   # (B1: j − g(z))
        return pencil_index_one(s.E, G)
    g = _Graph(net)
    labels = g.labels(_across_store)
    uf = UnionFind()
    for el in _of_kind(net, ACROSS_SOURCE):
        for a, b in (port.nodes for port in el.ports):
            if not uf.union(labels[g.index[a]], labels[g.index[b]]):
                return False
    labels = g.labels(lambda kind: not _through_fixed(kind))
    return not g.any_apart(labels, _through_fixed)


def _across_store(kind: str) -> bool:
    """An across store: a kind whose through is the rate of its across (A)."""
    return any(t.space == DX for t in KINDS[kind].through[0])


def _through_fixed(kind: str) -> bool:
    """A kind whose through variable does not follow from the across variables at the same
    instant: a through store or a through source (T, through_source). A cut-set of them
    alone fixes a through variable, as a loop of across sources and stores fixes an across."""
    terms = KINDS[kind].through[0]
    return KINDS[kind].state == THROUGH_STORE or all(t.space not in (X, DX) for t in terms)


# ---------------------------------------------------------------- connectivity

def _of_kind(net, kind):
    """The elements of one kind, in order."""
    from itertools import compress
    from operator import attrgetter

    els = net.elements.values()
    return compress(els, map(kind.__eq__, map(attrgetter("etype.kind"), els)))


class UnionFind:
    """Disjoint sets over hashable items (created on first use); check.states uses it too."""

    __slots__ = ("parent",)

    def __init__(self):
        self.parent = {}

    def find(self, a):
        parent = self.parent
        p = parent.setdefault(a, a)
        while p != a:
            q = parent[p]
            parent[a] = q               # path halving
            a, p = p, q
        return a

    def union(self, a, b) -> bool:
        """Join the sets of a and b; False if they were one set already."""
        ra, rb = self.find(a), self.find(b)
        if ra == rb:
            return False
        self.parent[ra] = rb
        return True


class _Graph:
    """The network's nodes (ground first, then `net.nodes` in order, then any other element
    node) as 0..n-1, and the ends and kinds of its elements' ports (one edge per port), for
    component labels: with a union-find for small networks, scipy's connected_components
    (arrays) for large ones."""

    def __init__(self, net):
        from itertools import chain
        from operator import attrgetter

        order = [GROUND] + net.nodes
        if GROUND in net.nodes:
            order = [GROUND] + [n for n in net.nodes if n != GROUND]
        self.order = order
        self.index = index = dict(zip(order, range(len(order))))
        els = list(net.elements.values())
        ends = list(chain.from_iterable(map(attrgetter("nodes"), els)))   # two per port
        kinds = list(map(attrgetter("etype.kind"), els))
        if len(ends) != 2 * len(els):                   # multi-port elements: a kind per port
            kinds = [el.etype.kind for el in els for _ in el.ports]
        self.large = len(els) > LARGE
        if self.large:
            import numpy as np

            try:
                self.ends = np.fromiter(map(index.__getitem__, ends), dtype=np.int64,
                                        count=len(ends)).reshape(-1, 2)
            except KeyError:                            # nodes outside net.nodes
                self._more_nodes(ends)
                self.ends = np.fromiter(map(index.__getitem__, ends), dtype=np.int64,
                                        count=len(ends)).reshape(-1, 2)
            self.kind_codes = code = {k: j for j, k in enumerate(sorted(set(kinds)))}
            self.kind_of = np.fromiter(map(code.__getitem__, kinds), dtype=np.int8, count=len(kinds))
            self.kinds = kinds
        else:
            if not index.keys() >= set(ends):
                self._more_nodes(ends)
            self.kinds = kinds
            self.ends = list(zip(*[iter(map(index.__getitem__, ends))] * 2))

    def _more_nodes(self, ends):
        """Number the element nodes that `net.nodes` does not list, after it, in order."""
        index, order = self.index, self.order
        for n in ends:
            if n not in index:
                index[n] = len(order)
                order.append(n)

    def mask(self, keep):
        """The ports whose kind `keep` accepts (a boolean array, for large networks)."""
        import numpy as np

        m = np.zeros(len(self.kinds), dtype=bool)
        for k, c in self.kind_codes.items():
            if keep(k):
                m |= self.kind_of == c
        return m

    def labels(self, keep):
        """A component label for each node, joining the ends of the elements `keep` accepts."""
        n = len(self.order)
        if self.large:
            import numpy as np
            import scipy.sparse as sp
            from scipy.sparse.csgraph import connected_components

            ends = self.ends[self.mask(keep)]
            adj = sp.coo_matrix((np.ones(len(ends), dtype=np.int32), (ends[:, 0], ends[:, 1])),
                                shape=(n, n)).tocsr()
            return connected_components(adj, directed=False)[1]
        uf = UnionFind()
        for (a, b), kind in zip(self.ends, self.kinds):
            if keep(kind):
                uf.union(a, b)
        return [uf.find(j) for j in range(n)]

    def first_floating(self, labels):
        """The nodes of the first component (in node order) without ground, or None."""
        ground = labels[0]
        if self.large:
            apart = (labels != ground).nonzero()[0]
            if not len(apart):
                return None
            return {self.order[j] for j in (labels == labels[apart[0]]).nonzero()[0].tolist()}
        first = next((j for j, x in enumerate(labels) if x != ground), None)
        if first is None:
            return None
        return {self.order[j] for j, x in enumerate(labels) if x == labels[first]}

    def any_apart(self, labels, which) -> bool:
        """Whether an element that `which` accepts has its ends in two components."""
        if self.large:
            ends = self.ends[self.mask(which)]
            return bool((labels[ends[:, 0]] != labels[ends[:, 1]]).any())
        return any(labels[a] != labels[b]
                   for (a, b), kind in zip(self.ends, self.kinds) if which(kind))
