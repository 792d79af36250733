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

from ..errors import Pos
from ..model.kinds import DX, KINDS, U, sign_power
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

    def symbol(self, name):
        if name not in self.symbols:
            q = self.net.parameters[name]
            self.symbols[name] = sp.Symbol(name, positive=True)
            self.values[self.symbols[name]] = float(q.to_base_units().magnitude)
        return self.symbols[name]

    def element(self, el):
        """The element's parameter value as an expression (numeric if it cannot be followed)."""
        chain = el.name.split(".")[:-1]
        try:
            expr = self.raw(el.raw[el.etype.param], chain)
        except (KeyError, ValueError, TypeError, AttributeError):
            expr = None
        if expr is not None:
            got = float(expr.subs(self.values))
            if abs(got - el.value) <= 1e-9 * abs(el.value):
                return expr
        return _number(el.value)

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
    unknown = {}                        # element -> index of its first own unknown
    for el in net.elements.values():    # passive kinds are admittances: no unknowns of theirs
        kind = KINDS[el.kind]
        if not kind.passive and kind.unknowns:
            unknown[el.name] = len(nodes) + len(unknown)
    n = len(nodes) + len(unknown)
    M = sp.zeros(n, n)
    rhs = sp.zeros(n, 1)
    adm = {}
    for el in net.elements.values():
        kind = KINDS[el.kind]
        if kind.passive:
            a, b = (_index(nodes, node) for node in el.ports[0].nodes)
            v = conv.element(el)
            p = 1 / v if el.etype.reciprocal else v
            s_power, p_power = kind.admittance
            y = s ** s_power * p ** p_power
            adm[el.name] = y
            for i, j, sign in ((a, a, 1), (b, b, 1), (a, b, -1), (b, a, -1)):
                if i is not None and j is not None:
                    M[i, j] += sign * y
            continue
        local = _locals(el, kind, nodes, unknown)
        for e in kind.stamp:       # the kind's MNA stamp in the Laplace domain: E·s + G = B
            i, j = local[e.row], local[e.col]
            c = _coefficient(e.coef, el)
            if e.matrix == "B":
                if el is src and i is not None:
                    rhs[i] += c
            elif i is not None and j is not None:
                M[i, j] += c * s if e.matrix == "E" else c
    y = _probe_expr(net, probe, _Cramer(M, rhs, s), nodes, unknown, adm, src, s)
    if input_as == "waveform" and src.etype.derivative:
        y = y * s ** src.etype.derivative
    num, den = sp.fraction(sp.cancel(sp.together(y)))
    num, den = _tidy(sp.expand(num), sp.expand(den), s)
    label = src.name if input_as == "waveform" and src.etype.derivative else _drive_label(net, src)[0]
    return SymbolicTF(num, den, s, conv.values, probe.text, label)


def _index(nodes: dict, node):
    """The row of a node (None for ground)."""
    return None if node == GROUND else nodes[node]


def _locals(el, kind, nodes: dict, unknown: dict) -> dict:
    """The rows of the local names of a kind's stamp for `el` (None: ground, or the drive)."""
    out = {"u": None}
    for k, port in enumerate(el.ports):
        out[f"p{k}"], out[f"n{k}"] = (_index(nodes, node) for node in port.nodes)
    for m, name in enumerate(kind.unknowns):
        out[name] = unknown[el.name] + m
    return out


def _coefficient(coef: str, el):
    """A stamp coefficient as an exact sympy number (sources have no p; couplers' is exact)."""
    sign, power = sign_power(coef)
    return sp.Integer(sign) * (_number(el.p) ** power if power else 1)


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


def _probe_expr(net, probe, x, nodes, unknown, adm, src, s):
    """The probe in the Laplace domain: v, x = v/s, a = s·v of nodes; f, x(E) = f/s, a(E) = s·f
    (f: a passive element's admittance times its across; another kind's through variable)."""
    ref = probe.ref

    def v(node):
        return 0 if node == GROUND else x[nodes[node]]

    scale = {"v": 1, "f": 1, "x": 1 / s, "a": s}[ref.letter]
    if ref.is_node:
        return scale * (v(ref.targets[0]) - (v(ref.targets[1]) if len(ref.targets) > 1 else 0))
    el = net.elements[ref.targets[0]]
    kind = KINDS[el.kind]
    if kind.passive:
        return scale * adm[el.name] * (v(el.nodes[0]) - v(el.nodes[1]))
    local = _locals(el, kind, nodes, unknown)
    through = 0
    for t in kind.through[0]:
        c = _coefficient(t.coef, el)
        if t.space == U:
            through += c * sp.Integer(1 if el is src else 0)
        elif local[t.local] is not None:
            through += c * x[local[t.local]] * (s if t.space == DX else 1)
    return scale * through


def _tidy(num, den, s):
    """Clear fractions in the coefficients, remove their common factor, positive leading den."""
    if num == 0:
        return sp.Integer(0), sp.Integer(1)
    pn, pd = sp.Poly(num, s), sp.Poly(den, s)
    coeffs = pn.all_coeffs() + pd.all_coeffs()
    lcm = sp.lcm([sp.fraction(sp.together(c))[1] for c in coeffs])
    pn, pd = pn * lcm, pd * lcm
    g = sp.gcd([sp.expand(c) for c in pn.all_coeffs() + pd.all_coeffs() if c != 0])
    num, den = sp.expand(pn.as_expr() / g), sp.expand(pd.as_expr() / g)
    if sp.Poly(den, s).LC().could_extract_minus_sign():
        num, den = -num, -den
    return num, den

