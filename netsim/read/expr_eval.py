"""Parsed expressions evaluated: the postfix code of `netsim.read.expr`, the arithmetic of
quantities with units, and the built-in functions.

An :class:`Expr` is what :func:`netsim.read.expr.parse` compiles; evaluating it runs its
code on a stack of pint Quantities, turning pint's and Python's errors into ExprErrors
(an undefined parameter comes with a did-you-mean hint).

The functions (`FUNCTIONS`, name -> arity; min and max take two or more):

* ``sqrt abs`` of any value (sqrt halves its unit's powers);
* ``exp log log10 sinh cosh tanh atan`` of a dimensionless value, giving one;
* ``sin cos tan`` of an angle or a dimensionless value (radians);
* ``atan2(y, x)`` of two values of one dimension: the angle in rad, as a plain number;
* ``sign`` (-1, 0, 1) and ``heaviside`` (0 below 0, 1 from 0 on) of any value, giving a
  plain number;
* ``min max`` of two or more values of one dimension.
"""
from __future__ import annotations

import math
import operator
from typing import Any, Mapping

from . import units as _u
from .spelling import suggest

__all__ = ["ExprError", "Expr", "FUNCTIONS", "VARIADIC", "MAX_EXPONENT"]

MAX_EXPONENT = 1000.0
FUNCTIONS = {"sqrt": 1, "exp": 1, "log": 1, "sin": 1, "cos": 1, "tan": 1, "abs": 1,
             "min": 2, "max": 2, "sign": 1, "tanh": 1, "sinh": 1, "cosh": 1, "atan": 1,
             "atan2": 2, "log10": 1, "heaviside": 1}  # the arity; min and max: at least this
VARIADIC = frozenset({"min", "max"})            # the functions of any number of arguments
_PLAIN = {"exp": math.exp, "sinh": math.sinh, "cosh": math.cosh, "tanh": math.tanh,
          "atan": math.atan}                    # dimensionless in, dimensionless out
