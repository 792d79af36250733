"""`netsim draw`: a picture of a network, to check a netlist against a textbook figure.

Nodes are dots with their names; every element is an edge with its symbol by kind and its
domain's drawing style (`netsim.report.draw_symbols`) and a label (name and value). Elements
to ground hang below their node, each ending in its own ground symbol, as in a schematic.
Elements in parallel are drawn as separate brackets. A coupler is a two-port box with its
type name and constant, its port a wired to its a-side nodes and port b to its b-side
ones, between its domains' sub-drawings (`draw_link`); a coupling (mutual inductance) a
dashed link between the two coils it couples, with SPICE's dots (`draw_coupling`); a
controlled source a diamond with its gain and control beside it. Node positions come from
`netsim.report.draw_layout`, spaced for the labels; a label that would still cover a symbol,
a wire, a node name or another label moves out of the way (`netsim.report.draw_labels`). A
netlist that says `analog_of:` is drawn beside the network it is the analog of, sharing node
positions through its `map:` when every node is mapped (the mobility analog keeps the
topology). The file is PNG, PDF or SVG by its suffix. matplotlib is imported when drawing.
"""
from __future__ import annotations

import math
import os

from ..model.probes import GROUND
from .draw_labels import (INCH, LABEL_FS, NODE_FS, PAD, SIGN_FS, TITLE_FS, arrange, box_at,
                          coupler_texts, label_of, label_size, text_size, union)
from .draw_layout import GROUND_HALF, STUB, ground_drops, layout, links, parallel_groups
from .draw_symbols import coupler_size, domain_is_mechanical, ground, is_mechanical, symbol

PAR_GAP = 1.2          # distance between parallel elements
DROP_LEN = 2.2         # length of an element that hangs to ground
SYMBOL = 1.4           # length of a symbol along its edge
MAX_WIDTH = 28.0       # inches


def place(ax, el, a, b, mech, label, side=1.0, color="k") -> dict:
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
    boxes = [union([(x, y, x, y) for x, y in pts_all])]
    for u, w, t in texts:
        if w * side > 0:
            w = -w          # a sign beside the symbol goes to the side away from the label
        x, y = tr(u, w)
        ax.text(x, y, t, ha="center", va="center", fontsize=SIGN_FS, color=color)
        tw, th = text_size(t, SIGN_FS)
        boxes.append(box_at(x, y, tw, th, "center", "center"))
    w, h = label_size(label)
    start = (cx - 0.5 * size * dx, cy - 0.5 * size * dy)      # the symbol's p end
    return {"text": label, "centre": (cx, cy), "normal": (side * nx_, side * ny_), "size": (w, h),
            "obstacles": boxes, "name": el.name, "start": start, "axis": (dx, dy)}


def _box_centre(ln, pos, drops) -> tuple:
    """Where a coupler's box goes, and whether it is mirrored (its first node on the
    right): in line midway along its floating port's edge; else between the upper nodes
    of its two ports, in the middle of the room their drops (elements hanging to ground,
    with their labels) leave; beside the one node it has, when it has one."""
    pair = ln.edges()
    if pair:
        (na, nb), = pair
        (xa, ya), (xb, yb) = pos[na], pos[nb]
        flip = xa > xb
        (left, xl), (right, xr) = sorted(((na, xa), (nb, xb)), key=lambda v: v[1])
        lo = xl + (drops[left][3] if left in drops and ln.line is None else 0.0)
        hi = xr + (drops[right][2] if right in drops and ln.line is None else 0.0)
        x = (lo + hi) / 2 if lo < hi else (xl + xr) / 2
        return (x, (ya + yb) / 2), flip
    at = next((pos[t] for t in ln.tops if t != GROUND), None)
    if at is None:
        return (0.0, -DROP_LEN - 2.0), False
    first = ln.tops[0] != GROUND
    shift = coupler_size(ln.el)[0] / 2 + STUB + GROUND_HALF + 1.0
    return (at[0] + shift if first else at[0] - shift, at[1]), not first


