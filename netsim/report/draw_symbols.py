"""The symbols of a network drawing, chosen by an element's kind and its domain's drawing style.

A domain is drawn in one of two styles (`STYLES`): ``mechanical`` (a box for an across store,
a zigzag for a through store, a dashpot for a dissipator, hatched ground) or ``circuit``
(plates, a coil, a zigzag with more, smaller teeth, three bars). The style is data of the
domain (its file's ``drawing:`` key in components/); a domain file without one is drawn
mechanically when its across variable is a velocity. The two source kinds look alike in both
styles: a circle with + and − (and an x when the source is driven by a derivative of its
waveform, a displacement source) or with an arrow (p -> n). The switched kinds (B2) have one
symbol each, in both styles: a stop a plate, a gap and a bump; a friction a block on a
hatched surface; a diode the triangle and bar; a switch the lever. A law element (B1) is its
linear element's symbol with an arrow through it, as a variable element is marked (a
Shockley diode, a law of a diode type, keeps the diode). A kind without a symbol of its
own is a plain rectangle on each of its ports. A controlled source is a diamond (the
dependent-source symbol) with + and − or an arrow; a coupler is a box of its own
(`coupler_size`, drawn by `netsim.report.draw`).

A symbol is a list of polylines in (u, w): u along the edge in [-0.5, 0.5] (times the
symbol's length), w across it in absolute units; plus circles (u, w, r) and texts (u, w, text).
Only coordinates are made here; `netsim.report.draw` puts them on an axes.
"""
from __future__ import annotations

import math

from ..model import kinds
from .draw_labels import SIGN_FS, text_size

STYLES = ("mechanical", "circuit")


def is_mechanical(el) -> bool:
    """Is `el` drawn in the mechanical style? Its domain's ``drawing:`` says; else a domain
    whose across variable is a velocity is."""
    return domain_is_mechanical(el.domain)


def domain_is_mechanical(domain: str) -> bool:
    """Is a domain drawn in the mechanical style (`is_mechanical`; a coupler's ground on
    each port is drawn in that port's domain's style)?"""
    from ..model.library import domains

    dom = domains()[domain]
    style = getattr(dom, "drawing", None)   # the library's key, when the domain file has one
    if style in STYLES:
        return style == "mechanical"
    return dom.across.get("quantity") == "velocity"


# ------------------------------------------------------------------ shapes


def _zigzag(n=6, amp=0.18):
    """A zigzag (a mechanical through store; a circuit's dissipator with more, smaller teeth)."""
    pts = [(-0.5, 0.0), (-0.32, 0.0)]
    for i in range(n):
        pts.append((-0.32 + (i + 0.5) * 0.64 / n, amp if i % 2 == 0 else -amp))
    return [pts + [(0.32, 0.0), (0.5, 0.0)]], [], []


def _coil(n=4, r=0.16):
    """A coil of `n` half-turns (a circuit's through store)."""
    pts = [(-0.5, 0.0), (-0.32, 0.0)]
    w = 0.64 / n
    for i in range(n):
        c = -0.32 + (i + 0.5) * w
        pts += [(c - w / 2 * math.cos(t), r * math.sin(t) * 1.0)
                for t in [k * math.pi / 12 for k in range(13)]]
    return [pts + [(0.5, 0.0)]], [], []


def _plates():
    """Two plates (a circuit's across store)."""
    return [[(-0.5, 0.0), (-0.05, 0.0)], [(-0.05, -0.28), (-0.05, 0.28)],
            [(0.05, -0.28), (0.05, 0.28)], [(0.05, 0.0), (0.5, 0.0)]], [], []


def _box():
    """A box (a mechanical across store)."""
    box = [(-0.3, -0.3), (0.3, -0.3), (0.3, 0.3), (-0.3, 0.3), (-0.3, -0.3)]
    return [[(-0.5, 0.0), (-0.3, 0.0)], box, [(0.3, 0.0), (0.5, 0.0)]], [], []


def _dashpot():
    """A dashpot, a piston in a cup (a mechanical dissipator)."""
    cup = [(-0.25, 0.22), (0.15, 0.22), (0.15, -0.22), (-0.25, -0.22)]
    return [[(-0.5, 0.0), (-0.08, 0.0)], [(-0.08, -0.15), (-0.08, 0.15)], cup,
            [(0.15, 0.0), (0.5, 0.0)]], [], []


