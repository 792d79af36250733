"""`netsim draw`: a picture of a network, to check a netlist against a textbook figure.

Nodes are dots with their names; every element is an edge with its symbol by kind and a
label (name and value): a box (mass) or plates (capacitor) for A-kind, a zigzag (spring) or
a coil (inductor) for T-kind, a dashpot (damper) or a zigzag (resistor) for D-kind, circles
for sources (+/- for across sources, an arrow for through sources). Elements to ground hang
below their node, each ending in its own ground symbol, as in a schematic. Elements in
parallel are drawn as separate brackets. Node positions come from networkx: a chain of
nodes is drawn as a straight line (from the end nearest a source), a planar network with
`planar_layout`, anything else with a seeded `spring_layout`. A netlist that says
`analog_of:` is drawn beside the network it is the analog of, sharing node positions
through its `map:` when every node is mapped (the mobility analog keeps the topology).
Nodes are spaced for the labels, measured with matplotlib's font metrics: elements that
hang from one node are set apart by the widths of their labels, and a label that would
still cover a symbol, a wire, a node name or another label moves out of the way. The file
is PNG, PDF or SVG by its suffix. matplotlib is imported only here.
"""
from __future__ import annotations

import functools
import math
import os

from ..model.probes import GROUND

SPACING = 4.0          # shortest distance between neighbouring nodes
PAR_GAP = 1.2          # distance between parallel elements
DROP_MIN = 1.6         # shortest distance between elements that hang from one node to ground
DROP_LEN = 2.2         # length of an element that hangs to ground
DROP_DEPTH = 4.6       # from a node to below the ground symbols of its drops
SYMBOL = 1.4           # length of a symbol along its edge
LABEL_OFF = 0.42       # distance of an element's label from its axis
GAP = 0.3              # clear space kept beside a label
STEP = 0.15            # how far a label moves at a time to get out of another's way
INCH = 0.5             # inches per unit of the drawing (less in a drawing wider than MAX_WIDTH)
MAX_WIDTH = 28.0       # inches
LABEL_FS, NODE_FS, SIGN_FS, TITLE_FS = 7.5, 9.0, 8.0, 10.0   # font sizes (points) at INCH
PAD = 0.15             # padding of a label's white box, in font sizes


def _is_mech(net, el) -> bool:
    """Mechanical drawing style for a domain whose across variable is a velocity."""
    from ..model.library import domains

    return domains()[el.domain].across.get("quantity") == "velocity"


# ------------------------------------------------------------------ sizes of texts and symbols


@functools.lru_cache(maxsize=None)
def _text_to_path():
    from matplotlib.textpath import TextToPath

    return TextToPath()


@functools.lru_cache(maxsize=8192)
def _text_size(text: str, fontsize: float, bold: bool = False, pad: float = 0.0) -> tuple:
    """Width and height of one line of text in drawing units (fonts at INCH inches per
    unit), with `pad` font sizes around it; unhinted metrics, a little above Agg's."""
    from matplotlib.font_manager import FontProperties

    prop = FontProperties(size=fontsize, weight="bold" if bold else "normal")
    w, _, _ = _text_to_path().get_text_width_height_descent(text, prop, ismath=False)
    u = 1.0 / (72.0 * INCH)
    return (w + 2 * pad * fontsize) * u, (1.25 + 2 * pad) * fontsize * u


def _label_size(text: str) -> tuple:
    return _text_size(text, LABEL_FS, pad=PAD)


def _box_at(x, y, w, h, ha, va) -> tuple:
    """(x0, y0, x1, y1) of a w x h box anchored at (x, y) as matplotlib aligns text."""
    x0 = x - w / 2 if ha == "center" else (x if ha == "left" else x - w)
    y0 = y - h / 2 if va == "center" else (y if va == "bottom" else y - h)
    return (x0, y0, x0 + w, y0 + h)


def _hit(p, q) -> bool:
    return p[0] < q[2] and q[0] < p[2] and p[1] < q[3] and q[1] < p[3]


def _union(boxes) -> tuple:
    boxes = list(boxes)
    return (min(b[0] for b in boxes), min(b[1] for b in boxes),
            max(b[2] for b in boxes), max(b[3] for b in boxes))


def _sym_half(el, mech) -> float:
    """How far the symbol of `el` reaches across its axis."""
    lines, circles, _ = symbol(el, mech)
    return max([abs(w) for line in lines for _, w in line] + [abs(w) + r for _, w, r in circles])


