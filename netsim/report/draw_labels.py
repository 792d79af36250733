"""The texts of a network drawing: their sizes, their boxes, and where each element's label goes.

Sizes are measured with matplotlib's font metrics (imported when a size is asked for), in
units of the drawing at `INCH` inches per unit, so that `netsim.report.draw_layout` can space
nodes for the labels and `arrange` can move a label that would cover a symbol, a wire, a node
name or another label out of the way.
"""
from __future__ import annotations

import functools
import math

from .si import fmt

LABEL_OFF = 0.42       # distance of an element's label from its axis
GAP = 0.3              # clear space kept beside a label
STEP = 0.15            # how far a label moves at a time to get out of another's way
INCH = 0.5             # inches per unit of the drawing (less in a drawing wider than MAX_WIDTH)
LABEL_FS, NODE_FS, SIGN_FS, TITLE_FS = 7.5, 9.0, 8.0, 10.0   # font sizes (points) at INCH
PAD = 0.15             # padding of a label's white box, in font sizes


# ------------------------------------------------------------------ sizes and boxes


@functools.lru_cache(maxsize=None)
def _text_to_path():
    from matplotlib.textpath import TextToPath

    return TextToPath()


@functools.lru_cache(maxsize=8192)
def text_size(text: str, fontsize: float, bold: bool = False, pad: float = 0.0) -> tuple:
    """Width and height of one line of text in drawing units (fonts at INCH inches per
    unit), with `pad` font sizes around it; unhinted metrics, a little above Agg's."""
    from matplotlib.font_manager import FontProperties

    prop = FontProperties(size=fontsize, weight="bold" if bold else "normal")
    w, _, _ = _text_to_path().get_text_width_height_descent(text, prop, ismath=False)
    u = 1.0 / (72.0 * INCH)
    return (w + 2 * pad * fontsize) * u, (1.25 + 2 * pad) * fontsize * u


def label_size(text: str) -> tuple:
    """Width and height of an element's label with its white box."""
    return text_size(text, LABEL_FS, pad=PAD)


def box_at(x, y, w, h, ha, va) -> tuple:
    """(x0, y0, x1, y1) of a w x h box anchored at (x, y) as matplotlib aligns text."""
    x0 = x - w / 2 if ha == "center" else (x if ha == "left" else x - w)
    y0 = y - h / 2 if va == "center" else (y if va == "bottom" else y - h)
    return (x0, y0, x0 + w, y0 + h)


def union(boxes) -> tuple:
    """The smallest box holding every box of `boxes`."""
    boxes = list(boxes)
    return (min(b[0] for b in boxes), min(b[1] for b in boxes),
            max(b[2] for b in boxes), max(b[3] for b in boxes))


def _hit(p, q) -> bool:
    return p[0] < q[2] and q[0] < p[2] and p[1] < q[3] and q[1] < p[3]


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


# ------------------------------------------------------------------ what a label says


def label_of(el) -> str:
    """Name and value of an element, e.g. ``K1  400 N/m``; a controlled source's gain and
    control (``F  2000 N*s/m × v(body)``); a coupler's name alone (its box says the rest)."""
    from ..model.kinds import KINDS

    if getattr(el, "control", None) is not None:
        from .check_text import gain_text

        return f"{el.name}  {gain_text(el)} \u00d7 {el.control.ref.text}"
    if KINDS[el.kind].coupler:
        return el.name
    nonlinear = _nonlinear_label(el)
    if nonlinear is not None:
        return nonlinear
    if getattr(el, "coupled", ()):
        return f"{el.name}  k = {el.value:.4g}"
    if el.etype.param:
        return f"{el.name}  {fmt(el.value, el.etype.unit)}"
    raw = el.raw.get("waveform") if hasattr(el.raw, "get") else None
    shape = raw.get("shape", "") if isinstance(raw, dict) else "constant"
    return f"{el.name}  {shape}"


def _nonlinear_label(el) -> str | None:
    """The label of a law element (its law: ``K1  force = k1*x + k3*x^3``; a linear law its
    value) or a switched one (its values: ``S1  k 1e5 N/m, upper 5 mm``); None otherwise."""
    from . import check_nonlinear as nl

    if not hasattr(el, "raw"):
        return None
    if nl.is_switched(el):
        return f"{el.name}  {nl.switched_text(el)}"
    if not nl.is_law(el):
        return None
    if el.law is None and el.value is not None:
        return f"{el.name}  {fmt(el.value, el.etype.unit)}"
    if not el.etype.law:                # a word model's law (a Shockley diode)
        return f"{el.name}  {nl.law_text(el)}"
    return f"{el.name}  {el.etype.law} = {nl.law_of(el)}"


def coupler_texts(el) -> tuple:
    """The two lines inside a coupler's box: its type name and its constant
    (``dc_motor``, ``K = 0.05 V*s/rad``)."""
    return el.etype.name, f"{el.etype.param} = {fmt(el.value, el.etype.unit)}"


# ------------------------------------------------------------------ where labels go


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
    return (lx, ly), ha, va, box_at(lx, ly, *item["size"], ha, va)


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


def arrange(items, fixed, wires=()) -> None:
    """Put each label where it overlaps no symbol, sign, node name, wire or label already
    put: beside its element, else on its other side, else moved out step by step (else
    where it was).

    Parameters
    ----------
    items : list of dict
        The labels as `netsim.report.draw.place` returns them; each gets ``"at"``: its
        anchor, horizontal and vertical alignment and box.
    fixed : list of tuple
        Boxes (x0, y0, x1, y1) no label may cover.
    wires : iterable of ((x0, y0), (x1, y1))
        Segments no label may cross.
    """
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