def _across_source(letter=""):
    """A circle with + and − (and a letter, e.g. x for a source driven by a derivative)."""
    texts = [(-0.12, 0.0, "+"), (0.12, 0.0, "\u2212")]
    if letter:
        texts.append((0.0, -0.42, letter))
    return [[(-0.5, 0.0), (-0.25, 0.0)], [(0.25, 0.0), (0.5, 0.0)]], [(0.0, 0.0, 0.25)], texts


def _through_source():
    """A circle with an arrow in the direction of the through variable (p -> n)."""
    arrow = [[(-0.14, 0.0), (0.14, 0.0)], [(0.06, 0.08), (0.14, 0.0), (0.06, -0.08)]]
    return [[(-0.5, 0.0), (-0.25, 0.0)], [(0.25, 0.0), (0.5, 0.0)]] + arrow, [(0.0, 0.0, 0.25)], []


def _diamond(across: bool):
    """A diamond, the dependent-source symbol: with + and − for a controlled across
    source, an arrow (p -> n) for a controlled through source."""
    h, w = 0.25, 0.31                 # half its length along the edge (× SYMBOL), half across
    lines = [[(-0.5, 0.0), (-h, 0.0)], [(h, 0.0), (0.5, 0.0)],
             [(-h, 0.0), (0.0, w), (h, 0.0), (0.0, -w), (-h, 0.0)]]
    if across:
        return lines, [], [(-0.09, 0.0, "+"), (0.09, 0.0, "\u2212")]
    arrow = [[(-0.1, 0.0), (0.1, 0.0)], [(0.04, 0.07), (0.1, 0.0), (0.04, -0.07)]]
    return lines + arrow, [], []


def _block():
    """A plain rectangle: a kind with no symbol of its own yet (one per port of the element)."""
    block = [(-0.35, -0.2), (0.35, -0.2), (0.35, 0.2), (-0.35, 0.2), (-0.35, -0.2)]
    return [[(-0.5, 0.0), (-0.35, 0.0)], block, [(0.35, 0.0), (0.5, 0.0)]], [], []


def _stop():
    """A bump stop: a plate on p's side, a gap, and a rubber bump on n's (the free range is
    the gap)."""
    bump = [(0.06, -0.2), (0.2, -0.2), (0.2, 0.2), (0.06, 0.2), (0.0, 0.1), (0.0, -0.1),
            (0.06, -0.2)]
    return [[(-0.5, 0.0), (-0.14, 0.0)], [(-0.14, -0.26), (-0.14, 0.26)], bump,
            [(0.2, 0.0), (0.5, 0.0)]], [], []


def _friction():
    """A block (p) on a hatched surface (n): the friction symbol of a textbook."""
    block = [(-0.24, -0.06), (0.14, -0.06), (0.14, 0.22), (-0.24, 0.22), (-0.24, -0.06)]
    surface = [(-0.32, -0.1), (0.32, -0.1)]
    hatch = [[(-0.26 + 0.13 * i, -0.1), (-0.34 + 0.13 * i, -0.2)] for i in range(5)]
    return ([[(-0.5, 0.0), (-0.38, 0.0), (-0.38, 0.08), (-0.24, 0.08)], block, surface]
            + hatch + [[(0.32, -0.1), (0.4, -0.1), (0.4, 0.0), (0.5, 0.0)]]), [], []


def _diode():
    """A diode: the triangle pointing from the anode (p) to the bar of the cathode (n)."""
    return [[(-0.5, 0.0), (-0.14, 0.0)], [(-0.14, -0.2), (-0.14, 0.2), (0.14, 0.0), (-0.14, -0.2)],
            [(0.14, -0.2), (0.14, 0.2)], [(0.14, 0.0), (0.5, 0.0)]], [], []


def _switch():
    """A switch: a lever from p's contact, lifted off n's."""
    return ([[(-0.5, 0.0), (-0.24, 0.0)], [(-0.2, 0.02), (0.22, 0.24)], [(0.24, 0.0), (0.5, 0.0)]],
            [(-0.22, 0.0, 0.035), (0.22, 0.0, 0.035)], [])


