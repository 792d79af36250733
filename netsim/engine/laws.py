"""The laws of a network (extension B1) as the engine sees them: E·ẋ + G·x − S·g(L·x) = B·u.

A law element's kind (`netsim.model.kinds` LAW_T, LAW_D, LAW_A) stamps its linear part with
the table, as every kind does: its own unknown j (a through variable, or a charge) has the
row ``j = ...``; this module adds the rest of that row, ``−g(argument)``, where the argument
is a linear form the kind names (`Kind.law_arg`: the deflection unknown d of a spring law, the
across difference of a damper's or a capacitor's). So every law is one row of S (the row of
its unknown), one row of L (its argument) and one scalar function g with its exact
derivative (`netsim.read.law_code`, evaluated a shape at a time by `LawBatch`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..model.kinds import KINDS, X, coefficient
from ..model.probes import GROUND


@dataclass
class LawTerms:
    """The laws of one assembled system.

    Attributes
    ----------
    rows : ndarray of int
        The row (and own unknown) of each law: S has a one at (rows[l], l).
    L : scipy.sparse.csr_matrix
        Each law's argument as a row over the unknowns (n_laws × n).
    batch : netsim.read.law_code.LawBatch
        g and dg/dz of every law at once.
    names : list of str
        The element of each law (for messages).
    starts : list of (int, str, str)
        (index of d, node p, node n) of each spring law: its start from the nodes' initial
        displacements.
    """

    rows: np.ndarray
    L: sp.csr_matrix
    batch: object
    names: list
    starts: list

    @property
    def count(self) -> int:
        return len(self.rows)

    def values(self, x):
        """(z, g, dg): each law's argument, value and slope at the state x."""
        z = self.L @ x
        g, dg = self.batch.eval(z)
        return z, np.asarray(g, float), np.asarray(dg, float)

    def force(self, x) -> np.ndarray:
        """S·g(L·x): the laws' values laid into their rows (length n)."""
        out = np.zeros(self.L.shape[1])
        out[self.rows] = self.values(x)[1]
        return out

    def jacobian(self, dg) -> sp.csr_matrix:
        """S·diag(dg)·L, the derivative of S·g(L·x) for the slopes dg."""
        coo = self._coo
        n = self.L.shape[1]
        return sp.csr_matrix((dg[coo.row] * coo.data, (self.rows[coo.row], coo.col)), shape=(n, n))

    @property
    def _coo(self):
        c = getattr(self, "_coo_cache", None)
        if c is None:
            c = self._coo_cache = self.L.tocoo()
        return c

    @property
    def pattern(self) -> sp.csr_matrix:
        """The sparsity of S·L (ones), for the ordering of a sparse solver."""
        return self.jacobian(np.ones(self.count))

    def permuted(self, perm) -> "LawTerms":
        """The same laws on the unknowns reordered by `perm` (new index k holds old perm[k])."""
        inv = np.empty_like(perm)
        inv[perm] = np.arange(perm.size)
        return LawTerms(inv[self.rows], self.L.tocsc()[:, perm].tocsr(), self.batch, self.names,
                        [(int(inv[d]), p, q) for d, p, q in self.starts])

    def start(self, x0, xinit, e0):
        """A spring law starts at g(x0(p) − x0(n)) when `initial` gives the nodes'
        displacements: its deflection unknown d (a stored quantity, E[d, d] = 1) starts
        there; its through follows at the consistent start."""
        for d, p, q in self.starts:
            if p in xinit or q in xinit:
                x0[d] = xinit.get(p, 0.0) - xinit.get(q, 0.0)
                e0[d] = x0[d]

    def check_finite(self, x, t):
        """A SimulationError naming the laws that are not finite at the state x (a law out of
        its domain: log of a negative deflection), else nothing."""
        from ..errors import SimulationError

        _, g, dg = self.values(x)
        bad = ~(np.isfinite(g) & np.isfinite(dg))
        if np.any(bad):
            names = [self.names[k] for k in np.flatnonzero(bad)[:5]]
            raise SimulationError(f"the law of {', '.join(names)} is not finite at t = {t:.6g} s"
                                  " (its argument left the law's domain)",
                                  hint="write the law so that it is defined for every value the"
                                       " network can reach")


def law_terms(net, by_kind: dict, node_ix: dict, var: dict, n: int) -> LawTerms:
    """The LawTerms of the law elements (those whose kind names a `law_row`), in the order
    of `by_kind` (kind by kind, netlist order within a kind)."""
    from ..read.law_code import LawBatch

    rows, cols, vals, codes, names, starts = [], [], [], [], [], []
    r = []
    for k, els in by_kind.items():
        kind = KINDS[k]
        if not kind.law_row:
            continue
        for el in els:
            first = var[el.name]
            l = len(r)
            r.append(first + kind.unknowns.index(kind.law_row))
            for t in kind.law_arg:
                assert t.space == X
                if t.local[0] in "pn" and t.local[1:].isdigit():
                    node = el.nodes[2 * int(t.local[1:]) + (t.local[0] == "n")]
                    if node == GROUND:
                        continue
                    j = node_ix[node]
                else:
                    j = first + kind.unknowns.index(t.local)
                    if t.local == "d":
                        starts.append((j, el.nodes[0], el.nodes[1]))
                rows.append(l)
                cols.append(j)
                vals.append(coefficient(t.coef, 1.0))
            codes.append(el.law)
            names.append(el.name)
    L = sp.csr_matrix((np.asarray(vals, float), (np.asarray(rows, np.int64), np.asarray(cols, np.int64))),
                      shape=(len(r), n))
    return LawTerms(np.asarray(r, np.int64), L, LawBatch(codes), names, starts)
