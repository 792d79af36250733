"""Modified nodal analysis: stamp every element into sparse `E·ẋ + G·x = B·u(t)`.

Unknowns are the across variable of every non-ground node, the own unknowns of each
element's kind (the through variable of a T kind or an across source), and the integral
(displacement, flux linkage) of every node or element that an x-probe reads. Each kind's
stamp, per port, is written once in `netsim.model.kinds`; this module only numbers the
unknowns and lays the stamps out as arrays, kind by kind. Probes are linear maps of x, ẋ
and u, read from each kind's through variable.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from itertools import chain
from operator import attrgetter

import numpy as np
import scipy.sparse as sp

from ..model.kinds import ACROSS_STORE, C, DX, KINDS, THROUGH_STORE, U, X, coefficient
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
    laws: object = None          # laws.LawTerms: the −S·g(L·x) of the law elements (B1), or None
    modes: dict | None = None    # the switched elements' modes this system was stamped in (B2)
    const: int | None = None     # the column of B whose input is the constant 1 (a mode's offsets)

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


def _locals(els, kind, node_ix, var, col) -> dict:
    """Index arrays of the local names of `kind`'s stamp for the elements `els` (all of that
    kind): ``p0``, ``n0``, ... the nodes of each port (-1: ground), ``j0``, ... its own
    unknowns, ``u`` its column of B."""
    get = node_ix.get
    ends = np.array([get(n, -1) for n in chain.from_iterable(map(attrgetter("nodes"), els))],
                    dtype=np.int64).reshape(len(els), 2 * kind.ports)
    out = {f"{'pn'[t % 2]}{t // 2}": ends[:, t] for t in range(2 * kind.ports)}  # p0, n0, p1...
    if kind.unknowns:
        first = np.array([var[el.name] for el in els], dtype=np.int64)
        out.update((name, first + m) for m, name in enumerate(kind.unknowns))
    if kind.drive:
        out["u"] = np.array([col[el.name] for el in els], dtype=np.int64)
    return out


def _stamp(mats: dict, els, kind, node_ix, var, col, control=None):
    """Every entry of `kind.stamp` for all the elements `els` of that kind, as arrays; an
    entry on a control (a controlled source's) is laid in per element by `control(el, row,
    coef)`."""
    ix = _locals(els, kind, node_ix, var, col)
    p = np.array([np.nan if el.value is None else el.p for el in els], dtype=float)
    for e in kind.stamp:
        if e.matrix == "C":
            for el, row, pk in zip(els, ix[e.row].tolist(), p.tolist()):
                if row >= 0:
                    control(el, row, coefficient(e.coef, pk))
            continue
        val = np.broadcast_to(coefficient(e.coef, p), p.shape)
        mats[e.matrix].add_arrays(ix[e.row], ix[e.col], val)


def _couple(E, net, els, var):
    """The mutual terms of couplings: M·d(j2)/dt in j1's row and M·d(j1)/dt in j2's
    (each coupled T-kind element's row is p·dj/dt − across = 0)."""
    from ..model.controlled import mutual

    for el in els:
        m = mutual(net, el)
        j1, j2 = (var[name] for name in el.coupled)
        E.add(j1, j2, m)
        E.add(j2, j1, m)


def _unknowns(net, probes, initial, names):
    """Number the unknowns after the node across variables: each element's own unknowns (its
    kind's, e.g. a T kind's through variable) and drives, then the integrals x(node) and
    x(E) that probes and initial values read. Returns (var, col, inputs, integ, e_integ)."""
    from ..model.waveforms import Derived

    var = {}       # element name -> index of its first own unknown
    col = {}       # source element name -> column of B
    inputs = []
    for el in net.elements.values():
        kind = KINDS[el.etype.kind]
        if kind.unknowns:
            var[el.name] = len(names)
            names.append(f"f({el.name})")
            if len(kind.unknowns) > 1:          # (a kind of several own unknowns: #1, #2, ...)
                names += [f"f({el.name}#{m})" for m in range(1, len(kind.unknowns))]
        if kind.drive:
            col[el.name] = len(inputs)
            d = el.etype.derivative
            inputs.append(Derived(el.waveform, derivative=d) if d else el.waveform)
    integ = {}
    wanted = [pr for pr in probes if pr.ref.letter == "x" and not pr.ref.element]
    wanted += [pr for pr, _, _ in initial if pr.ref.letter == "x" and not pr.ref.element]
    for pr in wanted:
        for n in pr.ref.targets:
            if n != GROUND and n not in integ:
                integ[n] = len(names)
                names.append(f"x({n})")
    e_integ = {}   # element -> index of the integral of its through variable (x(E) probes)
    for pr in list(probes) + [pr for pr, _, _ in initial]:
        key = (pr.ref.targets[0], pr.ref.port or 0)     # (element, port)
        if pr.ref.element and pr.ref.letter == "x" and key not in e_integ:
            e_integ[key] = len(names)
            names.append(f"x({pr.ref.targets[0]}{'' if pr.ref.port is None else '#%d' % pr.ref.port})")
    return var, col, inputs, integ, e_integ


def _through_terms(el, node_ix, var, col, port: int = 0, net=None, seen=()):
    """The through variable of the element's port `port` as (space, index, value) triples;
    index None for ground. (Probes name a one-port element: its port 0.) A controlled
    source's through is its gain times its control's terms (`net` needed)."""
    kind = KINDS[el.etype.kind]
    out = []
    for t in kind.through[port]:
        c = coefficient(t.coef, el.p)
        if t.space == C:
            out += [(sp_, j, c * v) for sp_, j, v in
                    _control_terms(net, el, node_ix, var, col, seen)]
            continue
        if t.space == U:
            j = col[el.name]
        elif t.local[0] in "pn":
            node = el.nodes[2 * int(t.local[1:]) + (t.local[0] == "n")]
            j = None if node == GROUND else node_ix[node]
        else:
            j = var[el.name] + kind.unknowns.index(t.local)
        out.append((t.space, j, c))
    return out


def _control_terms(net, el, node_ix, var, col, seen=()):
    """The control probe of a controlled source as (space, index, value) triples: an
    across (node difference) or a through (of any element, a port of a coupler)."""
    from ..errors import SimulationError

    ref = el.control.ref
    if ref.letter == "v":
        return [(X, node_ix[n], s) for n, s in zip(ref.targets, (1.0, -1.0)) if n != GROUND]
    other = net.elements[ref.targets[0]]
    recurs = any(t.space == C for t in KINDS[other.kind].through[ref.port or 0])
    if recurs and (other.name in seen or other is el):   # (a source's own unknown is no loop)
        loop = list(seen) + [el.name]
        raise SimulationError(f"the controlled sources {', '.join(dict.fromkeys(loop))} are"
                              " controlled by each other's through variables in a loop, which"
                              " netsim cannot write as equations (a through source controlled"
                              " by a through source's through)",
                              hint="control one of them by an across probe, or sense the"
                                   " current in an element in series")
    return _through_terms(other, node_ix, var, col, ref.port or 0, net, tuple(seen) + (el.name,))


def assemble(net, probes=None, initial=(), modes=None) -> System:
    """Stamp the network; `probes` default to the netlist's, `initial` is [(Probe, value, pos)],
    `modes` the switched elements' modes ({name: mode}; a kind's first mode where absent)."""
    probes = list(net.probes if probes is None else probes)
    node_ix = {n: i for i, n in enumerate(net.nodes)}
    names = [f"v({n})" for n in net.nodes]
    var, col, inputs, integ, e_integ = _unknowns(net, probes, initial, names)
    n = len(names)
    E, G, B = _Triplets(), _Triplets(), _Triplets()
    mats = {"E": E, "G": G, "B": B}

    def ni(node):
        return node_ix.get(node) if node != GROUND else None

    by_kind: dict = {}
    for el in net.elements.values():
        by_kind.setdefault(el.etype.kind, []).append(el)

    def control(el, row, coef):             # coef × the control's terms into row `row`
        for space, j, v in _control_terms(net, el, node_ix, var, col):
            if space == U:
                B.add(row, j, -coef * v)
            else:
                (E if space == DX else G).add(row, j, coef * v)

    const = []                              # the column of the constant input 1, once asked

    def constant() -> int:
        if not const:
            from ..model.waveforms import Constant

            const.append(len(inputs))
            inputs.append(Constant(1.0))
        return const[0]

    for k, els in by_kind.items():
        kind = KINDS[k]
        if kind.couples:
            _couple(E, net, els, var)
        elif kind.modes:                    # switched (B2): the rows of each one's mode
            from .switched.stamp import stamp_switched

            stamp_switched(mats, els, kind, _locals(els, kind, node_ix, var, col), modes or {},
                           constant)
        else:
            _stamp(mats, els, kind, node_ix, var, col, control)
    laws = None
    if any(KINDS[k].law_row for k in by_kind):
        from .laws import law_terms

        laws = law_terms(net, by_kind, node_ix, var, n)
    for node, j in integ.items():
        E.add(j, j, 1.0)
        G.add(j, node_ix[node], -1.0)
    for (name, port), q in e_integ.items():  # q̇ = through variable of the element's port
        E.add(q, q, 1.0)
        for space, j, c in _through_terms(net.elements[name], node_ix, var, col, port, net):
            if space == U:
                B.add(q, j, c)
            else:
                (E if space == DX else G).add(q, j, -c)

    m = len(probes)
    Cx, Cd, Du, Du1 = _Triplets(), _Triplets(), _Triplets(), _Triplets()
    value_of = {X: Cx, DX: Cd, U: Du}     # probe = Cx·x + Cd·ẋ + Du·u (+ Du1·u̇)
    rate_of = {X: Cd, U: Du1}             # its rate (an ẋ term has none: analyses refuses)
    for r, pr in enumerate(probes):
        ref = pr.ref
        if ref.element:
            el = net.elements[ref.targets[0]]
            if ref.letter == "x":
                Cx.add(r, e_integ[el.name, ref.port or 0], 1.0)
                continue
            for space, j, c in _through_terms(el, node_ix, var, col, ref.port or 0, net):  # a(E)
                if space in rate_of:
                    rate_of[space].add(r, j, c)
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
        for space, j, c in _through_terms(net.elements[ref.targets[0]], node_ix, var, col,
                                          ref.port or 0, net):
            value_of[space].add(r, j, c)

    x0 = np.zeros(n)
    xinit = {}
    for pr, value, _ in initial:
        if pr.ref.element:
            x0[e_integ[pr.ref.targets[0], pr.ref.port or 0]] = value
        elif pr.ref.letter == "x":
            xinit[pr.ref.targets[0]] = value
            if pr.ref.targets[0] in integ:
                x0[integ[pr.ref.targets[0]]] = value
    for el in net.elements.values():  # initial displacements pre-load the through stores
        if KINDS[el.kind].state == THROUGH_STORE and el.p is not None \
                and any(nd in xinit for nd in el.nodes):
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
               [net.elements[name] for name, _ in e_integ])
    for el in touched:
        if KINDS[el.kind].state != ACROSS_STORE or el.p is None:   # (a charge law: laws.start)
            continue
        a_, b_ = ni(el.nodes[0]), ni(el.nodes[1])
        now = (x0[a_] if a_ is not None else 0.0) - (x0[b_] if b_ is not None else 0.0)
        want = now
        for pr, value, _ in initial:   # v(a,b) across a floating A-kind element sets its charge
            if pr.ref.letter == "v" and len(pr.ref.targets) == 2 \
                    and set(pr.ref.targets) == set(el.nodes):
                want = value if tuple(pr.ref.targets) == el.nodes else -value
        dq = el.p * (want - now)
        if a_ is not None:
            e0[a_] += dq
        if b_ is not None:
            e0[b_] -= dq
        q = e_integ.get((el.name, 0))
        if q is not None:              # its x(E) starts at x0 whatever the initial charge
            e0[q] = x0[q] - el.p * want
    if laws is not None:                   # a spring law starts at g(x0(p) − x0(n)) (B1)
        laws.start(x0, xinit, e0)
    nu = len(inputs)
    return System(Em, G.matrix((n, n)), B.matrix((n, nu)), inputs, names,
                  Cx.matrix((m, n)), Cd.matrix((m, n)), Du.matrix((m, nu)), x0, probes,
                  len(net.nodes), Du1.matrix((m, nu)), e0, laws,
                  None if modes is None else dict(modes), const[0] if const else None)
