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
    if _has_constraints(net):
        _pencil_check(net)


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
    """TopologyError naming the couplers and controlled sources of a singular network: where
    det(s·E + G) vanishes for every s (two transformers in parallel, a loop of controlled
    sources that fixes nothing), tried at two values of s on the balanced matrices."""
    import numpy as np

    from .assemble import assemble
    from .reduce import ruiz_scaling

    s = assemble(net, probes=[])
    if index_one_pencil(s.E, s.G):  # index 1 (the cheap sparse test) implies a regular pencil
        return
    rows = cols = None
    if s.n <= DENSE_NAMES:
        import scipy.linalg as la

        E, G = s.E.toarray(), s.G.toarray()
        dr, dc = ruiz_scaling(E, G)
        E, G = E * dr[:, None] * dc[None, :], G * dr[:, None] * dc[None, :]
        for z in (0.6180339887, 1.4142135623):
            sv = la.svdvals(z * E + G)
            if sv.size == 0 or sv[-1] > PENCIL_TOL * sv[0]:
                return
        U, _sv, Vt = la.svd(0.6180339887 * E + G)
        rows, cols = U[:, -1] * dr, Vt[-1] * dc
    else:                           # large: only an exactly singular LU is sure
        import scipy.sparse as sp
        from scipy.sparse.linalg import splu

        for z in (0.6180339887, 1.4142135623):
            try:
                splu(sp.csc_matrix(z * s.E + s.G))
                return
            except RuntimeError:
                pass
    names = _culprits(net, s.names, rows, cols)
    el = net.elements[names[0]] if names else next(iter(net.elements.values()))
    raise TopologyError(f"the couplers or controlled sources {', '.join(names)} make the network"
                        " singular: their constraints leave it without a unique solution"
                        " (they fix the same across or through twice, or fix nothing)",
                        el.pos, "remove one of them, or put a passive element between them")


