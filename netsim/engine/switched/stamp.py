"""The rows of the switched kinds (B2), one per element and mode.

Every switched element has its through variable j0 as an own unknown (its KCL entries come
from the kinds table); its row depends on its mode, written here from `el.values` (SI):

========  =========  ====================================================================
kind      mode       row (v = v(p) − v(n); "1" is the column of the constant input 1)
========  =========  ====================================================================
stop      free       j0 = 0
stop      contact±   j0 − k·d − b·v = −k·bound   (bound: upper for +, lower for −)
stop      (always)   ḋ − v = 0: d, the deflection x(p) − x(n), is its second unknown
friction  stuck      v = 0
friction  sliding±   j0 − b·v = ±F_c
diode     on         v = vf (r_on = 0), else r_on·j0 − v = −vf
diode     off        j0 = 0 (r_off = ∞), else r_off·j0 − v = −vf
switch    closed     v = 0 (r_on = 0), else r_on·j0 − v = 0
switch    open       j0 = 0 (r_off = ∞), else r_off·j0 − v = 0
========  =========  ====================================================================

Internally a stop's contact carries its side (``contact+`` above `upper`, ``contact-``
below `lower`) and a sliding friction its direction (``sliding+``, ``sliding-``); the
contract's words (`word`) drop the sign. A contract word given alone (``contact``,
``sliding``) means the upper side and the positive direction (`internal`).
"""
from __future__ import annotations

import math

import numpy as np

from ...model.kinds import DIODE, FRICTION, KINDS, STOP, SWITCH, coefficient

INF = math.inf


def word(mode: str) -> str:
    """The contract's word of an internal mode (``contact+`` -> ``contact``)."""
    return mode.rstrip("+-")


def values(el) -> dict:
    """The element's values with the contract's defaults filled in (SI floats)."""
    v = dict(getattr(el, "values", None) or {})
    kind = el.etype.kind
    if kind == STOP:
        v.setdefault("b", 0.0)
        v["lower"] = -INF if v.get("lower") is None else float(v["lower"])
        v["upper"] = INF if v.get("upper") is None else float(v["upper"])
    elif kind == FRICTION:
        v.setdefault("b", 0.0)
        if v.get("static") is None:
            v["static"] = v["coulomb"]
    elif kind in (DIODE, SWITCH):
        v.setdefault("r_on", 0.0)
        v["r_off"] = INF if v.get("r_off") is None else float(v["r_off"])
        if kind == DIODE:
            v.setdefault("vf", 0.0)
    return v


def internal(el, mode: str | None) -> str:
    """The internal mode of `el` for a mode given as a contract word, an internal mode, or
    None (the kind's first mode)."""
    kind = KINDS[el.etype.kind]
    if mode is None:
        return kind.modes[0]
    if mode == "contact":
        return "contact+" if math.isfinite(values(el)["upper"]) else "contact-"
    if mode == "sliding":
        return "sliding+"
    return mode


def _resistive(r, offset):
    """Rows of a piecewise-linear resistor branch: v = offset (r = 0), j0 = 0 (r = ∞), or
    r·j0 − v = −offset."""
    if r == 0.0:
        return [("G", "j0", "p0", 1.0), ("G", "j0", "n0", -1.0), ("B", "j0", "1", offset)]
    if math.isinf(r):
        return [("G", "j0", "j0", 1.0)]
    return [("G", "j0", "j0", r), ("G", "j0", "p0", -1.0), ("G", "j0", "n0", 1.0),
            ("B", "j0", "1", -offset)]


def rows(el, mode: str) -> list:
    """The entries (matrix, row, column, value) of `el`'s rows in internal `mode`, over the
    local names j0, d, p0, n0 and "1" (the constant input's column)."""
    v, kind = values(el), el.etype.kind
    if kind == STOP:
        out = [("E", "d", "d", 1.0), ("G", "d", "p0", -1.0), ("G", "d", "n0", 1.0),
               ("G", "j0", "j0", 1.0)]
        if mode != "free":
            k, b = v["k"], v["b"]
            bound = v["upper"] if mode == "contact+" else v["lower"]
            out += [("G", "j0", "d", -k), ("G", "j0", "p0", -b), ("G", "j0", "n0", b),
                    ("B", "j0", "1", -k * bound)]
        return out
    if kind == FRICTION:
        if mode == "stuck":
            return [("G", "j0", "p0", 1.0), ("G", "j0", "n0", -1.0)]
        s = 1.0 if mode == "sliding+" else -1.0
        return [("G", "j0", "j0", 1.0), ("G", "j0", "p0", -v["b"]), ("G", "j0", "n0", v["b"]),
                ("B", "j0", "1", s * v["coulomb"])]
    if kind == DIODE:
        r = v["r_on"] if mode == "on" else v["r_off"]
        return _resistive(r, v["vf"])
    if kind == SWITCH:
        return _resistive(v["r_on"] if mode == "closed" else v["r_off"], 0.0)
    raise ValueError(f"not a switched kind: {kind}")


def stamp_switched(mats, els, kind, ix, modes, constant):
    """Stamp the elements `els` (all of switched `kind`) in their modes: their KCL entries
    (through = j0 leaves p, enters n) from the kinds table (`Kind.stamp`), then each one's
    rows (`rows`).

    Parameters
    ----------
    mats : dict
        {"E", "G", "B"}: the assembler's triplet accumulators (`.add(i, j, v)`).
    els : list of Element
    kind : Kind
    ix : dict
        The local index arrays of `els` (``p0``, ``n0``: node indices, -1 ground; ``j0``,
        ``d``: own unknowns).
    modes : dict
        {name: mode}, a contract word or an internal mode; absent: the kind's first mode.
    constant : callable
        The column of B whose input is the constant 1. Asked for every kind with offsets
        (stop, friction, diode) whatever the modes, so that every configuration of one
        network has the same inputs.
    """
    for e in kind.stamp:                    # the kinds table's entries: KCL, through = j0
        val = np.full(len(els), coefficient(e.coef, 1.0))
        mats[e.matrix].add_arrays(ix[e.row], ix[e.col], val)
    one = constant() if kind.name in (STOP, FRICTION, DIODE) else None
    for i, el in enumerate(els):
        loc = {name: int(arr[i]) for name, arr in ix.items()}
        loc["1"] = one
        for matrix, row, col, val in rows(el, internal(el, modes.get(el.name))):
            r, c = loc[row], loc[col]
            if val != 0.0 and r is not None and c is not None and r >= 0 and c >= 0:
                mats[matrix].add(r, c, val)
