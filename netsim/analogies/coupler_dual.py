"""What an ideal two-port (transformer or gyrator) becomes when its ports are mapped into an
analog, each port by its own map: the relations solved again in the analog's variables.

A port's analog variables are (across', through'). Unconverted: the same. Mobility at scale
S: across' = across, through' = through / S. Impedance at S (the port is a branch of the
planar dual): across' = through / S, through' = across. In SI numbers both converted maps
scale an across-like quantity by 1 and a through-like one by 1/S; impedance also swaps them.

The coupler's two laws (transformer: across(a) = p·across(b), through(b) = −p·through(a);
gyrator: through(a) = p·across(b), through(b) = −p·across(a)) become two linear relations
over the analog's four variables; solved for a transformer's or a gyrator's dependent pair,
each coefficient is a monomial c·p^k. When the two coefficients are each other's negative
the analog is that ideal two-port with constant c·p^k; otherwise (ports at different scales:
the analog carries power/S on one side only) it is the pair of controlled sources the
relations are.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..model.kinds import GYRATOR, TRANSFORMER

# columns of the variables (across a, through a, across b, through b)
XA, FA, XB, FB = range(4)
# the laws of the two kinds as rows over those columns: each entry (coefficient, power of p)
_LAWS = {
    TRANSFORMER: ({XA: (1.0, 0), XB: (-1.0, 1)}, {FB: (1.0, 0), FA: (1.0, 1)}),
    GYRATOR: ({FA: (1.0, 0), XB: (-1.0, 1)}, {FB: (1.0, 0), XA: (1.0, 1)}),
}
# a kind's dependent pair and the variables they follow: first = m1·second, third = m2·fourth
_SHAPES = {TRANSFORMER: ((XA, XB), (FB, FA)), GYRATOR: ((FA, XB), (FB, XA))}


@dataclass(frozen=True)
class PortMap:
    """How one port maps: `swap` (impedance: across and through exchanged) and the SI
    factors of its across-like (`cx`) and through-like (`cf`) quantities."""

    swap: bool = False
    cx: float = 1.0
    cf: float = 1.0


@dataclass(frozen=True)
class Relation:
    """A coupler's analog: `shape` (transformer or gyrator: which variables the two laws
    give), and the two laws' monomials (c, k) standing for c·p^k. Transformer shape:
    across'(a) = m1·across'(b), through'(b) = m2·through'(a); gyrator shape:
    through'(a) = m1·across'(b), through'(b) = m2·across'(a)."""

    shape: str
    m1: tuple
    m2: tuple

    @property
    def ideal(self) -> bool:
        """Whether the two laws are the ideal two-port's: m2 = −m1."""
        (c1, k1), (c2, k2) = self.m1, self.m2
        return k1 == k2 and abs(c1 + c2) <= 1e-12 * max(abs(c1), abs(c2))


def relation(kind: str, a: PortMap, b: PortMap) -> Relation:
    """The analog of a coupler of `kind` whose ports map by `a` and `b`.

    Each original variable is written in the analog's (z = P·z'), the laws' rows are
    multiplied by P, and the rows solved for the dependent pair of the shape that the
    result has (the original kind's when neither or both ports swap, the other when one
    does)."""
    cols = {}                       # original column -> (analog column, factor)
    for base, pm in ((XA, a), (XB, b)):
        x, f = base, base + 1
        if pm.swap:                 # across' = cf·through, through' = cx·across
            cols[x], cols[f] = (f, 1 / pm.cx), (x, 1 / pm.cf)
        else:
            cols[x], cols[f] = (x, 1 / pm.cx), (f, 1 / pm.cf)
    rows = []
    for law in _LAWS[kind]:
        row = {}
        for col, (c, k) in law.items():
            new, factor = cols[col]
            row[new] = (c * factor, k)
        rows.append(row)
    for shape, ((d1, i1), (d2, i2)) in _SHAPES.items():
        sol = _solve(rows, d1, i1, d2, i2)
        if sol is not None:
            return Relation(shape, *sol)
    raise AssertionError("a coupler's laws always solve for one of the two shapes")


def _solve(rows, d1, i1, d2, i2):
    """(m1, m2) with d1 = m1·i1 and d2 = m2·i2 when each row holds one dependent variable
    and its own independent one, else None."""
    out = {}
    for row in rows:
        if set(row) == {d1, i1}:
            key, dep, ind = 1, d1, i1
        elif set(row) == {d2, i2}:
            key, dep, ind = 2, d2, i2
        else:
            return None
        (cd, kd), (ci, ki) = row[dep], row[ind]
        out[key] = (-ci / cd, ki - kd)
    if set(out) != {1, 2}:
        return None
    return out[1], out[2]