def _sign_reach(el, mech) -> float:
    """How far the signs beside a symbol (the x of a displacement source) reach across its axis."""
    _, _, texts = symbol(el, mech)
    return max([abs(w) + max(_text_size(t, SIGN_FS)) / 2 for _, w, t in texts if w] + [0.0])


# ------------------------------------------------------------------ layout


def _pairs(net) -> dict:
    """Elements between two nodes, grouped by their pair of nodes."""
    out = {}
    for el in net.elements.values():
        a, b = el.nodes
        if GROUND not in (a, b):
            out.setdefault(frozenset((a, b)), []).append(el)
    return out


def _drops(net) -> dict:
    """node -> (the elements that hang from it to ground, their x offsets under the node,
    the left and the right end of the group with its labels, relative to the node)."""
    groups = {}
    for el in net.elements.values():
        a, b = el.nodes
        if GROUND in (a, b) and a != b:
            groups.setdefault(b if a == GROUND else a, []).append(el)
    out = {}
    for node, group in groups.items():
        lefts, rights = [], []
        for el in group:      # the label to the right of each symbol, signs to its left
            mech = _is_mech(net, el)
            half = _sym_half(el, mech)
            lefts.append(max(half, _sign_reach(el, mech)))
            rights.append(max(half, LABEL_OFF + _label_size(label_of(el))[0]))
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
    names = max(_text_size(str(a), NODE_FS, True)[0], _text_size(str(b), NODE_FS, True)[0])
    need = SPACING
    for i, el in enumerate(group):
        w = _label_size(label_of(el))[0]
        if len(group) > 1:
            need = max(need, (w + 2 * GAP) / 0.6)
        if i - (len(group) - 1) / 2 == 0:
            need = max(need, w + names + 2 * GAP)
    return need


def _needs(nets):
    """Pair groups and drops of each (net, node map) in `nets`, for the spacing functions."""
    return [(_pairs(n), _drops(n), m) for n, m in nets]


def _gap_need(needs, a, b) -> float:
    """Distance that node b must keep to the right of node a in a chain, in every network
    of `needs` (the network laid out, and its analogs through their node maps)."""
    need = SPACING
    for pairs, drops, m in needs:
        ma, mb = (a, b) if m is None else (m.get(a), m.get(b))
        group = pairs.get(frozenset((ma, mb)))
        if group:
            need = max(need, _edge_need(group, ma, mb))
        right = drops[ma][3] if ma in drops else 0.0
        left = -drops[mb][2] if mb in drops else 0.0
        if ma in drops or mb in drops:
            need = max(need, right + GAP + left)
    return need


def _extent(needs, n) -> tuple:
    """Left and right reach of node n's drops (with labels), over every network of `needs`."""
    lo, hi = 0.0, 0.0
    for _, drops, m in needs:
        k = n if m is None else m.get(n)
        if k in drops:
            lo, hi = min(lo, drops[k][2]), max(hi, drops[k][3])
    return lo, hi


def layout(net, also=()) -> dict:
    """Positions (x, y) of the non-ground nodes: chains on a line, else planar or spring
    layout; spread so that labels and the elements that hang from nodes keep apart.

    `also`: (network, {node of net: node of network}) of analogs drawn at the same positions,
    whose labels need room too.
    """
    import networkx as nx

    g = nx.Graph()
    g.add_nodes_from(net.nodes)
    for el in net.elements.values():
        a, b = el.nodes
        if GROUND not in (a, b):
            g.add_edge(a, b)
    needs = _needs([(net, None)] + list(also))
    src_nodes = {n for el in net.elements.values() if "source" in el.kind for n in el.nodes}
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
        for pairs, _, m in needs:
            ma, mb = (a, b) if m is None else (m.get(a), m.get(b))
            group = pairs.get(frozenset((ma, mb)))
            if group:
                f = max(f, _edge_need(group, ma, mb) / L)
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


# ------------------------------------------------------------------ symbols (local coordinates)
# A symbol is a list of polylines in (u, w): u along the edge in [-0.5, 0.5] (times SYMBOL),
# w across it in absolute units; plus circles (u, w, r) and texts (u, w, text).


def _zigzag(n=6, amp=0.18):
    """A zigzag (spring; resistor with more, smaller teeth)."""
    pts = [(-0.5, 0.0), (-0.32, 0.0)]
    for i in range(n):
        pts.append((-0.32 + (i + 0.5) * 0.64 / n, amp if i % 2 == 0 else -amp))
    return [pts + [(0.32, 0.0), (0.5, 0.0)]], [], []


