"""A law compiled for the engine: g(z) and its exact derivative dg/dz, on numpy arrays.

A law (contract extension B1) is an expression of the base grammar in the element's own
variable z (``x`` a deflection, ``v`` an across difference). `compile_law` checks it once,
with pint, at the rest state z = 0 -- its dimension, its parameters, that it is defined
there -- and compiles it to a postfix code over SI numbers: every sub-expression that does
not depend on z is folded into one constant, and the constants are taken out of the code,
so that the code (`LawCode.shape`) is the same for every law of one text whatever the
parameters' values (`LawCode.consts`). Evaluating the code carries (value, derivative)
pairs through every operation (forward-mode automatic differentiation): the derivative is
exact, never a finite difference, and the text is never handed to `eval`. `LawBatch`
evaluates many laws at once, one vectorised pass per shape.

A law is *structurally linear* (`LawCode.linear_slope`) when its code is c·z + d by the
rules of sums, products and quotients by constants (``k1*x``, ``(k1 + k2)*x``, ``x/2*b``)
with g(0) = 0 exactly; a term with a zero coefficient still counts (``k1*x + 0*x^3`` is not
linear: the structure decides, not the values), and a function of z never is linear.

The code is postfix, one tuple per operation: ``("z",)`` pushes the variable, ``("c", i)``
the constant ``consts[i]``, ``("neg",)`` negates, ``("+",) ("-",) ("*",) ("/",) ("^",)``
combine the two on top, ``("f", name, n)`` applies a function of the grammar to the top n.

Outside a function's domain during a run (the log of a negative deflection) a law gives
nan, never an exception: the engine decides what a nan means.
"""
from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

from . import units as _u
from .expr_eval import _BIN, _CALL, _LOAD, _NEG, _PUSH, Expr, ExprError, _binary, _call
from .spelling import suggest

__all__ = ["LawCode", "LawBatch", "compile_law"]

# the classes of a sub-expression, for the linearity test: a constant, c·z, c·z + d, else
_CONST, _LIN, _AFFINE, _NONLIN = range(4)
_LN10 = math.log(10.0)


class LawCode:
    """One law compiled: `text`, `variable`, `shape` (its code, constants abstracted: laws of
    one text share it), `consts` (their SI values) and `linear_slope` (the slope when the law
    is structurally linear with g(0) = 0, else None). Called on z (a float or an array, SI)
    it gives (g, dg)."""

    __slots__ = ("text", "variable", "shape", "consts", "linear_slope")

    def __init__(self, text: str, variable: str, shape: tuple, consts: tuple,
                 linear_slope: float | None = None):
        self.text, self.variable, self.shape, self.consts = text, variable, shape, consts
        self.linear_slope = linear_slope

    def __repr__(self) -> str:
        return f"LawCode({self.text!r} of {self.variable})"

    def __call__(self, z):
        """(g(z), dg/dz(z)) for z a float (floats back) or an array (arrays of its shape)."""
        scalar = np.ndim(z) == 0
        g, dg = run(self.shape, self.consts, np.asarray(z, dtype=float))
        if scalar:
            return float(g), float(dg)
        return g, dg


class LawBatch:
    """Many laws evaluated together: one vectorised pass per shape (10⁴ springs of one law
    text cost one pass over arrays of 10⁴, their constants stacked)."""

    def __init__(self, codes):
        self.codes = tuple(codes)
        groups: dict = {}
        for i, code in enumerate(self.codes):
            groups.setdefault(code.shape, []).append(i)
        self.groups = []
        for shape, idx in groups.items():
            consts = tuple(_stacked([self.codes[i].consts[k] for i in idx])
                           for k in range(len(self.codes[idx[0]].consts)))
            whole = len(idx) == len(self.codes)
            self.groups.append((shape, None if whole else np.array(idx), consts))

    def __len__(self) -> int:
        return len(self.codes)

    def eval(self, z, quiet=False):
        """(g, dg): arrays of z's shape, law i evaluated at z[..., i] (SI): one value per law,
        or several rows of them (a Radau step's three stages at once). `quiet`: the caller
        already ignores floating-point errors (`np.errstate`), as `run` must."""
        z = np.asarray(z, dtype=float)
        if z.ndim == 0 or z.shape[-1] != len(self.codes):
            raise ValueError(f"LawBatch.eval needs {len(self.codes)} values, given {z.shape}")
        if len(self.groups) == 1 and self.groups[0][1] is None:
            shape, _, consts = self.groups[0]
            return run(shape, consts, z, quiet)
        g, dg = np.empty_like(z), np.empty_like(z)
        for shape, idx, consts in self.groups:
            g[..., idx], dg[..., idx] = run(shape, consts, z[..., idx], quiet)
        return g, dg