def _terminals(ln, box, y, flip) -> list:
    """(point, outward direction, node, port index) of each terminal of a coupler's box
    (x0, y0, x1, y1) whose upper terminals are at height y: port a on one side and b on
    the other; or the floating port in line (its two nodes on the two sides) and the
    other port's two terminals on the box's bottom."""
    x0, y0, x1, _ = box
    y_lo = y0 + 0.3
    if ln.line is None:
        out = []
        for k in range(2):
            xe, d = (x1, 1.0) if (k == 1) != flip else (x0, -1.0)
            out += [((xe, y), (d, 0.0), ln.tops[k], k), ((xe, y_lo), (d, 0.0), ln.bottoms[k], k)]
        return out
    f, o = ln.line, 1 - ln.line
    (fp, fn), (op, on) = ln.ports[f], ln.ports[o]
    sides = ((x1, 1.0), (x0, -1.0)) if flip else ((x0, -1.0), (x1, 1.0))
    out = [((xe, y), (d, 0.0), node, f) for (xe, d), node in zip(sides, (fp, fn))]
    q = (x1 - x0) / 4
    return out + [((x0 + q, y0), (0.0, -1.0), op, o), ((x1 - q, y0), (0.0, -1.0), on, o)]


def _wire(ax, term, ln, pos, fixed) -> None:
    """One terminal's wire: a stub out of the box, then to its node when the layout put
    that node beside the box, to a ground symbol (in its port's domain style), or else to
    the node's name written at the stub's end (a net label)."""
    (x, y), (dx, dy), node, k = term
    sx, sy = x + dx * STUB, y + dy * STUB
    if node == GROUND:
        gy = sy - 0.45 if dy == 0 else sy
        ax.plot([x, sx, sx], [y, sy, gy], color="k", lw=1.2)
        ground(ax, sx, gy, domain_is_mechanical(ln.el.etype.ports[k].domain))
    elif any(node in e for e in ln.edges()):
        ax.plot([x, sx, pos[node][0]], [y, sy, pos[node][1]], color="k", lw=1.2)
    else:
        ax.plot([x, sx], [y, sy], color="k", lw=1.2)
        ha = "center" if dx == 0 else ("left" if dx > 0 else "right")
        va = "top" if dy < 0 else "center"
        ax.text(sx, sy - 0.05 * (dy < 0), node, ha=ha, va=va, fontsize=NODE_FS * 0.85,
                color="darkred", style="italic")
        fixed.append(box_at(sx, sy, *text_size(str(node), NODE_FS * 0.85), ha, va))


def draw_link(ax, ln, pos, drops, fixed) -> dict:
    """Draw a coupler as a two-port box: its type name and constant inside, each port's
    terminals marked with the port's name and wired to its nodes (`_wire`), a port's
    ground a ground symbol in that port's domain style.

    Returns its name label, not yet drawn (as `place` does), with the box as obstacle;
    net labels it writes go into `fixed`.
    """
    from matplotlib.patches import Rectangle

    el = ln.el
    w, h = coupler_size(el)
    (cx, y), flip = _box_centre(ln, pos, drops)
    top = y + 0.3
    box = (cx - w / 2, top - h, cx + w / 2, top)
    ax.add_patch(Rectangle(box[:2], w, h, fill=False, lw=1.4, color="k", gid=f"coupler:{el.name}"))
    t1, t2 = coupler_texts(el)
    mid = (top + box[1]) / 2
    inner = f"coupler_text:{el.name}"     # the texts that belong inside the box
    ax.text(cx, mid + 0.02, t1, ha="center", va="bottom", fontsize=LABEL_FS, color="k", gid=inner)
    ax.text(cx, mid - 0.02, t2, ha="center", va="top", fontsize=LABEL_FS, color="navy", gid=inner)
    named = set()
    for term in _terminals(ln, box, y, flip):
        (x, yt), (dx, dy), _, k = term
        if (k, dx, dy) not in named:       # the port's name once on each side it leaves by
            named.add((k, dx, dy))
            ax.text(x - dx * 0.12, yt - dy * 0.14, el.etype.ports[k].name, ha="center",
                    va="center", fontsize=SIGN_FS * 0.8, gid=inner)
        _wire(ax, term, ln, pos, fixed)
    return {"text": label_of(el), "centre": (cx, top), "normal": (0.0, 1.0),
            "size": label_size(label_of(el)), "obstacles": [box], "name": el.name}


