"""Symbolic transfer functions (sympy): G(s) in the netlist's own parameter names.

Imported only for ``netsim tf --symbolic``. The network is stamped in the Laplace domain with
the same conventions as `netsim.engine.assemble` (`netsim.analysis.symbolic_mna`: KCL at every
node, the other kinds' stamps from `netsim.model.kinds`, E as s·E), passive elements as the
admittances the kind table gives: A kind ``s·p``, D kind ``1/p``, T kind ``1/(s·p)``, where p is
the kind's coefficient (m, 1/k, 1/b; C, L, R). An element value that names
parameters (``k: k1``, ``m: m1/2``) becomes an expression of symbols with those names; a value
given as a number (or with units only) becomes an exact rational number, but a coupler's
constant becomes a symbol named after its type's parameter (``n``, ``K``, ``Bl``, ``A``,
``r``), so that G(s) shows where the coupler enters. A parameter defined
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
from ..model.kinds import KINDS
from .symbolic_mna import Cramer, Stamper, probe_expr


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
        """(num, den) as float arrays with the parameter values substituted, den monic; a
        leading coefficient that the values make 0 (L1·L2·(1 − k²) at k = 1) is dropped."""
        num = np.array([float(c.subs(self.values)) for c in self.coefficients("num")])
        den = np.array([float(c.subs(self.values)) for c in self.coefficients("den")])
        num, den = (np.trim_zeros(c, "f") if c.any() else c[-1:] for c in (num, den))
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

    def __init__(self, net, s, slopes=None):
        self.net, self.s = net, s
        self.symbols: dict = {}
        self.values: dict = {}
        self.own: dict = {}            # coupler element -> the symbol of its numeric constant
        self.slopes = dict(slopes or {})   # linearised law element -> (symbol text, slope)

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
        if el.name in self.slopes:
            return self.slope(el)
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

    def slope(self, el):
        """A linearised law element's parameter from its slope's symbol (``dF_K1/dx``, B3),
        the slope's value at the point in the substitution list: a spring's k is the slope,
        a resistor's R its inverse, a capacitor's C the slope (as `netsim.analysis.linearise`
        sets the value)."""
        text, value = self.slopes[el.name]
        sym = sp.Symbol(text, **_assumptions(value))
        self.values[sym] = float(value)
        p = sym if KINDS[el.kind].law_gives == "integral" else 1 / sym
        return 1 / p if el.etype.reciprocal else p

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
                               pos: Pos | None = None, slopes: dict | None = None) -> SymbolicTF:
    """G(s) from a source to a probe, with the netlist's parameters as symbols.

    Parameters are as for `netsim.analysis.freq.transfer_function`; `slopes` (a linearised
    network's, `netsim.analysis.linearise.Linearisation.symbols`) maps a law element to its
    slope's symbol text and value: G(s) is written in ``dF_K1/dx`` there. A network with laws
    or switched elements is linearised at its operating point first, as `transfer_function`
    does.
    """
    from .drive import drive_label as _drive_label, output_probe as _resolve, pick_source
    from .linearise import linear_io

    lin, net, input, output = linear_io(net, None, input, output, pos)   # (laws, switched)
    if lin is not None and slopes is None:
        slopes = lin.symbols()
    src, _j = pick_source(net, input, pos)
    probe = _resolve(net, output, pos, src)
    name = "s"
    while name in net.parameters:   # a parameter may be called s: the Laplace variable steps aside
        name += "_"
    s = sp.Symbol(name)
    conv = _Converter(net, s, slopes)
    nodes = {n: i for i, n in enumerate(net.nodes)}
    st = Stamper(net, conv, nodes, src, s)
    st.stamp()
    y = probe_expr(probe, Cramer(st.M, st.rhs, s), st, s)
    if input_as == "waveform" and src.etype.derivative:
        y = y * s ** src.etype.derivative
    num, den = sp.fraction(sp.cancel(sp.together(y)))
    num, den = _tidy(sp.expand(num), sp.expand(den), s, conv.values)
    label = src.name if input_as == "waveform" and src.etype.derivative else _drive_label(net, src)[0]
    return SymbolicTF(num, den, s, conv.values, probe.text, label)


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
    lead = sp.Poly(den, s).LC()
    if values:      # the highest coefficient that the values leave nonzero says the sign
        vals = [float(c.subs(values)) for c in sp.Poly(den, s).all_coeffs()]
        negative = next((v < 0 for v in vals if v != 0), False)
    else:
        negative = lead.could_extract_minus_sign()
    if negative:
        num, den = -num, -den
    return num, den

