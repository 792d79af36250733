"""Modified nodal analysis: stamp every element into sparse `E·ẋ + G·x = B·u(t)`.

Unknowns are the across variable of every non-ground node, the through variable of every
T-kind element and every across source, and the integral (displacement, flux linkage) of
every node that an x-probe reads. Rows are KCL at each node, the T-kind laws, the across
source constraints and ẋ = v for the integrals. Probes are linear maps of x, ẋ and u.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ..model.probes import GROUND


@dataclass
class System:
    """The assembled descriptor system with its probe maps and initial state."""

    E: sp.csr_matrix
    G: sp.csr_matrix
    B: sp.csr_matrix
    inputs: list                 # one Waveform per column of B (the drive u_k(t))
    names: list                  # a readable name per unknown, e.g. 'v(body)', 'f(K1)'
    Cx: sp.csr_matrix            # probe = Cx·x + Cd·ẋ + Du·u + Du1·u̇
    Cd: sp.csr_matrix
    Du: sp.csr_matrix
    x0: np.ndarray               # initial state as the user set it (rest elsewhere)
    probes: list = field(default_factory=list)
    n_nodes: int = 0
    Du1: sp.csr_matrix | None = None
    e0: np.ndarray | None = None  # E·x the start must keep (x0's, with floating charges set)

    @property
    def n(self) -> int:
        return self.E.shape[0]


class _Triplets:
    """COO accumulator for one sparse matrix: single entries and whole arrays of them."""

    def __init__(self):
        self.r, self.c, self.v = [], [], []
        self.chunks = []

    def add(self, i, j, val):
        if i is not None and j is not None:
            self.r.append(i)
            self.c.append(j)
            self.v.append(val)

    def add_arrays(self, i, j, val):
        """Entries (i[k], j[k], val[k]) where both indices are valid (≥ 0; -1 is ground)."""
        ok = (i >= 0) & (j >= 0)
        self.chunks.append((i[ok], j[ok], val[ok]))

    def matrix(self, shape):
        parts = [(np.asarray(self.r, dtype=np.int64), np.asarray(self.c, dtype=np.int64),
                  np.asarray(self.v, dtype=float))] + self.chunks
        r, c, v = (np.concatenate([p[k] for p in parts]) for k in range(3))
        return sp.csr_matrix((v, (r, c)), shape=shape)


def _stamp_two_terminal(T, a, b, c):
    """The conductance-like stamp of elements between nodes a and b (arrays, -1 = ground)."""
    T.add_arrays(np.concatenate([a, b, a, b]), np.concatenate([a, b, b, a]),
                 np.concatenate([c, c, -c, -c]))


def assemble(net, probes=None, initial=()) -> System:
    """Stamp the network; `probes` default to the netlist's, `initial` is [(Probe, value, pos)]."""
    from ..model.waveforms import Derived

    probes = list(net.probes if probes is None else probes)
    node_ix = {n: i for i, n in enumerate(net.nodes)}
    names = [f"v({n})" for n in net.nodes]
    idx = len(names)
    var = {}       # element name -> index of its through variable (T kind, across sources)
    col = {}       # source element name -> column of B
    inputs = []
    for el in net.elements.values():
        kind = el.etype.kind
        if kind in ("T", "across_source"):
            var[el.name] = idx
            names.append(f"f({el.name})")
            idx += 1
        if kind in ("across_source", "through_source"):
            col[el.name] = len(inputs)
            d = el.etype.derivative
            inputs.append(Derived(el.waveform, derivative=d) if d else el.waveform)
    integ = {}
    wanted = [pr for pr in probes if pr.ref.letter == "x" and not pr.ref.element]
    wanted += [pr for pr, _, _ in initial if pr.ref.letter == "x" and not pr.ref.element]
    for pr in wanted:
        for n in pr.ref.targets:
            if n != GROUND and n not in integ:
                integ[n] = idx
                names.append(f"x({n})")
                idx += 1
    e_integ = {}   # element -> index of the integral of its through variable (x(E) probes)
    for pr in list(probes) + [pr for pr, _, _ in initial]:  # noqa: B007
        if pr.ref.element and pr.ref.letter == "x" and pr.ref.targets[0] not in e_integ:
            e_integ[pr.ref.targets[0]] = idx
            names.append(f"x({pr.ref.targets[0]})")
            idx += 1
    n = idx
    E, G, B = _Triplets(), _Triplets(), _Triplets()

    def ni(node):
        return node_ix.get(node) if node != GROUND else None

    els = list(net.elements.values())
    kind = np.array([el.etype.kind for el in els], dtype=object)
    ia = np.array([node_ix.get(el.nodes[0], -1) for el in els], dtype=np.int64)
    ib = np.array([node_ix.get(el.nodes[1], -1) for el in els], dtype=np.int64)
    pv = np.array([np.nan if el.value is None else el.p for el in els], dtype=float)
    for k, T, coef in (("A", E, pv), ("D", G, 1.0 / np.where(kind == "D", pv, 1.0))):
        sel = kind == k
        _stamp_two_terminal(T, ia[sel], ib[sel], coef[sel])
    for k in ("T", "across_source"):
        sel = np.flatnonzero(kind == k)
        j = np.array([var[els[i].name] for i in sel], dtype=np.int64)
        a, b, one = ia[sel], ib[sel], np.ones(sel.size)
        G.add_arrays(a, j, one)
        G.add_arrays(b, j, -one)
        if k == "T":
            E.add_arrays(j, j, pv[sel])
            G.add_arrays(j, a, -one)
            G.add_arrays(j, b, one)
        else:
            G.add_arrays(j, a, one)
            G.add_arrays(j, b, -one)
            B.add_arrays(j, np.array([col[els[i].name] for i in sel], dtype=np.int64), one)
    sel = np.flatnonzero(kind == "through_source")   # drives its through variable from p to n
    kcol = np.array([col[els[i].name] for i in sel], dtype=np.int64)
    B.add_arrays(ia[sel], kcol, -np.ones(sel.size))
    B.add_arrays(ib[sel], kcol, np.ones(sel.size))
    for node, j in integ.items():
        E.add(j, j, 1.0)
        G.add(j, node_ix[node], -1.0)
    for name, q in e_integ.items():  # q̇ = through variable of the element
        el = net.elements[name]
        a, b = ni(el.nodes[0]), ni(el.nodes[1])
        E.add(q, q, 1.0)
        if el.kind == "A":
            E.add(q, a, -el.p)
            E.add(q, b, el.p)
        elif el.kind == "D":
            G.add(q, a, -1.0 / el.p)
            G.add(q, b, 1.0 / el.p)
        elif el.kind in ("T", "across_source"):
            G.add(q, var[name], -1.0)
        else:
            B.add(q, col[name], 1.0)

    m = len(probes)
    Cx, Cd, Du, Du1 = _Triplets(), _Triplets(), _Triplets(), _Triplets()
    for r, pr in enumerate(probes):
        ref = pr.ref
        if ref.element:
            el = net.elements[ref.targets[0]]
            if ref.letter == "x":
                Cx.add(r, e_integ[el.name], 1.0)
                continue
            a, b = ni(el.nodes[0]), ni(el.nodes[1])   # a(E): rate of the through variable
            if el.kind == "D":
                Cd.add(r, a, 1.0 / el.p)
                Cd.add(r, b, -1.0 / el.p)
            elif el.kind in ("T", "across_source"):
                Cd.add(r, var[el.name], 1.0)
            elif el.kind == "through_source":
                Du1.add(r, col[el.name], 1.0)
            continue
        if ref.is_node:
            signs = (1.0, -1.0)[: len(ref.targets)]
            for node, s in zip(ref.targets, signs):
                if node == GROUND:
                    continue
                if ref.letter == "v":
                    Cx.add(r, node_ix[node], s)
                elif ref.letter == "a":
                    Cd.add(r, node_ix[node], s)
                else:
                    Cx.add(r, integ[node], s)
            continue
        el = net.elements[ref.targets[0]]
        a, b = ni(el.nodes[0]), ni(el.nodes[1])
        if el.kind == "A":
            Cd.add(r, a, el.p)
            Cd.add(r, b, -el.p)
        elif el.kind == "D":
            Cx.add(r, a, 1.0 / el.p)
            Cx.add(r, b, -1.0 / el.p)
        elif el.kind in ("T", "across_source"):
            Cx.add(r, var[el.name], 1.0)
        else:
            Du.add(r, col[el.name], 1.0)

    x0 = np.zeros(n)
    xinit = {}
    for pr, value, _ in initial:
        if pr.ref.element:
            x0[e_integ[pr.ref.targets[0]]] = value
        elif pr.ref.letter == "x":
            xinit[pr.ref.targets[0]] = value
            if pr.ref.targets[0] in integ:
                x0[integ[pr.ref.targets[0]]] = value
    for el in net.elements.values():  # initial displacements pre-load the T-kind elements
        if el.kind == "T" and any(nd in xinit for nd in el.nodes):
            x0[var[el.name]] = (xinit.get(el.nodes[0], 0.0) - xinit.get(el.nodes[1], 0.0)) / el.p
    for pr, value, _ in initial:
        if pr.ref.letter == "v" and len(pr.ref.targets) == 1:
            x0[node_ix[pr.ref.targets[0]]] = value
        elif pr.ref.letter == "f":
            x0[var[pr.ref.targets[0]]] = value
    Em = E.matrix((n, n))
    e0 = Em @ x0   # the stored quantities the start must keep: charges, momenta, fluxes
    pairs = [pr for pr, _, _ in initial if pr.ref.letter == "v" and len(pr.ref.targets) == 2]
    touched = (net.elements.values() if pairs else   # else only x(E) integrals need fixing
               [net.elements[name] for name in e_integ])
    for el in touched:
        if el.kind != "A":
            continue
        a_, b_ = ni(el.nodes[0]), ni(el.nodes[1])
        now = (x0[a_] if a_ is not None else 0.0) - (x0[b_] if b_ is not None else 0.0)
        want = now
        for pr, value, _ in initial:   # v(a,b) across a floating A-kind element sets its charge
            if pr.ref.letter == "v" and len(pr.ref.targets) == 2 and set(pr.ref.targets) == set(el.nodes):
                want = value if tuple(pr.ref.targets) == el.nodes else -value
        dq = el.p * (want - now)
        if a_ is not None:
            e0[a_] += dq
        if b_ is not None:
            e0[b_] -= dq
        if el.name in e_integ:         # its x(E) starts at x0 whatever the initial charge
            e0[e_integ[el.name]] = x0[e_integ[el.name]] - el.p * want
    nu = len(inputs)
    return System(Em, G.matrix((n, n)), B.matrix((n, nu)), inputs, names,
                  Cx.matrix((m, n)), Cd.matrix((m, n)), Du.matrix((m, nu)), x0, probes,
                  len(net.nodes), Du1.matrix((m, nu)), e0)
