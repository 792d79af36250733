"""Where the nodes of a network drawing go: chains on a line, else a planar or a spring layout,
spread until every label and every element that hangs from a node to ground has room.

networkx (imported when a layout is asked for) gives a general network its shape: a chain
of nodes is drawn as a straight line (from the end nearest a source), a planar network with
`planar_layout`, anything else with a seeded `spring_layout`. A coupler (`Link`) joins its
ports' nodes in that graph, so that each domain's sub-network is laid out as before and
the coupler's box sits between them, with room for it. The room a label needs comes
from `netsim.report.draw_labels`, the width of a symbol from `netsim.report.draw_symbols`.
"""
from __future__ import annotations

import math
from typing import NamedTuple

from ..model import kinds
from ..model.probes import GROUND
from .draw_labels import GAP, LABEL_OFF, NODE_FS, label_of, label_size, text_size
from .draw_symbols import coupler_size, half_width, is_mechanical, sign_reach

SPACING = 4.0          # shortest distance between neighbouring nodes
DROP_MIN = 1.6         # shortest distance between elements that hang from one node to ground
DROP_DEPTH = 4.6       # from a node to below the ground symbols of its drops
STUB = 0.5             # a coupler's wire out of its box before it turns to its node
GROUND_HALF = 0.35     # half the width of a ground symbol
BOX_TALL = 4.5         # a coupler's box with its name above and its grounds below


class Branch(NamedTuple):
    """One port of an element, drawn as an edge from node `p` to node `n` (an element of one
    port, a two-terminal element, is one branch)."""

    el: object
    p: str
    n: str


def branches(net):
    """Every port of every element but the couplers (`links`) as a `Branch`, in netlist
    order (a coupling has no port: it is drawn between the elements it couples)."""
    for el in net.elements.values():
        if kinds.KINDS[el.kind].coupler:
            continue
        nodes = el.nodes
        for k in range(0, len(nodes), 2):
            yield Branch(el, nodes[k], nodes[k + 1])


class Link(NamedTuple):
    """A coupler, drawn as a box joining its ports' sub-drawings: per port (a, b) its two
    nodes (`ports`). A port with no node but ground-free ends (a floating port, e.g. a
    rigid arm between two points) is drawn in line on the edge between its nodes
    (`line`: its index, or None); otherwise the box sits between the two ports' upper
    nodes (`tops`: a port's p node, its n node when p is ground), their other ends
    (`bottoms`) ground."""

    el: object
    ports: tuple
    line: int | None

    @property
    def tops(self) -> tuple:
        return tuple(n if p == GROUND else p for p, n in self.ports)

    @property
    def bottoms(self) -> tuple:
        return tuple(p if p == GROUND else n for p, n in self.ports)

    def edges(self) -> list:
        """The node pairs the layout keeps side by side: the floating port's two nodes (the
        box in line between them), else the two upper nodes (the box between them)."""
        ta, tb = self.ports[self.line] if self.line is not None else self.tops
        return [(ta, tb)] if GROUND not in (ta, tb) and ta != tb else []


def links(net) -> list:
    """Every coupler of `net` as a `Link`, in netlist order."""
    out = []
    for el in net.elements.values():
        if kinds.KINDS[el.kind].coupler:
            n = el.nodes
            ports = ((n[0], n[1]), (n[2], n[3]))
            line = next((k for k, (p, q) in enumerate(ports) if GROUND not in (p, q) and p != q),
                        None)
            out.append(Link(el, ports, line))
    return out


def link_needs(net) -> dict:
    """{frozenset of the nodes a coupler's box sits between: the room it needs there}."""
    out = {}
    for ln in links(net):
        for key in map(frozenset, ln.edges()):
            w = coupler_size(ln.el)[0] + 2 * (STUB + GROUND_HALF + GAP)
            out[key] = out.get(key, 0.0) + w
    return out


