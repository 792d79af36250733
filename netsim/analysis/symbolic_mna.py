"""The Laplace-domain network equations of `netsim.analysis.symbolic`, with symbolic
coefficients: ``M(s)·x = rhs`` (M = s·E + G in the conventions of `netsim.engine.assemble`),
its unknowns by Cramer's rule, and a probe as an expression of them.

Passive elements enter as admittances (A kind ``s·p``, D kind ``1/p``, T kind ``1/(s·p)``),
every other kind through its `Kind.stamp`; a coupler's constant, a controlled source's gain
and a coupling's k come from `netsim.analysis.symbolic`'s converter as expressions.
"""
from __future__ import annotations

import sympy as sp

from ..errors import SimulationError
from ..model.kinds import C, DX, KINDS, U, sign_power
from ..model.probes import GROUND


def _index(nodes: dict, node):
    """The row of a node (None for ground)."""
    return None if node == GROUND else nodes[node]


class Stamper:
    """The Laplace-domain MNA matrix M (= s·E + G) and right-hand side of a network, with
    symbolic coefficients: passive elements as admittances, the other kinds by their
    `Kind.stamp` (a coupler's constant p a symbol: `_Converter.coefficient`), a controlled
    source's control entries (space C) as its probe's linear form (as
    `netsim.engine.assemble._control_terms` does numerically), and a coupling's M =
    k·√(L1·L2) between its two inductors' rows of s·E."""

    def __init__(self, net, conv, nodes, src, s):
        self.net, self.conv, self.nodes, self.src, self.s = net, conv, nodes, src, s
        els = net.elements.values()
        self.coupled = {n for el in els if KINDS[el.kind].couples for n in el.coupled}
        self.unknown = {}              # element -> row of its first own unknown
        for el in els:                 # passive kinds are admittances, unless coupled
            kind = KINDS[el.kind]
            if kind.unknowns and (not kind.passive or el.name in self.coupled):
                self.unknown[el.name] = len(nodes) + len(self.unknown)
        n = len(nodes) + len(self.unknown)
        self.M, self.rhs, self.adm = sp.zeros(n, n), sp.zeros(n, 1), {}

    def stamp(self):
        """Lay every element into M and rhs."""
        for el in self.net.elements.values():
            kind = KINDS[el.kind]
            if kind.couples:
                self._couple(el)
            elif kind.passive and el.name not in self.coupled:
                self._admittance(el, kind)
            else:
                self._kind_stamp(el, kind)

    def _admittance(self, el, kind):
        a, b = (_index(self.nodes, node) for node in el.ports[0].nodes)
        s_power, p_power = kind.admittance
        y = self.adm[el.name] = self.s ** s_power * self.conv.coefficient(el) ** p_power
        for i, j, sign in ((a, a, 1), (b, b, 1), (a, b, -1), (b, a, -1)):
            if i is not None and j is not None:
                self.M[i, j] += sign * y

    def _kind_stamp(self, el, kind):
        local = self.locals(el, kind)
        p = self.conv.coefficient(el) if el.value is not None else None
        for e in kind.stamp:           # E·s + G = B, and C: c times the control's form
            i, c = local[e.row], _coefficient(e.coef, p)
            if i is None:
                continue
            if e.matrix == "B":
                self.rhs[i] += c if el is self.src else 0
            elif e.matrix == "C":
                form, u = self.control_form(el)
                for j, v in form.items():
                    self.M[i, j] += c * v
                self.rhs[i] -= c * u
            elif local[e.col] is not None:
                self.M[i, local[e.col]] += c * self.s if e.matrix == "E" else c

    def _couple(self, el):
        """M = k·√(L1·L2) times s at both off-diagonal places of the two inductors' rows."""
        k = self.conv.coefficient(el)
        l1, l2 = (self.conv.coefficient(self.net.elements[n]) for n in el.coupled)
        j1, j2 = (self.unknown[n] for n in el.coupled)
        m = k * sp.sqrt(l1 * l2) * self.s
        self.M[j1, j2] += m
        self.M[j2, j1] += m

    def locals(self, el, kind) -> dict:
        """The rows of the local names of a kind's stamp for `el` (None: ground, the drive)."""
        out = {"u": None, "c": None}
        for k, port in enumerate(el.ports):
            out[f"p{k}"], out[f"n{k}"] = (_index(self.nodes, node) for node in port.nodes)
        for m, name in enumerate(kind.unknowns):
            out[name] = self.unknown[el.name] + m
        return out

    def control_form(self, el, seen=()):
        """A controlled source's control probe as ({column: coefficient}, drive coefficient)."""
        ref = el.control.ref
        if ref.letter == "v":
            form = {}
            for node, sign in zip(ref.targets, (1, -1)):
                if node != GROUND:
                    form[self.nodes[node]] = form.get(self.nodes[node], 0) + sign
            return form, 0
        other = self.net.elements[ref.targets[0]]
        if other is el or other.name in seen:   # (assemble reports such a loop first)
            raise SimulationError(f"the controlled sources {', '.join(seen + (el.name,))}"
                                  " control each other's through variables in a loop")
        return self.through_form(other, ref.port or 0, tuple(seen) + (el.name,))

    def through_form(self, el, port=0, seen=()):
        """The through variable of `el`'s port as ({column: coefficient}, drive coefficient)."""
        if el.name in self.adm:
            a, b = (_index(self.nodes, node) for node in el.nodes)
            y = self.adm[el.name]
            return {i: sg * y for i, sg in ((a, 1), (b, -1)) if i is not None}, 0
        kind = KINDS[el.kind]
        local = self.locals(el, kind)
        p = self.conv.coefficient(el) if el.value is not None else None
        form, u = {}, sp.Integer(0)
        for t in kind.through[port]:
            c = _coefficient(t.coef, p)
            if t.space == U:
                u += c if el is self.src else 0
            elif t.space == C:
                f2, u2 = self.control_form(el, seen)
                for j, v in f2.items():
                    form[j] = form.get(j, 0) + c * v
                u += c * u2
            elif local[t.local] is not None:
                j = local[t.local]
                form[j] = form.get(j, 0) + c * (self.s if t.space == DX else 1)
        return form, u