def draw_coupling(ax, el, items) -> dict | None:
    """Draw a coupling (a mutual inductance) as a dashed link between its two elements'
    symbols, with a dot at each one's first node (SPICE's dot convention).

    Returns its label (name and k) at the link's middle, not yet drawn; None when one of
    the elements is not drawn."""
    at = {it["name"]: it for it in items if "start" in it}
    if not all(n in at for n in el.coupled):
        return None
    ends = []
    for n in el.coupled:
        it = at[n]
        (sx, sy), (dx, dy), (wx, wy) = it["start"], it["axis"], it["normal"]
        ax.plot([sx + 0.12 * dx - 0.28 * wx], [sy + 0.12 * dy - 0.28 * wy], "o", color="k", ms=3.5)
        ends.append(it["centre"])
    (ax_, ay), (bx, by) = ends
    L = math.hypot(bx - ax_, by - ay) or 1.0
    ux, uy = (bx - ax_) / L, (by - ay) / L
    cut = min(0.55, L / 3)
    ax.plot([ax_ + cut * ux, bx - cut * ux], [ay + cut * uy, by - cut * uy], color="dimgray",
            lw=1.0, ls=(0, (4, 3)), gid=f"coupling:{el.name}")
    side = 1.0 if ux >= 0 else -1.0
    return {"text": label_of(el), "centre": ((ax_ + bx) / 2, (ay + by) / 2),
            "normal": (-uy * side, ux * side), "size": label_size(label_of(el)), "obstacles": [],
            "name": el.name}


def draw_network(ax, net, pos=None) -> dict:
    """Draw `net` on a matplotlib axes: wires, symbols, ground symbols, node names, labels.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    net : Network
    pos : dict, optional
        Node -> (x, y); default `netsim.report.draw_layout.layout(net)`.

    Returns
    -------
    dict
        The node positions used.
    """
    pos = dict(pos or layout(net))
    pairs, drops = parallel_groups(net), ground_drops(net)
    max_off = max([(len(v) - 1) / 2 * PAR_GAP for v in pairs.values()] + [0.0])
    bus = max_off + 0.9
    items = []
    boxed = {frozenset(e) for ln in links(net) for e in ln.edges()}
    for key, group in pairs.items():
        for i, br in enumerate(group):
            el, a, b = br.el, pos[br.p], pos[br.n]
            off = (i - (len(group) - 1) / 2) * PAR_GAP
            L = math.dist(a, b) or 1.0
            d = ((b[0] - a[0]) / L, (b[1] - a[1]) / L)
            n = (-d[1], d[0])
            if key in boxed:     # a coupler's box on the edge: its parallel elements above it
                up = 1.0 if n[1] > 1e-9 or (abs(n[1]) <= 1e-9 and n[0] > 0) else -1.0
                off = up * ((i + 1) * PAR_GAP + 0.6)
            if off == 0:   # the label above the element, or right of it when it is upright
                side = 1.0 if n[1] > 1e-9 or (abs(n[1]) <= 1e-9 and n[0] > 0) else -1.0
                items.append(place(ax, el, a, b, is_mechanical(el), label_of(el), side=side))
                continue
            c1 = (a[0] + 0.2 * L * d[0] + off * n[0], a[1] + 0.2 * L * d[1] + off * n[1])
            c2 = (b[0] - 0.2 * L * d[0] + off * n[0], b[1] - 0.2 * L * d[1] + off * n[1])
            k1 = (a[0] + 0.2 * L * d[0], a[1] + 0.2 * L * d[1])
            k2 = (b[0] - 0.2 * L * d[0], b[1] - 0.2 * L * d[1])
            ax.plot([a[0], k1[0], c1[0]], [a[1], k1[1], c1[1]], color="k", lw=1.2)
            ax.plot([c2[0], k2[0], b[0]], [c2[1], k2[1], b[1]], color="k", lw=1.2)
            items.append(place(ax, el, c1, c2, is_mechanical(el), label_of(el),
                                side=1.0 if off > 0 else -1.0))
    for node, (group, offs, _, _) in drops.items():
        x, y = pos[node]
        ax.plot([x, x], [y, y - bus], color="k", lw=1.2)
        if len(group) > 1:
            ax.plot([x + offs[0], x + offs[-1]], [y - bus, y - bus], color="k", lw=1.2)
        for br, o in zip(group, offs):
            el, top, bottom = br.el, (x + o, y - bus), (x + o, y - bus - DROP_LEN)
            a, b = (top, bottom) if br.n == GROUND else (bottom, top)
            side = 1.0 if br.n == GROUND else -1.0   # label to the right either way
            items.append(place(ax, el, a, b, is_mechanical(el), label_of(el), side=side))
            ground(ax, x + o, y - bus - DROP_LEN, is_mechanical(el))
    net_labels = []
    for ln in links(net):
        items.append(draw_link(ax, ln, pos, drops, net_labels))
    for el in net.elements.values():
        if el.coupled:
            it = draw_coupling(ax, el, items)
            items += [it] if it else []
    fixed = [b for it in items for b in it["obstacles"]] + net_labels
    for n, (x, y) in pos.items():
        if n in net.node_domain:
            ax.plot([x], [y], "o", color="k", ms=6, zorder=5)
            ax.text(x, y + 0.3, n, ha="center", va="bottom", fontsize=NODE_FS, weight="bold",
                    color="darkred", zorder=6, gid=f"node:{n}")
            fixed.append(box_at(x, y + 0.3, *text_size(str(n), NODE_FS, True), "center", "bottom"))
    wires = [(tuple(p), tuple(q)) for ln in ax.lines
             for p, q in zip(ln.get_xydata()[:-1].tolist(), ln.get_xydata()[1:].tolist())]
    arrange(items, fixed, wires)
    for it in items:
        (lx, ly), ha, va, _ = it["at"]
        ax.text(lx, ly, it["text"], ha=ha, va=va, fontsize=LABEL_FS, color="navy", zorder=7,
                gid=f"label:{it['name']}",
                bbox={"boxstyle": f"round,pad={PAD}", "fc": "white", "ec": "none", "alpha": 0.8})
    ax.relim()
    (x0, y0), (x1, y1) = ax.dataLim.get_points()
    x0, y0, x1, y1 = union([(x0, y0, x1, y1)] + fixed + [it["at"][3] for it in items])
    ax.set_xlim(x0 - 0.4, x1 + 0.4)
    ax.set_ylim(y0 - 0.4, y1 + 0.4)
    ax.set_title(net.title, fontsize=TITLE_FS)
    ax.set_aspect("equal")
    ax.axis("off")
    return pos