def parallel_groups(net) -> dict:
    """Branches between two nodes, grouped by their pair of nodes."""
    out = {}
    for br in branches(net):
        if GROUND not in (br.p, br.n):
            out.setdefault(frozenset((br.p, br.n)), []).append(br)
    return out


def ground_drops(net) -> dict:
    """node -> (the branches that hang from it to ground, their x offsets under the node,
    the left and the right end of the group with its labels, relative to the node)."""
    groups = {}
    for br in branches(net):
        a, b = br.p, br.n
        if GROUND in (a, b) and a != b:
            groups.setdefault(b if a == GROUND else a, []).append(br)
    out = {}
    for node, group in groups.items():
        lefts, rights = [], []
        for el in (br.el for br in group):   # the label right of each symbol, signs to its left
            mech = is_mechanical(el)
            half = half_width(el, mech)
            lefts.append(max(half, sign_reach(el, mech)))
            rights.append(max(half, LABEL_OFF + label_size(label_of(el))[0]))
        offs = [0.0]
        for i in range(1, len(group)):
            offs.append(offs[-1] + max(DROP_MIN, rights[i - 1] + GAP + lefts[i]))
        c = (offs[0] + offs[-1]) / 2
        offs = [o - c for o in offs]
        out[node] = (group, offs, offs[0] - lefts[0], offs[-1] + rights[-1])
    return out


def _edge_need(group, a, b) -> float:
    """Shortest length of the edge a-b that leaves room for its elements' labels: beside
    the node names for an element on the edge, inside the bracket for a parallel one."""
    names = max(text_size(str(a), NODE_FS, True)[0], text_size(str(b), NODE_FS, True)[0])
    need = SPACING
    for i, br in enumerate(group):
        w = label_size(label_of(br.el))[0]
        if len(group) > 1:
            need = max(need, (w + 2 * GAP) / 0.6)
        if i - (len(group) - 1) / 2 == 0:
            need = max(need, w + names + 2 * GAP)
    return need


def needs_of(nets):
    """Pair groups, drops and coupler boxes (`link_needs`) of each (net, node map) in
    `nets`, for the spacing functions."""
    return [(parallel_groups(n), ground_drops(n), m, link_needs(n)) for n, m in nets]


def _gap_need(needs, a, b) -> float:
    """Distance that node b must keep to the right of node a in a chain, in every network
    of `needs` (the network laid out, and its analogs through their node maps)."""
    need = SPACING
    for pairs, drops, m, boxes in needs:
        ma, mb = (a, b) if m is None else (m.get(a), m.get(b))
        group = pairs.get(frozenset((ma, mb)))
        if group:
            need = max(need, _edge_need(group, ma, mb))
        right = drops[ma][3] if ma in drops else 0.0
        left = -drops[mb][2] if mb in drops else 0.0
        box = boxes.get(frozenset((ma, mb)), 0.0)
        if ma in drops or mb in drops or box:
            need = max(need, right + GAP + box + left)
    return need


def _extent(needs, n) -> tuple:
    """Left and right reach of node n's drops (with labels), over every network of `needs`."""
    lo, hi = 0.0, 0.0
    for _, drops, m, _ in needs:
        k = n if m is None else m.get(n)
        if k in drops:
            lo, hi = min(lo, drops[k][2]), max(hi, drops[k][3])
    return lo, hi


