"""Symbolic transfer functions (sympy): G(s) in the netlist's own parameter names.

Imported only for ``netsim tf --symbolic``. The network is stamped in the Laplace domain with
the same conventions as `netsim.engine.assemble` (KCL at every node, the other kinds' stamps
from `netsim.model.kinds`, E as s·E), passive elements as the admittances the kind table gives:
A kind ``s·p``, D kind ``1/p``, T kind ``1/(s·p)``, where p is the kind's coefficient (m, 1/k,
1/b; C, L, R). An element value that names
parameters (``k: k1``, ``m: m1/2``) becomes an expression of symbols with those names; a value
given as a number (or with units only) becomes an exact rational number. A parameter defined
from another one (``k2: k1``) keeps its own name, as in the paper. Inside parts, a part
parameter set by the instance to a netlist parameter is followed to that name; anything else
(a part default) is numeric. The result is checked against the numeric transfer function by
substituting the parameters' values.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from ..errors import Pos, SimulationError
from ..model.kinds import C, DX, KINDS, U, sign_power
from ..model.probes import GROUND


@dataclass
class SymbolicTF:
    """G(s) = num/den as sympy polynomials in `s`; `values` maps each symbol to its SI value."""

    num: sp.Expr
    den: sp.Expr
    s: sp.Symbol
    values: dict
    output: str = ""
    input_label: str = ""
    notes: list = field(default_factory=list)

    def coefficients(self, which: str = "den") -> list:
        """Coefficient expressions, highest power of s first."""
        return sp.Poly(self.num if which == "num" else self.den, self.s).all_coeffs()

    def numeric(self) -> tuple:
        """(num, den) as float arrays with the parameter values substituted, den monic."""
        num = np.array([float(c.subs(self.values)) for c in self.coefficients("num")])
        den = np.array([float(c.subs(self.values)) for c in self.coefficients("den")])
        return num / den[0], den / den[0]

    def check(self, tf) -> float:
        """Difference from a numeric TransferFunction: largest relative coefficient difference
        (same degrees), else largest |ΔG| over the band of its roots relative to the peak |G|."""
        num, den = self.numeric()
        if len(num) == len(tf.num) and len(den) == len(tf.den):
            sc_n, sc_d = np.abs(num).max() or 1.0, np.abs(den).max() or 1.0
            return float(max(np.abs(num - tf.num).max() / sc_n, np.abs(den - tf.den).max() / sc_d))
        roots = np.concatenate([tf.poles, tf.zeros])
        w = np.abs(roots[roots != 0])
        pts = 1j * (np.geomspace(w.min() / 10, w.max() * 10, 25) if w.size else np.array([0.5, 1, 2]))
        g_sym = np.polyval(num, pts) / np.polyval(den, pts)
        return float(np.max(np.abs(g_sym - tf(pts))) / max(np.abs(g_sym).max(), 1e-300))

    def text(self) -> str:
        """``G(s) = N / D`` over two lines, powers of s descending, coefficients expanded."""
        n, d = poly_str(self.num, self.s), poly_str(self.den, self.s)
        return f"  numerator:   {n}\n  denominator: {d}"


def poly_str(expr, s) -> str:
    """A polynomial in s, highest power first, each coefficient expanded and parenthesised."""
    poly = sp.Poly(expr, s)
    deg = poly.degree()
    parts = []
    for i, c in enumerate(poly.all_coeffs()):
        c = sp.expand(c)
        if c == 0:
            continue
        p = deg - i
        neg = c.could_extract_minus_sign()
        c = -c if neg else c
        cs = str(c)
        if isinstance(c, sp.Add):
            cs = f"({cs})"
        sv = "" if p == 0 else (str(s) if p == 1 else f"{s}**{p}")
        term = cs if not sv else (sv if c == 1 else f"{cs}*{sv}")
        parts.append(("- " if neg else "+ ") + term)
    text = " ".join(parts) or "0"
    return text[2:] if text.startswith("+ ") else "-" + text[2:]


class _Converter:
    """Element values -> sympy expressions of the netlist's parameter symbols."""

    def __init__(self, net, s):
        self.net, self.s = net, s
        self.symbols: dict = {}
        self.values: dict = {}
        self.own: dict = {}            # coupler element -> the symbol of its numeric constant

    def symbol(self, name):
        if name not in self.symbols:
            q = self.net.parameters[name]
            value = float(q.to_base_units().magnitude)
            self.symbols[name] = sp.Symbol(name, **_assumptions(value))
            self.values[self.symbols[name]] = value
        return self.symbols[name]

    def element(self, el):
        """The element's parameter value (a controlled source's gain) as an expression:
        numeric if it cannot be followed, except a coupler's constant, which is then a symbol
        of its own (`coupler_symbol`)."""
        chain = el.name.split(".")[:-1]
        key = "gain" if el.control is not None else el.etype.param
        try:
            expr = self.raw(el.raw[key], chain)
        except (KeyError, ValueError, TypeError, AttributeError):
            expr = None
        if expr is not None:
            got = float(expr.subs(self.values))
            if abs(got - el.value) <= 1e-9 * abs(el.value):
                return expr if expr.free_symbols or not KINDS[el.kind].coupler else \
                    self.coupler_symbol(el)
        return self.coupler_symbol(el) if KINDS[el.kind].coupler else _number(el.value)

    def coupler_symbol(self, el):
        """A coupler constant written as a number: a symbol named after the type's parameter
        (``n``, ``K``, ``Bl``, ``A``, ``r``), or ``n_G`` (the element's name after it) when
        a netlist parameter, the Laplace variable or another coupler has that name."""
        if el.name in self.own:
            return self.own[el.name]
        name = el.etype.param
        taken = set(self.net.parameters) | {str(x) for x in self.own.values()} | {str(self.s)}
        if name in taken:
            name = f"{name}_{el.name.replace('.', '_')}"
        while name in taken:
            name += "_"
        sym = self.own[el.name] = sp.Symbol(name, **_assumptions(el.value))
        self.values[sym] = float(el.value)
        return sym

    def coefficient(self, el):
        """The kind's coefficient p of an element as an expression (1/value if reciprocal)."""
        v = self.element(el)
        return 1 / v if el.etype.reciprocal else v

    def raw(self, raw, chain):
        """Convert a raw YAML value written at part-nesting `chain` (None if not possible)."""
        if isinstance(raw, bool):
            return None
        if isinstance(raw, (int, float)):
            return _number(raw)
        if not isinstance(raw, str):
            return None
        from ..read import expr as ex

        env = self.net.parameters if not chain else _part_env(self.net, chain)
        code = ex.parse(raw, env)._code
        stack = []
        for ins in code:
            op = ins[0]
            if op == ex._PUSH:
                stack.append(_number(float(ins[1].to_base_units().magnitude)))
            elif op == ex._LOAD:
                v = self.name(ins[1], chain)
                if v is None:
                    return None
                stack.append(v)
            elif op == ex._BIN:
                b = stack.pop()
                a = stack.pop()
                stack.append({"+": a + b, "-": a - b, "*": a * b, "/": a / b}.get(ins[1])
                             if ins[1] != "^" else a ** b)
            elif op == ex._NEG:
                stack[-1] = -stack[-1]
            else:
                n = ins[2]
                args = stack[-n:]
                del stack[-n:]
                fn = {"sqrt": sp.sqrt, "exp": sp.exp, "log": sp.log, "sin": sp.sin, "cos": sp.cos,
                      "tan": sp.tan, "abs": sp.Abs, "min": sp.Min, "max": sp.Max}[ins[1]]
                stack.append(fn(*args))
        return stack[0]

    def name(self, name, chain):
        """A parameter name at nesting `chain`: a netlist symbol, or followed up a part instance."""
        if not chain:
            return self.symbol(name) if name in self.net.parameters else None
        inst = _instance(self.net, chain)
        if name in inst:
            return self.raw(inst[name], chain[:-1])
        return None