def _coil(n=4, r=0.16):
    """An inductor's coil: `n` half-turns."""
    pts = [(-0.5, 0.0), (-0.32, 0.0)]
    w = 0.64 / n
    for i in range(n):
        c = -0.32 + (i + 0.5) * w
        pts += [(c - w / 2 * math.cos(t), r * math.sin(t) * 1.0)
                for t in [k * math.pi / 12 for k in range(13)]]
    return [pts + [(0.5, 0.0)]], [], []


def _plates():
    """A capacitor's two plates."""
    return [[(-0.5, 0.0), (-0.05, 0.0)], [(-0.05, -0.28), (-0.05, 0.28)],
            [(0.05, -0.28), (0.05, 0.28)], [(0.05, 0.0), (0.5, 0.0)]], [], []


def _box():
    """A mass as a box."""
    box = [(-0.3, -0.3), (0.3, -0.3), (0.3, 0.3), (-0.3, 0.3), (-0.3, -0.3)]
    return [[(-0.5, 0.0), (-0.3, 0.0)], box, [(0.3, 0.0), (0.5, 0.0)]], [], []


def _dashpot():
    """A damper as a dashpot: a piston in a cup."""
    cup = [(-0.25, 0.22), (0.15, 0.22), (0.15, -0.22), (-0.25, -0.22)]
    return [[(-0.5, 0.0), (-0.08, 0.0)], [(-0.08, -0.15), (-0.08, 0.15)], cup,
            [(0.15, 0.0), (0.5, 0.0)]], [], []


def _across_source(letter=""):
    """A circle with + and − (and a letter, e.g. x for a displacement source)."""
    texts = [(-0.12, 0.0, "+"), (0.12, 0.0, "\u2212")]
    if letter:
        texts.append((0.0, -0.42, letter))
    return [[(-0.5, 0.0), (-0.25, 0.0)], [(0.25, 0.0), (0.5, 0.0)]], [(0.0, 0.0, 0.25)], texts


def _through_source():
    """A circle with an arrow in the direction of the through variable (p -> n)."""
    arrow = [[(-0.14, 0.0), (0.14, 0.0)], [(0.06, 0.08), (0.14, 0.0), (0.06, -0.08)]]
    return [[(-0.5, 0.0), (-0.25, 0.0)], [(0.25, 0.0), (0.5, 0.0)]] + arrow, [(0.0, 0.0, 0.25)], []


def symbol(el, mech: bool):
    """The symbol of an element by kind (and drawing style): (polylines, circles, texts)."""
    k = el.kind
    if k == "A":
        return _box() if mech else _plates()
    if k == "T":
        return _zigzag() if mech else _coil()
    if k == "D":
        return _dashpot() if mech else _zigzag(n=8, amp=0.14)
    if k == "across_source":
        return _across_source("x" if el.etype.derivative else "")
    return _through_source()


# ------------------------------------------------------------------ drawing


def _place(ax, el, a, b, mech, label, side=1.0, color="k") -> dict:
    """Draw element `el` with its symbol centred on the segment a -> b (symbol oriented p -> n).

    Returns its label, not yet drawn: where it goes (centre, direction `normal` of its
    side, box size) and the boxes of the symbol and its signs, which labels keep clear of.
    """
    (x1, y1), (x2, y2) = a, b
    L = math.hypot(x2 - x1, y2 - y1) or 1.0
    dx, dy = (x2 - x1) / L, (y2 - y1) / L
    nx_, ny_ = -dy, dx
    cx, cy = (x1 + x2) / 2, (y1 + y2) / 2
    size = min(SYMBOL, L)

    def tr(u, w):
        """Local symbol coordinates to data coordinates."""
        return cx + u * size * dx + w * nx_, cy + u * size * dy + w * ny_

    lines, circles, texts = symbol(el, mech)
    ax.plot([x1, cx - 0.5 * size * dx], [y1, cy - 0.5 * size * dy], color=color, lw=1.2)
    ax.plot([cx + 0.5 * size * dx, x2], [cy + 0.5 * size * dy, y2], color=color, lw=1.2)
    pts_all = []
    for line in lines:
        pts = [tr(u, w) for u, w in line]
        pts_all += pts
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color=color, lw=1.4,
                solid_joinstyle="miter", gid=f"symbol:{el.name}")
    from matplotlib.patches import Circle

    for u, w, r in circles:
        c = tr(u, w)
        pts_all += [(c[0] - r, c[1] - r), (c[0] + r, c[1] + r)]
        ax.add_patch(Circle(c, r, fill=False, lw=1.4, color=color, gid=f"symbol:{el.name}"))
    boxes = [_union([(x, y, x, y) for x, y in pts_all])]
    for u, w, t in texts:
        if w * side > 0:
            w = -w          # a sign beside the symbol goes to the side away from the label
        x, y = tr(u, w)
        ax.text(x, y, t, ha="center", va="center", fontsize=SIGN_FS, color=color)
        tw, th = _text_size(t, SIGN_FS)
        boxes.append(_box_at(x, y, tw, th, "center", "center"))
    w, h = _label_size(label)
    return {"text": label, "centre": (cx, cy), "normal": (side * nx_, side * ny_), "size": (w, h),
            "obstacles": boxes, "name": el.name}