def layout(net, also=()) -> dict:
    """Positions of the non-ground nodes: chains on a line, else a planar or spring layout,
    spread so that labels and the elements that hang from nodes keep apart.

    Parameters
    ----------
    net : Network
    also : sequence of (Network, dict)
        Analogs drawn at the same positions, each with its node map {node of net: node of
        the analog}: their labels need room too.

    Returns
    -------
    dict
        Node -> (x, y) in drawing units; connected components side by side.
    """
    import networkx as nx

    g = nx.Graph()
    g.add_nodes_from(net.nodes)
    for br in branches(net):
        if GROUND not in (br.p, br.n):
            g.add_edge(br.p, br.n)
    for ln in links(net):
        g.add_edges_from(ln.edges())
    needs = needs_of([(net, None)] + list(also))
    src_nodes = {n for el in net.elements.values() if el.kind in kinds.SOURCES for n in el.nodes}
    pos, x0 = {}, 0.0
    comps = sorted(nx.connected_components(g), key=lambda c: min(net.nodes.index(n) for n in c))
    for comp in comps:
        sub = g.subgraph(comp)
        order = sorted(comp, key=net.nodes.index)
        if all(d <= 2 for _, d in sub.degree()) and sub.number_of_edges() == len(comp) - 1:
            ends = [n for n in order if sub.degree(n) <= 1]
            start = next((n for n in ends if n in src_nodes), ends[0])
            chain = [start] + [v for _, v in nx.dfs_edges(sub, start)]
            local, x = {}, 0.0
            for i, n in enumerate(chain):
                if i:
                    x += _gap_need(needs, chain[i - 1], n)
                local[n] = (x, 0.0)
        else:
            try:
                raw = nx.planar_layout(sub) if nx.check_planarity(sub)[0] else None
            except nx.NetworkXException:
                raw = None
            if raw is None:
                raw = nx.spring_layout(sub, seed=1)
            local = _spread(_normalise(raw, sub), sub, needs)
        lo = min(p[0] + _extent(needs, n)[0] for n, p in local.items())
        hi = max(p[0] + _extent(needs, n)[1] for n, p in local.items())
        for n, (x, y) in local.items():
            pos[n] = (x - lo + x0, y)
        x0 += hi - lo + SPACING
    return pos


def _normalise(raw: dict, sub) -> dict:
    """Scale a networkx layout so that the shortest edge is SPACING long."""
    lengths = [math.dist(raw[a], raw[b]) for a, b in sub.edges()] or [1.0]
    s = SPACING / max(min(lengths), 1e-9)
    return {n: (float(p[0]) * s, float(p[1]) * s) for n, p in raw.items()}


def _spread(local: dict, sub, needs) -> dict:
    """Enlarge a general layout until every edge has room for its labels and no two nodes'
    drops (elements hanging to ground, with their labels) reach into each other."""
    f = 1.0
    for a, b in sub.edges():
        L = max(math.dist(local[a], local[b]), 1e-9)
        for pairs, drops, m, boxes in needs:
            ma, mb = (a, b) if m is None else (m.get(a), m.get(b))
            group = pairs.get(frozenset((ma, mb)))
            if group:
                f = max(f, _edge_need(group, ma, mb) / L)
            box = boxes.get(frozenset((ma, mb)))
            if box:       # an upright box wired sideways: room across x (above and below
                #           it when the edge is near upright)
                (xa, ya), (xb, yb) = local[a], local[b]
                lt, rt = (ma, mb) if xa <= xb else (mb, ma)
                wide = box + GAP + (drops[lt][3] if lt in drops else 0.0) \
                    - (drops[rt][2] if rt in drops else 0.0)
                dx, dy = abs(xb - xa), abs(yb - ya)
                f = max(f, wide / dx if dx > 0.3 * L else BOX_TALL / dy)
    nodes = list(local)
    for i, u in enumerate(nodes):
        for v in nodes[i + 1:]:
            (xu, yu), (xv, yv) = local[u], local[v]
            if xu > xv:
                u, v, (xu, yu), (xv, yv) = v, u, (xv, yv), (xu, yu)
            eu, ev = _extent(needs, u), _extent(needs, v)
            if eu == (0.0, 0.0) and ev == (0.0, 0.0):
                continue
            across = eu[1] + GAP - ev[0]           # needed between u (left) and v (right)
            fx = across / (xv - xu) if xv - xu > 1e-9 else math.inf
            fy = DROP_DEPTH / abs(yv - yu) if abs(yv - yu) > 1e-9 else math.inf
            f = max(f, min(fx, fy))
    f = min(f, 20.0)
    return {n: (x * f, y * f) for n, (x, y) in local.items()}