def _stacked(values: list):
    """One constant of a group of laws: a float when every law has the same value (an
    exponent 3 stays a scalar, numpy's fast power), else an array of them."""
    first = values[0]
    return first if all(v == first for v in values) else np.array(values)


# ---------------------------------------------------------------- evaluation: forward-mode AD

def _add(a, b):
    """The sum of two derivatives, None standing for 0."""
    return b if a is None else a if b is None else a + b


def _times(d, k):
    """A derivative times a factor (None stays None; z's own, the float 1.0, gives k: exact)."""
    if d is None:
        return None
    return k if type(d) is float and d == 1.0 else d * k


def _power(a, da, b, db):
    """a^b and its derivative: b a constant (b·a^(b−1)·da, 0 for b = 0) or a function of z."""
    if db is None and (type(b) is float or np.ndim(b) == 0) and b in (2.0, 3.0):
        sq = a * a                                             # the common cases, by products
        if b == 2.0:
            return sq, _times(da, 2.0 * a)
        return sq * a, _times(da, 3.0 * sq)
    v = a ** b
    if db is None:
        if da is None:
            return v, None
        if np.ndim(b) == 0:
            return v, (da * 0.0 if b == 0 else da * (b * a ** (b - 1)))
        return v, da * np.where(b == 0, 0.0, b * a ** (b - 1))
    d = db * v * np.log(a)
    return v, d if da is None else d + da * (v * b / a)


def _extreme(pick, args):
    """min (pick np.minimum) or max of (value, derivative) pairs: the chosen one's derivative
    (the first of equal ones), the value nan when any is nan."""
    v, d = args[0]
    for w, dw in args[1:]:
        take = (w < v) if pick is np.minimum else (w > v)
        if d is not None or dw is not None:
            d = np.where(take, 0.0 if dw is None else dw, 0.0 if d is None else d)
        v = pick(v, w)
    return v, d


_UNARY = {   # name -> (value of a, derivative factor from (a, value)), a law's own functions
    "exp": (np.exp, lambda a, v: v),
    "log": (np.log, lambda a, v: 1.0 / a),
    "log10": (np.log10, lambda a, v: 1.0 / (a * _LN10)),
    "sqrt": (np.sqrt, lambda a, v: 0.5 / v),
    "sin": (np.sin, lambda a, v: np.cos(a)),
    "cos": (np.cos, lambda a, v: -np.sin(a)),
    "tan": (np.tan, lambda a, v: 1.0 + v * v),
    "sinh": (np.sinh, lambda a, v: np.cosh(a)),
    "cosh": (np.cosh, lambda a, v: np.sinh(a)),
    "tanh": (np.tanh, lambda a, v: 1.0 / np.cosh(a) ** 2),     # (1 − v² loses it for large a)
    "atan": (np.arctan, lambda a, v: 1.0 / (1.0 + a * a)),
    "abs": (np.abs, lambda a, v: np.sign(a)),
    "sign": (np.sign, None),                            # piecewise constant: derivative 0
    "heaviside": (lambda a: np.heaviside(a, 1.0), None),
}


def _apply(name: str, args: list):
    """A function of (value, derivative) pairs."""
    if name in ("min", "max"):
        return _extreme(np.minimum if name == "min" else np.maximum, args)
    if name == "atan2":
        (y, dy), (x, dx) = args
        r2 = x * x + y * y
        return np.arctan2(y, x), _add(_times(dy, x / r2), _times(dx, -y / r2))
    a, da = args[0]
    fn, slope = _UNARY[name]
    v = fn(a)
    if slope is None or da is None:
        return v, None
    return v, da * slope(a, v)