def _culprits(net, names, rows, cols):
    """The couplers and controlled sources in the support of the null vectors: their own
    rows and unknowns ('f(X)'), and those at the nodes of the support ('v(node)')."""
    import numpy as np

    wanted = [e for e in net.elements.values()
              if KINDS[e.etype.kind].coupler or KINDS[e.etype.kind].controlled]
    if rows is None:
        return [e.name for e in wanted]
    hit_el, hit_nodes = set(), set()
    for vec in (rows, cols):
        vec = np.abs(vec)
        for i in np.flatnonzero(vec > 1e-8 * vec.max()).tolist():
            nm = names[i]
            inner = nm[nm.index("(") + 1:-1].split("#")[0]
            (hit_nodes if nm.startswith("v(") else hit_el).add(inner)
    for e in wanted:                # a controlled source's control, too
        ctl = getattr(e, "control", None)
        if ctl is not None and (set(ctl.ref.targets) & (hit_el | hit_nodes)):
            hit_el.add(e.name)
    out = [e.name for e in wanted if e.name in hit_el or set(e.nodes) & hit_nodes]
    return out or [e.name for e in wanted]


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
    (their constraints tie ports the graph does not join): `index_one_pencil` decides on its
    matrices (False where it cannot tell)."""
    g = _Graph(net)
    if any(not KINDS[k].passive and not KINDS[k].drive for k in set(g.kinds)) or \
            any(el.etype.couples for el in net.elements.values()):
        from .assemble import assemble

        s = assemble(net, probes=[])        # (no probe integrals: they never feed back)
        return index_one_pencil(s.E, s.G)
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


# ---------------------------------------------------------------- index 1 on the matrices

SMALL_BLOCK = 16      # E's blocks up to this size get a dense SVD for their null vectors
CANCEL = 1e-12       # an entry of Nᵀ·G·N this small beside its terms is a cancellation
PENCIL_TOL = 1e-13    # s·E + G this near singular at two values of s: a singular network
DENSE_NAMES = 1500    # up to this many unknowns the singular check names culprits from null vectors
COND_MAX = 1e10       # Nᵀ·G·N worse conditioned than this reads as singular (reduce.RANK_TOL)


def index_one_pencil(E, G) -> bool:
    """True when E·ẋ + G·x = B·u (sparse, square) has index ≤ 1; False when it cannot tell.

    Index ≤ 1 holds exactly when Nᵀ·G·Q is nonsingular, with Q a basis of ker E and N one of
    ker Eᵀ (the algebraic rows then fix the algebraic unknowns, given E·x): the test the
    reduction makes first (`reduce.reduce_system`: [E₁; G₂] of full rank). The stamps give a
    symmetric E whose graph falls apart into small blocks (an inductor, an inertia, two coupled
    inductors) and capacitor networks (Laplacians: a null vector of ones where no capacitor
    reaches ground), so N = Q is found block by block in O(nnz), and Nᵀ·G·N is judged by a
    sparse LU and a 1-norm condition estimate. A non-symmetric E (a source controlled by a
    capacitor's current) or a large block that is no Laplacian: False.
    """
    import numpy as np
    import scipy.sparse as sp

    E, G = sp.csr_matrix(E), sp.csr_matrix(G)
    E.eliminate_zeros()
    if (E - E.T).count_nonzero():
        return False
    N = _null_basis(E)
    if N is None:
        return False
    if N.shape[1] == 0:
        return True
    K = (N.T @ G @ N).tocoo()
    # an entry cancelled to rounding beside the largest term of its algebraic row is a zero
    size = (abs(N).T @ abs(G)).max(axis=1).toarray().ravel()
    keep = abs(K.data) > CANCEL * size[K.row]
    return _nonsingular(sp.csc_matrix((K.data[keep], (K.row[keep], K.col[keep])), K.shape))


def _null_basis(E):
    """A sparse basis of ker E (E symmetric) whose columns lie in E's separate blocks, or None."""
    import numpy as np
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    n = E.shape[0]
    _, lab = connected_components(abs(E), directed=False)
    sizes = np.bincount(lab, minlength=1)
    lone = np.flatnonzero((sizes[lab] == 1) & (E.diagonal() == 0.0))    # a zero row and column
    rows, vals, cols = [lone], [np.ones(lone.size)], [np.arange(lone.size)]
    k = lone.size
    order = np.argsort(lab, kind="stable")
    starts = np.concatenate([[0], np.cumsum(sizes)])
    for c in np.flatnonzero(sizes > 1).tolist():
        ix = order[starts[c]:starts[c + 1]]
        vecs = _block_null(E[ix][:, ix])
        if vecs is None:
            return None
        for v in vecs:
            rows.append(ix)
            vals.append(v)
            cols.append(np.full(ix.size, k))
            k += 1
    cat = np.concatenate
    return sp.csr_matrix((cat(vals), (cat(rows), cat(cols))), shape=(n, k))


def _block_null(B):
    """The null vectors of one connected block of E: by a dense SVD when small; for a
    capacitor network (a Laplacian: off-diagonal ≤ 0, row sums ≥ 0) the ones vector when no
    row sum is left (nothing to ground), none when one is (it is then nonsingular); None for
    a large block of another form."""
    import numpy as np
    import scipy.sparse as sp

    size = B.shape[0]
    if size <= SMALL_BLOCK:
        from .reduce import _rank_svd

        _p, Q, _u, _s, Vt, r = _rank_svd(B.toarray())
        null = Q[:, None] * Vt[r:].T                   # right null columns of the block
        return [col / np.abs(col).max() for col in null.T]
    d = B.diagonal()
    off = B - sp.diags(d)
    if (off > 0.0).count_nonzero() or (d <= 0.0).any():
        return None
    rowsum = np.asarray(B.sum(axis=1)).ravel()
    if (rowsum < -1e-12 * d).any():
        return None
    if (rowsum > 1e-12 * d).any():
        return []
    return [np.ones(size)]


def _nonsingular(K) -> bool:
    """Whether the sparse square matrix K is nonsingular to working accuracy: balanced, then
    a sparse LU (an exactly zero pivot: singular) and a 1-norm condition estimate."""
    import numpy as np
    import scipy.sparse as sp
    from scipy.sparse.linalg import LinearOperator, onenormest, splu

    K = sp.csc_matrix(K)
    K.eliminate_zeros()
    m = K.shape[0]
    if np.diff(K.indptr).min() == 0 or np.bincount(K.indices, minlength=m).min() == 0:
        return False                                   # a zero column or row
    for _ in range(8):                                 # Ruiz balancing, powers of two
        A = abs(K)
        r = 2.0 ** -np.round(np.log2(np.sqrt(A.max(axis=1).toarray().ravel())))
        c = 2.0 ** -np.round(np.log2(np.sqrt(A.max(axis=0).toarray().ravel())))
        K = sp.diags(r) @ K @ sp.diags(c)
    K = K.tocsc()
    try:
        lu = splu(K)
    except RuntimeError:                               # exactly singular
        return False
    inv = LinearOperator(K.shape, matvec=lu.solve, rmatvec=lambda y: lu.solve(y, trans="T"),
                         dtype=float)
    norm = abs(K).sum(axis=0).max()
    est = onenormest(inv) if m > 4 else np.abs(lu.solve(np.eye(m))).sum(axis=0).max()
    return bool(np.isfinite(est) and norm * est < COND_MAX)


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