def _label_box(item, sign: float, extra: float) -> tuple:
    """Anchor, alignment and box of a label on side `sign` of its element, `extra` further out."""
    (cx, cy), (wx, wy) = item["centre"], item["normal"]
    wx, wy = sign * wx, sign * wy
    d = LABEL_OFF + extra
    lx, ly = cx + d * wx, cy + d * wy
    if abs(wx) > abs(wy):
        ha, va = ("left" if wx > 0 else "right"), "center"
    else:
        ha, va = "center", ("bottom" if wy > 0 else "top")
    return (lx, ly), ha, va, _box_at(lx, ly, *item["size"], ha, va)


def _crosses(seg, box) -> bool:
    """Does the segment ((x0, y0), (x1, y1)) pass through the box (Liang-Barsky clipping)?"""
    (x0, y0), (x1, y1) = seg
    dx, dy = x1 - x0, y1 - y0
    lo, hi = 0.0, 1.0
    for p, q in ((-dx, x0 - box[0]), (dx, box[2] - x0), (-dy, y0 - box[1]), (dy, box[3] - y0)):
        if p == 0:
            if q <= 0:
                return False
        else:
            t = q / p
            if p < 0:
                lo = max(lo, t)
            else:
                hi = min(hi, t)
            if lo >= hi:
                return False
    return True


class _Grid:
    """Boxes and segments in cells of a uniform grid, to find those near a box quickly."""

    CELL = 2.0

    def __init__(self):
        self.cells = {}

    def _keys(self, box):
        c = self.CELL
        for i in range(math.floor(box[0] / c), math.floor(box[2] / c) + 1):
            for j in range(math.floor(box[1] / c), math.floor(box[3] / c) + 1):
                yield i, j

    def add(self, box, thing):
        for k in self._keys(box):
            self.cells.setdefault(k, []).append(thing)

    def near(self, box):
        seen = set()
        for k in self._keys(box):
            for thing in self.cells.get(k, ()):
                if id(thing) not in seen:
                    seen.add(id(thing))
                    yield thing


def _free(box, grid) -> bool:
    for kind, thing in grid.near(box):
        if (_hit(box, thing) if kind == "box" else _crosses(thing, box)):
            return False
    return True


def _arrange(items, fixed, wires=()) -> None:
    """Put each label where it overlaps no symbol, sign, node name, wire or label already
    put: beside its element, else on its other side, else moved out step by step (else
    where it was)."""
    grid = _Grid()
    for b in fixed:
        grid.add(b, ("box", b))
    for (x0, y0), (x1, y1) in wires:
        seg = ((x0, y0), (x1, y1))
        grid.add((min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1)), ("seg", seg))
    for it in items:
        tries = [(sign, k * STEP) for k in range(25) for sign in (1.0, -1.0)]
        choice = None
        for sign, extra in tries:
            anchor, ha, va, box = _label_box(it, sign, extra)
            if _free(box, grid):
                choice = anchor, ha, va, box
                break
        it["at"] = choice or _label_box(it, 1.0, 0.0)
        box = it["at"][3]
        grid.add(box, ("box", box))