def run(shape: tuple, consts, z, quiet=False):
    """(g, dg) of the code `shape` with constants `consts` (floats, or arrays stacked by
    `LawBatch`) at z (an array, SI): forward-mode AD, nan outside a function's domain.
    `quiet`: the caller already ignores floating-point errors (else `run` does)."""
    if not quiet:
        with np.errstate(all="ignore"):
            return run(shape, consts, z, True)
    stack: list = []
    push, pop = stack.append, stack.pop
    for op in shape:
        code = op[0]
        if code == "z":
            push((z, 1.0))
        elif code == "c":
            push((consts[op[1]], None))
        elif code == "neg":
            a, da = pop()
            push((-a, _times(da, -1.0)))
        elif code == "f":
            n = op[2]
            args = stack[-n:]
            del stack[-n:]
            push(_apply(op[1], args))
        else:
            b, db = pop()
            a, da = pop()
            if code == "+":
                push((a + b, _add(da, db)))
            elif code == "-":
                push((a - b, _add(da, _times(db, -1.0))))
            elif code == "*":
                push((a * b, _add(_times(da, b), _times(db, a))))
            elif code == "/":
                v = a / b
                push((v, _add(_times(da, 1.0 / b), _times(db, -v / b))))
            else:
                push(_power(a, da, b, db))
    g, dg = stack[0]
    g = np.broadcast_to(g, np.shape(z)) + 0.0 if np.shape(g) != np.shape(z) else g
    dg = np.zeros_like(g) if dg is None else (
        np.broadcast_to(dg, np.shape(z)) + 0.0 if np.shape(dg) != np.shape(z) else dg)
    dg = np.where(g != g, g, dg)            # no slope where the law is undefined
    return g, dg


# ---------------------------------------------------------------- compilation

class _Item:
    """A stack entry while compiling: its pint value at rest, its SI code (None: a constant,
    folded into `q`) and its class for the linearity test."""

    __slots__ = ("q", "code", "cls")

    def __init__(self, q, code=None, cls=_CONST):
        self.q, self.code, self.cls = q, code, cls

    def ops(self) -> list:
        """Its code: a constant's is one push of its SI value."""
        return self.code if self.code is not None else [("c", _si(self.q))]


def _si(q) -> float:
    """The SI (base unit) magnitude of a pint Quantity."""
    if not q._units:
        return float(q.magnitude)
    return float(q.to_base_units().magnitude)


def _at_rest(fn, items: list, pos: int, variable: str):
    """`fn` (an ExprError-raising evaluation) at rest; a failure that goes away with other
    values of the z-dependent operands is the law being undefined at rest, said so."""
    try:
        return fn([it.q for it in items])
    except ExprError as exc:
        probe = [it.q if it.code is None else _u.Quantity(0.5, it.q.units) for it in items]
        try:
            fn(probe)
        except ExprError:
            raise exc from None             # whatever the value: a dimension mistake
        raise ExprError(f"the law is not defined at rest ({variable} = 0): {exc.message}",
                        pos, "a law must be defined and finite at the rest state") from None


def _bin_class(op: str, a: int, b: int, b_item: _Item) -> int:
    """The class of a op b from its operands' classes."""
    if _NONLIN in (a, b):
        return _NONLIN
    if op in "+-":
        return _LIN if a == b == _LIN else max(a, b, _AFFINE if _CONST in (a, b) else 0)
    if op == "*":
        return max(a, b) if _CONST in (a, b) else _NONLIN
    if op == "/":
        return a if b == _CONST else _NONLIN
    return a if b == _CONST and _si(b_item.q) == 1.0 else _NONLIN   # ^


def _load(name: str, pos: int, env: Mapping[str, Any], variable: str):
    """The Quantity of parameter `name`, or an ExprError with a did-you-mean hint."""
    try:
        value = env[name]
    except KeyError:
        raise ExprError(f"undefined parameter '{name}'", pos,
                        suggest(name, [*env, variable], cutoff=0.5)) from None
    return value if hasattr(value, "units") else _u.Quantity(float(value))