def _instance(net, chain):
    """The YAML spec of the part instance at `chain` (list of instance names, outermost first)."""
    from ..model.library import parts

    elems = net.doc["elements"]
    spec = None
    for name in chain:
        spec = elems[name]
        elems = parts()[spec["part"]].spec["elements"]
    return spec


def _part_env(net, chain):
    """The names defined inside a part instance (for unit parsing): the part's parameters."""
    from ..model.library import parts

    inst = _instance(net, chain)
    return dict.fromkeys(parts()[inst["part"]].spec.get("parameters") or {})


def _assumptions(value: float) -> dict:
    """Sympy assumptions of a parameter symbol: positive, or only real for a negative value
    (a coupler's ratio may be negative)."""
    return {"positive": True} if value > 0 else {"real": True, "nonzero": value != 0}


def _number(v):
    """An exact rational of a float's shortest decimal text (0.025 -> 1/40)."""
    v = float(v)
    return sp.Integer(0) if v == 0 else sp.Rational(repr(v))


def symbolic_transfer_function(net, input=None, output=None, *, input_as: str = "drive",
                               pos: Pos | None = None) -> SymbolicTF:
    """G(s) from a source to a probe, with the netlist's parameters as symbols.

    Parameters are as for `netsim.analysis.freq.transfer_function`.
    """
    from .drive import drive_label as _drive_label, output_probe as _resolve, pick_source

    src, _j = pick_source(net, input, pos)
    probe = _resolve(net, output, pos, src)
    name = "s"
    while name in net.parameters:   # a parameter may be called s: the Laplace variable steps aside
        name += "_"
    s = sp.Symbol(name)
    conv = _Converter(net, s)
    nodes = {n: i for i, n in enumerate(net.nodes)}
    st = _Stamper(net, conv, nodes, src, s)
    st.stamp()
    y = _probe_expr(probe, _Cramer(st.M, st.rhs, s), st, s)
    if input_as == "waveform" and src.etype.derivative:
        y = y * s ** src.etype.derivative
    num, den = sp.fraction(sp.cancel(sp.together(y)))
    num, den = _tidy(sp.expand(num), sp.expand(den), s, conv.values)
    label = src.name if input_as == "waveform" and src.etype.derivative else _drive_label(net, src)[0]
    return SymbolicTF(num, den, s, conv.values, probe.text, label)