def draw_network(ax, net, pos=None) -> dict:
    """Draw `net` on a matplotlib axes; returns the node positions used."""
    pos = dict(pos or layout(net))
    pairs, drops = _pairs(net), _drops(net)
    max_off = max([(len(v) - 1) / 2 * PAR_GAP for v in pairs.values()] + [0.0])
    bus = max_off + 0.9
    items = []
    for key, group in pairs.items():
        for i, el in enumerate(group):
            a, b = pos[el.nodes[0]], pos[el.nodes[1]]
            off = (i - (len(group) - 1) / 2) * PAR_GAP
            L = math.dist(a, b) or 1.0
            d = ((b[0] - a[0]) / L, (b[1] - a[1]) / L)
            n = (-d[1], d[0])
            if off == 0:   # the label above the element, or right of it when it is upright
                side = 1.0 if n[1] > 1e-9 or (abs(n[1]) <= 1e-9 and n[0] > 0) else -1.0
                items.append(_place(ax, el, a, b, _is_mech(net, el), label_of(el), side=side))
                continue
            c1 = (a[0] + 0.2 * L * d[0] + off * n[0], a[1] + 0.2 * L * d[1] + off * n[1])
            c2 = (b[0] - 0.2 * L * d[0] + off * n[0], b[1] - 0.2 * L * d[1] + off * n[1])
            k1 = (a[0] + 0.2 * L * d[0], a[1] + 0.2 * L * d[1])
            k2 = (b[0] - 0.2 * L * d[0], b[1] - 0.2 * L * d[1])
            ax.plot([a[0], k1[0], c1[0]], [a[1], k1[1], c1[1]], color="k", lw=1.2)
            ax.plot([c2[0], k2[0], b[0]], [c2[1], k2[1], b[1]], color="k", lw=1.2)
            items.append(_place(ax, el, c1, c2, _is_mech(net, el), label_of(el),
                                side=1.0 if off > 0 else -1.0))
    for node, (group, offs, _, _) in drops.items():
        x, y = pos[node]
        ax.plot([x, x], [y, y - bus], color="k", lw=1.2)
        if len(group) > 1:
            ax.plot([x + offs[0], x + offs[-1]], [y - bus, y - bus], color="k", lw=1.2)
        for el, o in zip(group, offs):
            top, bottom = (x + o, y - bus), (x + o, y - bus - DROP_LEN)
            a, b = (top, bottom) if el.nodes[1] == GROUND else (bottom, top)
            side = 1.0 if el.nodes[1] == GROUND else -1.0   # label to the right either way
            items.append(_place(ax, el, a, b, _is_mech(net, el), label_of(el), side=side))
            _ground(ax, x + o, y - bus - DROP_LEN, _is_mech(net, el))
    fixed = [b for it in items for b in it["obstacles"]]
    for n, (x, y) in pos.items():
        if n in net.node_domain:
            ax.plot([x], [y], "o", color="k", ms=6, zorder=5)
            ax.text(x, y + 0.3, n, ha="center", va="bottom", fontsize=NODE_FS, weight="bold",
                    color="darkred", zorder=6, gid=f"node:{n}")
            fixed.append(_box_at(x, y + 0.3, *_text_size(str(n), NODE_FS, True), "center", "bottom"))
    wires = [(tuple(p), tuple(q)) for ln in ax.lines
             for p, q in zip(ln.get_xydata()[:-1].tolist(), ln.get_xydata()[1:].tolist())]
    _arrange(items, fixed, wires)
    for it in items:
        (lx, ly), ha, va, _ = it["at"]
        ax.text(lx, ly, it["text"], ha=ha, va=va, fontsize=LABEL_FS, color="navy", zorder=7,
                gid=f"label:{it['name']}",
                bbox={"boxstyle": f"round,pad={PAD}", "fc": "white", "ec": "none", "alpha": 0.8})
    ax.relim()
    (x0, y0), (x1, y1) = ax.dataLim.get_points()
    x0, y0, x1, y1 = _union([(x0, y0, x1, y1)] + fixed + [it["at"][3] for it in items])
    ax.set_xlim(x0 - 0.4, x1 + 0.4)
    ax.set_ylim(y0 - 0.4, y1 + 0.4)
    ax.set_title(net.title, fontsize=TITLE_FS)
    ax.set_aspect("equal")
    ax.axis("off")
    return pos


def _ground(ax, x, y, mech):
    """A ground symbol whose top is at (x, y): hatched for mechanics, three bars for circuits."""
    if mech:
        ax.plot([x - 0.35, x + 0.35], [y, y], color="k", lw=1.6)
        for i in range(5):
            xx = x - 0.3 + i * 0.15
            ax.plot([xx, xx - 0.12], [y, y - 0.14], color="k", lw=0.9)
    else:
        for i, w in enumerate((0.35, 0.22, 0.09)):
            ax.plot([x - w, x + w], [y - i * 0.1, y - i * 0.1], color="k", lw=1.4)