def _coefficient(coef: str, p):
    """A stamp coefficient with the element's coefficient expression `p` (None: a source's)."""
    sign, power = sign_power(coef)
    return sp.Integer(sign) * (p ** power if power else 1)


class Cramer:
    """Unknowns of M·x = rhs on demand, x_i = det(M_i)/det(M): division-free determinants
    (Berkowitz) of s·M, whose entries are polynomials in s, avoid the expression swell of an
    elimination over rational functions."""

    def __init__(self, M, rhs, s):
        self.M = (s * M).applyfunc(sp.cancel)
        self.rhs = (s * rhs).applyfunc(sp.cancel)
        self._det = None

    def __getitem__(self, i):
        if self._det is None:
            self._det = sp.expand(self.M.det(method="berkowitz"))
        Mi = self.M.copy()
        Mi[:, i] = self.rhs
        return sp.expand(Mi.det(method="berkowitz")) / self._det


def probe_expr(probe, x, st, s):
    """The probe in the Laplace domain: v, x = v/s, a = s·v of nodes; f, x(E) = f/s, a(E) = s·f
    of an element's (or a coupler port's) through variable (`Stamper.through_form`)."""
    ref = probe.ref

    def v(node):
        return 0 if node == GROUND else x[st.nodes[node]]

    scale = {"v": 1, "f": 1, "x": 1 / s, "a": s}[ref.letter]
    if ref.is_node:
        return scale * (v(ref.targets[0]) - (v(ref.targets[1]) if len(ref.targets) > 1 else 0))
    form, u = st.through_form(st.net.elements[ref.targets[0]], ref.port or 0)
    return scale * (sum((c * x[j] for j, c in form.items()), sp.Integer(0)) + u)