def _source_of(net, warn):
    """The network this netlist is the `analog_of`, or None (`warn` told why, if it names one)."""
    from ..model.netlist import load

    ref = net.doc.get("analog_of")
    if not isinstance(ref, str):
        return None
    path = os.path.join(net.base_dir, ref)
    if not os.path.isfile(path):
        if warn is not None:
            warn(f"analog_of {ref!r} not found; drawing {net.name} alone")
        return None
    return load(path)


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


def draw_file(net, png: str, with_source: bool = True, warn=None) -> tuple:
    """Write the picture of `net`, beside its `analog_of` network, as PNG, PDF or SVG.

    The drawing is at INCH inches per unit (less when it would be wider than MAX_WIDTH,
    with every text smaller in proportion): labels were spaced for exactly that.

    Parameters
    ----------
    net : Network
    png : str
        The file to write; its suffix picks the format (another suffix: InputError, raised
        before drawing).
    with_source : bool
        Draw the network `net` is the `analog_of` beside it (when its file is there).
    warn : callable, optional
        Called with a message when `analog_of` names a file that is not there (the
        command line prints it as a warning).

    Returns
    -------
    tuple
        (the path written, the names of the networks drawn, left to right).
    """
    from .plotting import image_format, pyplot, save, wrap

    image_format(png)   # refuse a bad suffix before drawing
    src = _source_of(net, warn) if with_source else None
    nets = [src, net] if src is not None else [net]
    nmap = _node_map(net, src) if src is not None else None
    if nmap:
        p_src = layout(src, also=[(net, {v: k for k, v in nmap.items()})])
        positions = [p_src, {k: p_src[v] for k, v in nmap.items()}]
    else:
        positions = [layout(n) for n in nets]
    plt = pyplot()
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