def label_of(el) -> str:
    """Name and value of an element, e.g. ``K1  400 N/m``."""
    from .check import fmt

    if el.etype.param:
        return f"{el.name}  {fmt(el.value, el.etype.unit)}"
    raw = el.raw.get("waveform") if hasattr(el.raw, "get") else None
    shape = raw.get("shape", "") if isinstance(raw, dict) else "constant"
    return f"{el.name}  {shape}"


def _source_of(net):
    """The network this netlist is the `analog_of`, or None."""
    import netsim

    ref = net.doc.get("analog_of")
    if not isinstance(ref, str):
        return None
    path = os.path.join(net.base_dir, ref)
    if not os.path.isfile(path):
        import sys

        print(f"netsim: warning: analog_of {ref!r} not found; drawing {net.name} alone",
              file=sys.stderr)
        return None
    return netsim.load(path)


def _node_map(net, src) -> dict | None:
    """{node of net: node of src} through net's `map:`, if it maps every node of net."""
    raw = net.doc.get("map") or {}
    if not isinstance(raw, dict):
        return None
    out = {}
    for k, v in raw.items():
        k, v = str(k), str(v)
        if k in net.node_domain and v in src.node_domain:
            out[k] = v
    return out if set(out) == set(net.nodes) else None


def draw_file(net, png: str, with_source: bool = True) -> tuple:
    """Write the picture of `net` (beside its `analog_of` network) as PNG, PDF or SVG by the
    suffix of `png`; returns (path, names drawn).

    The drawing is at INCH inches per unit (less when it would be wider than MAX_WIDTH,
    with every text smaller in proportion): labels were spaced for exactly that.
    """
    from .plotting import _pyplot, image_format, save, wrap

    image_format(png)   # refuse a bad suffix before drawing
    src = _source_of(net) if with_source else None
    nets = [src, net] if src is not None else [net]
    nmap = _node_map(net, src) if src is not None else None
    if nmap:
        p_src = layout(src, also=[(net, {v: k for k, v in nmap.items()})])
        positions = [p_src, {k: p_src[v] for k, v in nmap.items()}]
    else:
        positions = [layout(n) for n in nets]
    plt = _pyplot()
    fig = plt.figure()
    axes = [fig.add_axes((0.0, 0.0, 1.0, 1.0)) for _ in nets]
    for ax, n, pos in zip(axes, nets, positions):
        draw_network(ax, n, pos)
    margin, between = 0.2, 0.5                               # inches
    spans = [(ax.get_xlim(), ax.get_ylim()) for ax in axes]
    widths = [x1 - x0 for (x0, x1), _ in spans]
    heights = [y1 - y0 for _, (y0, y1) in spans]
    s = min(INCH, (MAX_WIDTH - 2 * margin - between * (len(nets) - 1)) / sum(widths))
    zoom = s / INCH
    if zoom < 1.0:
        for ax in axes:
            for t in ax.texts:
                t.set_fontsize(t.get_fontsize() * zoom)
    panel = [max(w * s, 3.0) for w in widths]
    titles = [wrap(n.title, TITLE_FS, p) for n, p in zip(nets, panel)]
    title_h = max(t.count("\n") + 1 for t in titles) * TITLE_FS * 1.3 / 72 + 0.15
    sup_h = 0.45 if src is not None else 0.0
    body = max(heights) * s
    W = sum(panel) + 2 * margin + between * (len(nets) - 1)
    H = body + title_h + sup_h + 2 * margin
    fig.set_size_inches(W, H)
    x = margin
    for ax, ((x0, x1), (y0, y1)), p, t in zip(axes, spans, panel, titles):
        wide = (p / s - (x1 - x0)) / 2                       # a panel widened for its title
        ax.set_xlim(x0 - wide, x1 + wide)
        h = (y1 - y0) * s
        ax.set_position((x / W, (margin + body - h) / H, p / W, h / H))
        ax.set_title(t, fontsize=TITLE_FS)
        x += p + between
    if src is not None:
        fig.suptitle(wrap(f"{net.name} is the analog of {src.name}", 11, W - 2 * margin),
                     fontsize=11, y=1 - margin / H, va="top")
    save(fig, png, dpi=120)
    return png, [n.name for n in nets]