def _index(nodes: dict, node):
    """The row of a node (None for ground)."""
    return None if node == GROUND else nodes[node]


class _Stamper:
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


class _Cramer:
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


def _probe_expr(probe, x, st, s):
    """The probe in the Laplace domain: v, x = v/s, a = s·v of nodes; f, x(E) = f/s, a(E) = s·f
    of an element's (or a coupler port's) through variable (`_Stamper.through_form`)."""
    ref = probe.ref

    def v(node):
        return 0 if node == GROUND else x[st.nodes[node]]

    scale = {"v": 1, "f": 1, "x": 1 / s, "a": s}[ref.letter]
    if ref.is_node:
        return scale * (v(ref.targets[0]) - (v(ref.targets[1]) if len(ref.targets) > 1 else 0))
    form, u = st.through_form(st.net.elements[ref.targets[0]], ref.port or 0)
    return scale * (sum((c * x[j] for j, c in form.items()), sp.Integer(0)) + u)


def _tidy(num, den, s, values=None):
    """Clear fractions in the coefficients, remove their common factor, positive leading den
    (by its sign with the parameter `values`, when sympy cannot tell: L1·L2·(k² − 1))."""
    if num == 0:
        return sp.Integer(0), sp.Integer(1)
    pn, pd = sp.Poly(num, s), sp.Poly(den, s)
    coeffs = pn.all_coeffs() + pd.all_coeffs()
    lcm = sp.lcm([sp.fraction(sp.together(c))[1] for c in coeffs])
    pn, pd = pn * lcm, pd * lcm
    g = sp.gcd([sp.expand(c) for c in pn.all_coeffs() + pd.all_coeffs() if c != 0])
    num, den = sp.expand(pn.as_expr() / g), sp.expand(pd.as_expr() / g)
    lc = sp.Poly(den, s).LC()
    if lc.could_extract_minus_sign() if not values else float(lc.subs(values)) < 0:
        num, den = -num, -den
    return num, den