def _variable(shape):
    """`shape` marked nonlinear as a variable element is marked: an arrow drawn through it
    (a law element, B1, drawn as its linear element)."""
    lines, circles, texts = shape()
    arrow = [[(-0.24, -0.3), (0.24, 0.3)], [(0.13, 0.27), (0.24, 0.3), (0.23, 0.19)]]
    return lines + arrow, circles, texts


# the switched kinds: one symbol in both styles (a stop and a friction are mechanical, a
# diode and a switch electrical, whichever domain a library gives them)
_SWITCHED = {kinds.STOP: _stop, kinds.FRICTION: _friction, kinds.DIODE: _diode,
             kinds.SWITCH: _switch}
_LAW_BASE = {law: base for base, law in kinds.LAWS.items()}    # law_T -> T, ...

# kind -> (its mechanical symbol, its circuit symbol)
_PASSIVE = {kinds.A: (_box, _plates), kinds.T: (_zigzag, _coil),
            kinds.D: (_dashpot, lambda: _zigzag(n=8, amp=0.14))}


def symbol(el, mech: bool):
    """The symbol of an element by its kind, in the mechanical style or not.

    Parameters
    ----------
    el : Element
        The element; its kind picks the shape (a source's ``derivative`` adds an x).
    mech : bool
        The mechanical style (`is_mechanical`) rather than the circuit style.

    Returns
    -------
    tuple
        (polylines, circles, texts) in the symbol's local coordinates (see the module text).
    """
    if el.kind in _PASSIVE:
        return _PASSIVE[el.kind][0 if mech else 1]()
    if el.kind in _SWITCHED:
        return _SWITCHED[el.kind]()
    if el.kind in _LAW_BASE:
        library_kind = _library_kind(el)
        if library_kind in _SWITCHED:         # a word model's law (a Shockley diode)
            return _SWITCHED[library_kind]()
        return _variable(_PASSIVE[_LAW_BASE[el.kind]][0 if mech else 1])
    if el.kind == kinds.ACROSS_SOURCE:
        return _across_source("x" if el.etype.derivative else "")
    if el.kind == kinds.THROUGH_SOURCE:
        return _through_source()
    if kinds.KINDS[el.kind].controlled:
        return _diamond(el.kind == kinds.CONTROLLED_ACROSS)
    return _block()


def _library_kind(el) -> str | None:
    """The kind the library gives `el`'s type (a law element's own kind is its law kind)."""
    from ..model.library import element_types

    et = element_types().get(getattr(el.etype, "name", None))
    return et.kind if et is not None else None


COUPLER_PAD = 0.25     # room around the texts inside a coupler's box
COUPLER_MIN = (1.6, 1.5)   # the smallest box: its terminals 0.9 apart


def coupler_size(el) -> tuple:
    """Width and height of a coupler's box, which holds its type name and its constant
    (`netsim.report.draw_labels.coupler_texts`)."""
    from .draw_labels import LABEL_FS, coupler_texts

    sizes = [text_size(t, LABEL_FS) for t in coupler_texts(el)]
    w = max(s[0] for s in sizes) + 2 * COUPLER_PAD
    h = sum(s[1] for s in sizes) + 2 * COUPLER_PAD
    return max(w, COUPLER_MIN[0]), max(h, COUPLER_MIN[1])


def half_width(el, mech) -> float:
    """How far the symbol of `el` reaches across its axis."""
    lines, circles, _ = symbol(el, mech)
    return max([abs(w) for line in lines for _, w in line] + [abs(w) + r for _, w, r in circles])


def sign_reach(el, mech) -> float:
    """How far the signs beside a symbol (the x of a derivative-driven source) reach across
    its axis."""
    _, _, texts = symbol(el, mech)
    return max([abs(w) + max(text_size(t, SIGN_FS)) / 2 for _, w, t in texts if w] + [0.0])


def ground(ax, x, y, mech):
    """A ground symbol whose top is at (x, y): hatched in the mechanical style, three bars
    in the circuit style."""
    if mech:
        ax.plot([x - 0.35, x + 0.35], [y, y], color="k", lw=1.6)
        for i in range(5):
            xx = x - 0.3 + i * 0.15
            ax.plot([xx, xx - 0.12], [y, y - 0.14], color="k", lw=0.9)
    else:
        for i, w in enumerate((0.35, 0.22, 0.09)):
            ax.plot([x - w, x + w], [y - i * 0.1, y - i * 0.1], color="k", lw=1.4)