def compile_law(expr: Expr, env: Mapping[str, Any], variable: str, var_unit: str,
                out_unit: str, name: str = "a law") -> LawCode:
    """Check a law at rest and compile it to SI code.

    Parameters
    ----------
    expr : Expr
        The law, parsed (`netsim.read.expr.parse`) with `variable` among the names.
    env : mapping of str to Quantity
        The netlist's parameters; inside the law `variable` hides a parameter of its name.
    variable : str
        ``"x"`` or ``"v"``: the name of the element's variable.
    var_unit, out_unit : str
        The variable's unit and the unit the law must give (``"m"``, ``"N"``).
    name : str
        What the law is, for the dimension message (``"a spring law"``).

    Raises
    ------
    ExprError
        For a law whose dimension is not `out_unit` (naming both units), one that is not
        defined or not finite at rest, or one that names an undefined parameter (with a
        did-you-mean hint); `offset` at the offending token where there is one.
    """
    stack: list[_Item] = []
    for ins in expr._code:
        op = ins[0]
        if op == _PUSH:
            stack.append(_Item(ins[1]))
        elif op == _LOAD:
            if ins[1] == variable:
                stack.append(_Item(_u.Quantity(0.0, var_unit), _var_code(var_unit), _LIN))
            else:
                stack.append(_Item(_load(ins[1], ins[2], env, variable)))
        elif op == _NEG:
            it = stack[-1]
            stack[-1] = _Item(-it.q, None if it.code is None else it.code + [("neg",)], it.cls)
        elif op == _BIN:
            b, a = stack.pop(), stack.pop()
            sym, pos = ins[1], ins[2]
            if sym == "^" and b.code is not None and a.q.dimensionality:
                raise ExprError(f"a power of {variable} needs a dimensionless base, given "
                                f"{_u.unit_text(a.q)}", pos)
            q = _at_rest(lambda qs: _binary(sym, qs[0], qs[1], pos), [a, b], pos, variable)
            if a.code is None and b.code is None:
                stack.append(_Item(q))
            else:
                stack.append(_Item(q, a.ops() + b.ops() + [(sym,)],
                                   _bin_class(sym, a.cls, b.cls, b)))
        else:
            fname, nargs, pos = ins[1], ins[2], ins[3]
            args = stack[-nargs:]
            del stack[-nargs:]
            q = _at_rest(lambda qs: _call(fname, qs, pos), args, pos, variable)
            if all(it.code is None for it in args):
                stack.append(_Item(q))
            else:
                code = [o for it in args for o in it.ops()] + [("f", fname, nargs)]
                stack.append(_Item(q, code, _NONLIN))
    return _finish(expr.text, stack[0], variable, var_unit, out_unit, name)


def _var_code(var_unit: str) -> list:
    """The code of the variable: z (SI, in `var_unit`) in base units."""
    factor = _si(_u.Quantity(1.0, var_unit))
    return [("z",)] if factor == 1.0 else [("z",), ("c", factor), ("*",)]


def _dimension_hint(text: str, q, variable: str, var_unit: str, out_unit: str):
    """What to write instead of a law of the wrong dimension, when it is plain: a
    coefficient without its variable (``k1`` for ``k1*x``), or numbers without units."""
    from .si import si_unit

    if not q.dimensionality:
        return "give the law's numbers their units, e.g. 1e-14 A*(exp(v/25.85 mV) - 1)"
    per = (_u.Quantity(1.0, out_unit) / _u.Quantity(1.0, var_unit)).dimensionality
    if q.dimensionality == per:
        body = text if text.replace("_", "").isalnum() else f"({text})"
        return f"{si_unit(q)} is a coefficient, the law gives {out_unit}: write {body}*{variable}"
    return None


def _finish(text: str, top: _Item, variable: str, var_unit: str, out_unit: str,
            name: str) -> LawCode:
    """The LawCode of a compiled law: its dimension checked, its value at rest finite."""
    from .si import si_unit

    plain = not top.q.dimensionality and _u.Quantity(1.0, out_unit).dimensionality
    try:
        if plain:       # a plain number is no force: a law says its unit (strictly)
            raise _u.DimensionError(out_unit, "")
        scale = _u.to_si(_u.Quantity(1.0, top.q.to_base_units().units), out_unit)
    except _u.DimensionError:
        given = si_unit(top.q) or "a plain number"
        raise ExprError(f"the law gives {given}; {name} must give {out_unit} for {variable} "
                        f"in {var_unit}", 0, _dimension_hint(text, top.q, variable, var_unit,
                                                             out_unit)) from None
    code = top.ops() + ([] if scale == 1.0 else [("c", scale), ("*",)])
    consts, shape = [], []
    for op in code:
        if op[0] == "c":
            shape.append(("c", len(consts)))
            consts.append(op[1])
        else:
            shape.append(op)
    law = LawCode(text, variable, tuple(shape), tuple(consts))
    g, dg = law(0.0)
    if not math.isfinite(g):
        raise ExprError(f"the law is not finite at rest ({variable} = 0): it gives {g}", 0,
                        "a law must be defined and finite at the rest state")
    if not math.isfinite(dg):
        raise ExprError(f"the law's slope at rest ({variable} = 0) is not finite ({dg})", 0,
                        "a law must be defined and finite at the rest state, and so must "
                        "its derivative")
    if top.cls == _LIN or (top.cls == _AFFINE and g == 0.0):
        law.linear_slope = dg                 # c·z, or c·(z − z0) + d with g(0) = 0 exactly
    return law
