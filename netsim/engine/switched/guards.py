"""The guards of the switched elements: linear forms of the state whose sign says the mode.

A guard of an element in a mode is a group of linear forms g_i = c_i·x + c0_i (x the
assembled unknowns, c0 through the constant input); the element leaves its mode for the
guard's target when min_i g_i turns positive. Per internal mode (`stamp`), with
v = v(p) − v(n), d the stop's deflection, j0 the through variable:

- stop, free: above (upper finite): min(k·(d − upper), k·(d − upper) + b·v) > 0 → contact+
  (the stop is compressed and its would-be force compressive: so after a damped release
  with d still beyond `upper` it engages again only once k·δ + b·δ̇ turns compressive);
  below (lower finite): min(k·(lower − d), −(k·(d − lower) + b·v)) > 0 → contact-.
- stop, contact±: the force k·(d − bound) + b·v changes sign (it would pull) → free.
- friction, stuck: j0 − F_s > 0 → sliding+, −j0 − F_s > 0 → sliding- (breakaway).
- friction, sliding±: ∓v > 0 → stuck (v_rel reached 0; `run` then keeps it stuck only
  where the holding force is within ±F_s: the stuck mode's own guards decide at once).
- diode, off: v − vf > 0 → on; on: −j0 > 0 → off.
- switch: no state guard (driven by time: `run` reads its waveform).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ...model.kinds import DIODE, FRICTION, STOP
from .stamp import values


@dataclass(frozen=True)
class Guard:
    """One guard: element `name` goes to mode `target` when min of rows `rows` of the guard
    matrix turns positive."""

    name: str
    target: str
    rows: tuple


def _forms(el, mode) -> list:
    """[(target, [({local: coef}, c0), ...]), ...]: the guards of `el` in internal `mode`."""
    v, kind = values(el), el.etype.kind
    vrel = {"p0": 1.0, "n0": -1.0}
    if kind == STOP:
        k, b = v["k"], v["b"]
        out = []
        if mode == "free":
            if math.isfinite(v["upper"]):
                u = v["upper"]
                out.append(("contact+", [({"d": k}, -k * u),
                                         ({"d": k, "p0": b, "n0": -b}, -k * u)]))
            if math.isfinite(v["lower"]):
                lo = v["lower"]
                out.append(("contact-", [({"d": -k}, k * lo),
                                         ({"d": -k, "p0": -b, "n0": b}, k * lo)]))
            return out
        bound = v["upper"] if mode == "contact+" else v["lower"]
        s = -1.0 if mode == "contact+" else 1.0     # the force's sign that releases
        return [("free", [({"d": s * k, "p0": s * b, "n0": -s * b}, -s * k * bound)])]
    if kind == FRICTION:
        fs = v["static"]
        if mode == "stuck":
            return [("sliding+", [({"j0": 1.0}, -fs)]), ("sliding-", [({"j0": -1.0}, -fs)])]
        s = 1.0 if mode == "sliding+" else -1.0
        return [("stuck", [({"p0": -s, "n0": s}, 0.0)])]
    if kind == DIODE:
        if mode == "off":
            return [("on", [(vrel, -v["vf"])])]
        return [("off", [({"j0": -1.0}, 0.0)])]
    return []


class GuardSet:
    """The guards of every switched element in one mode configuration, as one matrix:
    guard row values = Cg·x + Dg·u (u the inputs; the offsets on the constant column).

    Attributes
    ----------
    guards : list of Guard
    Cg, Dg : scipy.sparse.csr_matrix
        (rows × unknowns), (rows × inputs).
    """

    def __init__(self, els, modes, names, n_inputs, const):
        index = {nm: i for i, nm in enumerate(names)}
        r, c, val, dr, dv = [], [], [], [], []
        self.guards = []
        for el in els:
            local = {"j0": index[f"f({el.name})"], "d": index.get(f"f({el.name}#1)"),
                     "p0": index.get(f"v({el.nodes[0]})"), "n0": index.get(f"v({el.nodes[1]})")}
            for target, forms in _forms(el, modes[el.name]):
                rows = []
                for coefs, c0 in forms:
                    row = len(dr)
                    rows.append(row)
                    for name, coef in coefs.items():
                        if local[name] is not None and coef != 0.0:
                            r.append(row)
                            c.append(local[name])
                            val.append(coef)
                    dr.append(row)
                    dv.append(c0)
                self.guards.append(Guard(el.name, target, tuple(rows)))
        m, n = len(dr), len(names)
        self.Cg = sp.csr_matrix((val, (r, c)), shape=(m, n))
        if m and any(dv) and const is None:
            raise ValueError("a guard with an offset needs the constant input")
        cols = [const if const is not None else 0] * m
        keep = [i for i in range(m) if dv[i] != 0.0]
        self.Dg = sp.csr_matrix(([dv[i] for i in keep], ([dr[i] for i in keep],
                                                        [cols[i] for i in keep])),
                                shape=(m, n_inputs))
        self.size = m

    def values(self, rowvals: np.ndarray) -> np.ndarray:
        """Each guard's value (min over its rows) from row values (rows × times)."""
        if not self.guards:
            return np.zeros((0,) + rowvals.shape[1:])
        return np.array([rowvals[list(g.rows)].min(axis=0) for g in self.guards])

    def argmin_rows(self, rowvals: np.ndarray) -> list:
        """Per guard, the row (of its group) that is least at one time (rowvals: rows)."""
        return [g.rows[int(np.argmin(rowvals[list(g.rows)]))] for g in self.guards]