_PUSH, _LOAD, _BIN, _NEG, _CALL = range(5)      # the opcodes of the postfix code
_OPS = {"+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv}


class ExprError(ValueError):
    """A syntax or evaluation error in an expression, at a 0-based character `offset`.

    Attributes
    ----------
    message : str
        What is wrong (``"undefined parameter 'k3'"``).
    offset : int
        0-based character offset into the expression text.
    hint : str or None
        A suggestion (``"did you mean 'k2'?"``), or None.
    """

    def __init__(self, message: str, offset: int = 0, hint: str | None = None):
        super().__init__(message)
        self.message, self.offset, self.hint = message, offset, hint

    def __str__(self) -> str:
        return f"{self.message} ({self.hint})" if self.hint else self.message


class Expr:
    """A parsed expression: compiled postfix code, the parameters it reads, its source text."""

    __slots__ = ("text", "_code", "_params", "_sensitive", "_words", "_const")

    def __init__(self, text: str, code: list[tuple], params: set[str], sensitive: set[str],
                 words: frozenset[str]):
        self.text, self._code, self._words = text, code, words
        self._params, self._sensitive = frozenset(params), frozenset(sensitive)
        self._const: Any = None  # the value, once computed, of an expression without parameters

    def __repr__(self) -> str:
        return f"Expr({self.text!r})"

    def names(self) -> set[str]:
        """The parameter names the expression reads (not constants, functions or units)."""
        return set(self._params)

    def evaluate(self, env: Mapping[str, Any] | None = None) -> Any:
        """Value of the expression as a pint Quantity, with parameters from `env`.

        Parameters
        ----------
        env : Mapping[str, Quantity or float], optional
            Parameter values; plain numbers are dimensionless.

        Raises
        ------
        ExprError
            For an undefined parameter (with a did-you-mean hint), a dimension
            mistake, a division by zero, an exponent beyond ±MAX_EXPONENT or a
            result that is not finite.
        """
        if self._const is not None:
            return self._const.__copy__()
        env = {} if env is None else env
        stack: list[Any] = []
        for ins in self._code:
            op = ins[0]
            if op == _PUSH:
                stack.append(ins[1])
            elif op == _LOAD:
                stack.append(_lookup(env, ins[1], ins[2]))
            elif op == _BIN:
                b = stack.pop()
                stack[-1] = _binary(ins[1], stack[-1], b, ins[2])
            elif op == _NEG:
                stack[-1] = -stack[-1]
            else:
                nargs = ins[2]
                args = stack[-nargs:]
                del stack[-nargs:]
                stack.append(_call(ins[1], args, ins[3]))
        result = stack[0]
        if not math.isfinite(result.magnitude):
            raise ExprError("the value is not a finite number", 0)
        if not self._params:
            self._const = result
            return result.__copy__()
        return result


def _lookup(env: Mapping[str, Any], name: str, pos: int) -> Any:
    """The Quantity of parameter `name`, or an ExprError with a did-you-mean hint."""
    try:
        value = env[name]
    except KeyError:
        raise ExprError(f"undefined parameter '{name}'", pos,
                        suggest(name, env, cutoff=0.5)) from None
    if hasattr(value, "units"):
        return value
    return _u.Quantity(float(value))


def _plain(q: Any, what: str, pos: int) -> float:
    """The magnitude of a dimensionless quantity (angles in radians), or an ExprError."""
    if q.dimensionality:
        raise ExprError(f"{what} needs a dimensionless value, given {_u.unit_text(q)}", pos)
    return float(q.magnitude) if not q._units else float(q.to("").magnitude)


def _binary(op: str, a: Any, b: Any, pos: int) -> Any:
    """Apply a binary operator, turning pint's and Python's errors into ExprErrors."""
    try:
        return _power(a, b, pos) if op == "^" else _OPS[op](a, b)
    except ZeroDivisionError:
        raise ExprError("division by zero", pos) from None
    except OverflowError:
        raise ExprError("number too large", pos) from None
    except (TypeError, ValueError) as exc:
        if isinstance(exc, ExprError):
            raise
        ua, ub = _u.unit_text(a), _u.unit_text(b)
        if op == "+":
            raise ExprError(f"cannot add {ua} and {ub}", pos) from None
        if op == "-":
            raise ExprError(f"cannot subtract {ub} from {ua}", pos) from None
        raise ExprError(f"cannot apply '{op}' to {ua} and {ub}: {exc}", pos) from None


def _power(a: Any, b: Any, pos: int) -> Any:
    """``a ** b`` with a dimensionless exponent no larger than MAX_EXPONENT in magnitude."""
    if b.dimensionality:
        raise ExprError(f"exponent must be dimensionless, given {_u.unit_text(b)}", pos)
    x = _plain(b, "an exponent", pos)
    if not abs(x) <= MAX_EXPONENT:
        raise ExprError(f"exponent {x:g} is too large (limit ±{MAX_EXPONENT:g})", pos)
    if x == int(x):
        x = int(x)
    elif a.magnitude < 0:
        raise ExprError("negative number to a fractional power", pos)
    return a ** x


def _call(name: str, args: list[Any], pos: int) -> Any:
    """Apply built-in function `name` to Quantity arguments."""
    a = args[0]
    try:
        if name == "abs":
            return abs(a)
        if name == "sqrt":
            if a.magnitude < 0:
                raise ExprError("sqrt of a negative value", pos)
            return _u.Quantity(math.sqrt(a.magnitude)) if not a._units else a ** 0.5
        if name in ("min", "max"):
            return _extreme(name, args, pos)
        if name == "sign":
            m = float(a.magnitude)
            return _u.Quantity(float((m > 0) - (m < 0)))
        if name == "heaviside":
            return _u.Quantity(1.0 if float(a.magnitude) >= 0 else 0.0)
        if name == "atan2":
            return _atan2(a, args[1], pos)
        if name in ("sin", "cos", "tan"):
            if a.dimensionality:
                raise ExprError(f"{name} needs an angle or a dimensionless value, "
                                f"given {_u.unit_text(a)}", pos)
            x = float(a.magnitude) if not a._units else float(a.to("rad").magnitude)
            return _u.Quantity(getattr(math, name)(x))
        x = _plain(a, name, pos)
        if name in _PLAIN:
            return _u.Quantity(_PLAIN[name](x))
        if x <= 0:
            raise ExprError(f"{name} of a value that is not positive", pos)
        return _u.Quantity(math.log(x) if name == "log" else math.log10(x))
    except OverflowError:
        raise ExprError(f"{name}() result too large", pos) from None


def _atan2(y: Any, x: Any, pos: int) -> Any:
    """atan2(y, x) of two quantities of one dimension: the angle in rad, a plain number."""
    if y.dimensionality != x.dimensionality:
        raise ExprError(f"atan2() of incompatible units {_u.unit_text(y)} and "
                        f"{_u.unit_text(x)}", pos)
    xv = float(x.magnitude) if x._units == y._units else float(x.to(y.units).magnitude)
    return _u.Quantity(math.atan2(float(y.magnitude), xv))


def _extreme(name: str, args: list[Any], pos: int) -> Any:
    """min or max of quantities that share a dimension."""
    first = args[0]
    best, best_value = first, float(first.magnitude)
    for q in args[1:]:
        if q.dimensionality != first.dimensionality:
            raise ExprError(f"{name}() of incompatible units {_u.unit_text(first)} and "
                            f"{_u.unit_text(q)}", pos)
        value = float(q.magnitude) if q._units == first._units else float(q.to(first.units).magnitude)
        if (value < best_value) if name == "min" else (value > best_value):
            best, best_value = q, value
    return best.__copy__()  # never hand out a cached constant itself
