"""netsim's value expressions: a small, safe arithmetic language with units.

Never handed to Python's ``eval``; pint only ever parses the unit text.

Grammar (lowest precedence first, as in Python)::

    expr    := term (('+' | '-') term)*
    term    := unary (('*' | '/') unary)*
    unary   := ('-' | '+') unary | primary (('**' | '^') unary)?   # -2**2 == -4, 2^3^2 == 512
    primary := NUMBER [UNIT] | NAME | NAME '(' expr (',' expr)* ')' | '(' expr ')'

Names and units
---------------
* A bare name is a parameter, a constant (``pi``, ``e``) or -- when followed by
  ``(`` -- a function (``sqrt exp log log10 sin cos tan atan atan2 sinh cosh tanh abs
  sign heaviside min max``, see :mod:`netsim.read.expr_eval`); never a unit.
* Unary minus and ``^`` (the same as ``**``) hold in every expression: ``-k*x``,
  ``x^-2``, ``2*-3``, ``-2^2 == -4``, ``(-2)^2 == 4``.
  A parameter of the same name shadows a constant.
* A number may be followed by a unit: ``25 mm``, ``57.53 N*s/m``, ``9.81 m/s^2``,
  ``3 N·s/m``, ``10 µF``.  The first word after the number must be a unit
  (juxtaposition has no other meaning), even if a parameter has that name:
  ``2 ms`` is two milliseconds.  The unit continues with

  - ``·`` and a unit word, or a unit word after a space: always part of the unit;
  - ``/`` and a word that pint knows as a unit (not followed by ``(``), whatever
    the parameters are called: ``k: 800 N/m`` is newtons per metre even in a
    netlist with a parameter ``m`` (textbook names ``m``, ``k``, ``c`` must work);
  - ``*`` and a word that pint knows as a unit, that is not a name in `names`
    and is not followed by ``(``: ``2 m * s`` is 2 m·s unless a parameter ``s``
    exists, in which case it is ``(2 m) * s``; ``1 m/s * t`` multiplies by a
    parameter ``t``. Written without spaces, ``*`` joins unit words whatever the
    parameters are called: ``0.5 kg*m^2`` is an inertia even beside a mass ``m``
    (a parameter named like a unit must not turn a unit into kg³);
  - a power ``^N`` / ``**N`` after a unit word, N an optionally signed number.

  Physical constants pint defines as units (``k``, ``c``, ``e``, ``R``...) are
  not units (see :mod:`netsim.read.units`), so ``500 N/m * k`` always multiplies by
  the parameter ``k``.  Units cannot be parenthesised: ``2 m/(s*s)`` divides by
  parameters ``s``.  ``1 / 2 s`` is ``1 / (2 s)``: a number and its unit form
  one operand.
* Since unit parsing depends on the parameter names, :func:`parse` takes them
  (`names`, any container supporting ``in``, e.g. the environment mapping);
  results are cached per text and the names that matter.

Here: the tokenizer, the recursive-descent parser that compiles a text to postfix code,
and the cached `parse` and `evaluate`; the code runs in :mod:`netsim.read.expr_eval`.
"""
from __future__ import annotations

import math
import re
from typing import Any, Collection, Mapping

from . import units as _u
from .expr_eval import _BIN, _CALL, _LOAD, _NEG, _PUSH, FUNCTIONS, VARIADIC, Expr, ExprError
from .spelling import suggest, unit_hint

__all__ = ["ExprError", "Expr", "parse", "evaluate", "CONSTANTS", "FUNCTIONS",
           "MAX_LENGTH", "MAX_DEPTH"]

MAX_LENGTH = 10_000
MAX_DEPTH = 100
CONSTANTS = {"pi": math.pi, "e": math.e}

_TOKEN = re.compile(r"""
    (?P<ws>\s+)
  | (?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)
  | (?P<word>(?![²³¹⁰⁴-⁹])(?:[^\W\d]|°)(?:\w|[°⁻])*)
  | (?P<op>\*\*|[-+*/^(),·⋅])
""", re.VERBOSE)
_NAME = re.compile(r"[A-Za-z_][A-Za-z_0-9]*\Z")
_POWER_NUM = re.compile(r"\d+(?:\.\d+)?\Z")
_CACHE: dict[str, Expr] = {}
_NAMED_CACHE: dict[tuple[str, frozenset], Expr] = {}
_CACHE_LIMIT = 100_000


class _Tok:
    """One token: kind (num, word, op, end), text, offset and whether whitespace precedes it."""

    __slots__ = ("kind", "text", "pos", "space")

    def __init__(self, kind: str, text: str, pos: int, space: bool):
        self.kind, self.text, self.pos, self.space = kind, text, pos, space

    def is_op(self, *ops: str) -> bool:
        """True when this token is one of the operators `ops`."""
        return self.kind == "op" and self.text in ops


def _tokenize(text: str) -> list[_Tok]:
    """Split `text` into tokens, ending with an ``end`` token; reject unknown characters."""
    toks: list[_Tok] = []
    pos, space, n = 0, False, len(text)
    while pos < n:
        m = _TOKEN.match(text, pos)
        if m is None:
            raise ExprError(f"unexpected character '{text[pos]}'", pos)
        kind = m.lastgroup
        if kind == "ws":
            space = True
        else:
            toks.append(_Tok(kind, m.group().replace("\u2126", "Ω"), pos, space))
            space = False
        pos = m.end()
    toks.append(_Tok("end", "", n, space))
    return toks


class _Parser:
    """Recursive-descent parser that compiles an expression to postfix code."""

    def __init__(self, text: str, names: Collection[str]):
        self.names, self.toks = names, _tokenize(text)
        self.i = self.depth = 0
        self.number: str | None = None   # the text of the number a unit follows
        self.code: list[tuple] = []
        self.params: set[str] = set()
        self.sensitive: set[str] = set()  # names whose meaning depended on `names`

    def peek(self, k: int = 0) -> _Tok:
        """The token `k` places ahead (the end token past the end)."""
        return self.toks[min(self.i + k, len(self.toks) - 1)]

    def take(self) -> _Tok:
        """Consume and return the current token."""
        self.i += 1
        return self.toks[self.i - 1]

    def nest(self, pos: int, step: int = 1) -> None:
        """Enter (or leave, step -1) a nesting level; refuse more than MAX_DEPTH levels."""
        self.depth += step
        if self.depth > MAX_DEPTH:
            raise ExprError(f"expression nested too deeply (more than {MAX_DEPTH} levels)", pos)

    def unexpected(self, tok: _Tok) -> ExprError:
        """The error for a token that cannot appear where it is."""
        if tok.kind == "end":
            return ExprError("unexpected end of expression", tok.pos)
        return ExprError(f"unexpected '{tok.text}'", tok.pos)

    def close(self, opener: int) -> None:
        """Consume the ')' matching the '(' at offset `opener`."""
        tok = self.peek()
        if not tok.is_op(")"):
            raise ExprError("unclosed '('", opener) if tok.kind == "end" else self.unexpected(tok)
        self.take()
        self.nest(opener, -1)

    def parse(self) -> None:
        """Parse the whole text."""
        if self.peek().kind == "end":
            raise ExprError("empty expression", 0)
        self.expr()
        if self.peek().kind != "end":
            raise self.unexpected(self.peek())

    def expr(self, ops: tuple[str, ...] = ("+", "-")) -> None:
        """A left-associative chain: additive for ops + -, multiplicative for * /."""
        sub = self.unary if ops[0] == "*" else lambda: self.expr(("*", "/"))
        sub()
        while self.peek().is_op(*ops):
            op = self.take()
            sub()
            self.code.append((_BIN, op.text, op.pos))

    def unary(self) -> None:
        """Unary sign, binding looser than the power as in Python; else a power."""
        tok = self.peek()
        if tok.is_op("-", "+"):
            self.nest(tok.pos)
            self.take()
            self.unary()
            if tok.text == "-":
                self.code.append((_NEG, tok.pos))
            self.nest(tok.pos, -1)
            return
        self.primary()
        tok = self.peek()
        if tok.is_op("**", "^"):  # right-associative: the exponent is a unary
            self.nest(tok.pos)
            self.take()
            self.unary()
            self.code.append((_BIN, "^", tok.pos))
            self.nest(tok.pos, -1)

    def primary(self) -> None:
        """A number with an optional unit, a name, a function call or a parenthesised expr."""
        tok = self.take()
        if tok.kind == "num":
            value = float(tok.text)
            if math.isinf(value):
                shown = tok.text if len(tok.text) <= 40 else \
                    f"{tok.text[:12]}...{tok.text[-6:]} ({len(tok.text)} characters)"
                raise ExprError(f"number out of range: {shown}", tok.pos,
                                "numbers go up to about 1.8e308")
            self.number = tok.text
            unit = self.unit()
            try:
                self.code.append((_PUSH, _u.Quantity(value, unit or "")))
            except ValueError:
                raise ExprError(f"unknown unit '{unit}'", tok.pos) from None
        elif tok.kind == "word" and self.peek().is_op("("):
            self.call(tok)
        elif tok.kind == "word":
            word = tok.text
            if word in self.names or (word not in CONSTANTS and _NAME.match(word)):
                self.params.add(word)
                self.code.append((_LOAD, word, tok.pos))
            elif word in CONSTANTS:
                self.sensitive.add(word)
                self.code.append((_PUSH, _u.Quantity(CONSTANTS[word])))
            elif _u.is_unit_name(word):
                raise ExprError(f"unit '{word}' without a number", tok.pos, f"write 1 {word}")
            else:
                raise ExprError(f"invalid name '{word}'", tok.pos)
        elif tok.is_op("("):
            self.nest(tok.pos)
            self.expr()
            self.close(tok.pos)
        else:
            raise self.unexpected(tok)

    def call(self, name: _Tok) -> None:
        """A function call ``name(arg, ...)``; the function must exist and get enough arguments."""
        if name.text not in FUNCTIONS:
            raise ExprError(f"unknown function '{name.text}'", name.pos,
                            suggest(name.text, FUNCTIONS, cutoff=0.5))
        opener = self.take().pos
        self.nest(opener)
        nargs = 0
        while not (nargs == 0 and self.peek().is_op(")")):
            self.expr()
            nargs += 1
            if not self.peek().is_op(","):
                break
            self.take()
        self.close(opener)
        least = FUNCTIONS[name.text]
        variadic = name.text in VARIADIC
        if nargs < least or (nargs > least and not variadic):
            want = ("1 argument" if least == 1 else f"at least {least} arguments" if variadic
                    else f"{least} arguments")
            raise ExprError(f"{name.text}() takes {want}, given {nargs}", name.pos)
        self.code.append((_CALL, name.text, nargs, name.pos))

    def can_be_unit(self, k: int) -> bool:
        """True when the token `k` ahead is a word that may start a unit (no constant, no call)."""
        tok = self.peek(k)
        return (tok.kind == "word" and tok.text not in CONSTANTS and tok.text not in FUNCTIONS
                and not self.peek(k + 1).is_op("("))

    def unit_word(self) -> str:
        """Consume a word that must be a unit, with its power; return its pint text."""
        tok = self.peek()
        if not self.can_be_unit(0):
            raise self.unexpected(tok)
        if not _u.is_unit_name(tok.text):
            after_number = self.i > 0 and self.toks[self.i - 1].kind == "num"
            hint = None
            if after_number and not tok.space or tok.text not in self.names:
                # kOhm -> kohm, nf -> nF, RPM -> rpm; SPICE's 1k -> 1000
                hint = unit_hint(tok.text, self.number if after_number else None)
            if hint is None and tok.text in self.names:
                hint = f"'{tok.text}' is a parameter: write * {tok.text}"
            raise ExprError(f"unknown unit '{tok.text}'", tok.pos, hint)
        self.take()
        text = tok.text
        if self.peek().is_op("**", "^"):
            k = 2 if self.peek(1).is_op("-", "+") else 1
            if self.peek(k).kind == "num" and _POWER_NUM.match(self.peek(k).text):
                sign = "-" if self.peek(k - 1).text == "-" else ""
                text += f"**{sign}{self.peek(k).text}"
                self.i += k + 1
        return text

    def unit(self) -> str | None:
        """The unit text after a number, normalised for pint, or None when no unit follows."""
        if not self.can_be_unit(0):
            return None
        parts = [self.unit_word()]
        while True:
            tok = self.peek()
            if tok.is_op("·", "⋅"):
                self.take()
                parts.append("*" + self.unit_word())
            elif tok.space and self.can_be_unit(0):  # juxtaposed: nothing else it could be
                parts.append("*" + self.unit_word())
            elif (tok.is_op("*", "/") and self.can_be_unit(1) and _u.is_unit_name(self.peek(1).text)
                  and (tok.is_op("/") or self.peek(1).text not in self.names
                       or not (tok.space or self.peek(1).space))):
                if tok.is_op("*"):
                    self.sensitive.add(self.peek(1).text)
                self.take()   # `800 N/m` is N/m even beside a parameter called m
                parts.append(tok.text + self.unit_word())
            else:
                return "".join(parts)


def _parse_with(text: str, names: Collection[str]) -> Expr:
    """Parse `text` with parameter `names`, uncached."""
    parser = _Parser(text, names)
    parser.parse()
    words = frozenset(t.text for t in parser.toks if t.kind == "word")
    return Expr(text, parser.code, parser.params, parser.sensitive, words)


def _remember(cache: dict, key: Any, expr: Expr) -> Expr:
    """Store `expr` in `cache` (emptied when it reaches _CACHE_LIMIT entries) and return it."""
    if len(cache) >= _CACHE_LIMIT:
        cache.clear()
    cache[key] = expr
    return expr


def parse(text: str, names: Collection[str] = frozenset()) -> Expr:
    """Parse `text` into an :class:`Expr`; `names` are the defined parameters (they decide units).

    Parameters
    ----------
    text : str
        The expression, at most MAX_LENGTH characters, nested at most MAX_DEPTH deep.
    names : container of str
        Parameter names defined for the evaluation (a set or the environment
        mapping); a word after ``*`` or ``/`` in a unit is a parameter when
        it is in `names`, and a parameter shadows a constant.

    Raises
    ------
    ExprError
        On a syntax error, an unknown unit or function, or a too long or too
        deeply nested expression; `offset` points into `text`.
    """
    if not isinstance(text, str):
        raise ExprError(f"expected an expression, got {type(text).__name__}", 0)
    if len(text) > MAX_LENGTH:
        raise ExprError(f"expression too long ({len(text)} characters, limit {MAX_LENGTH})",
                        MAX_LENGTH)
    expr = _CACHE.get(text)
    if expr is None:
        try:
            expr = _parse_with(text, frozenset())
        except ExprError:
            if not names:
                raise
            return _parse_with(text, names)
        _remember(_CACHE, text, expr)
    if not expr._sensitive or not any(n in names for n in expr._sensitive):
        return expr
    key = (text, frozenset(n for n in expr._words if n in names))
    named = _NAMED_CACHE.get(key)
    if named is None:
        named = _remember(_NAMED_CACHE, key, _parse_with(text, key[1]))
    return named


def evaluate(value: Any, env: Mapping[str, Any] | None = None) -> Any:
    """Quantity of a netlist value: a number (dimensionless, SI), a Quantity, or an expression string."""
    if isinstance(value, bool):
        raise ExprError(f"expected a number or an expression, got {value!r}", 0)
    if isinstance(value, (int, float)):
        try:
            ok = math.isfinite(value)
        except OverflowError:          # an integer beyond the float range
            ok = False
        if not ok:
            raise ExprError("the value is not a finite number (beyond ±1.8e308)", 0)
        return _u.Quantity(float(value))
    if isinstance(value, str):
        env = {} if env is None else env
        return parse(value, env).evaluate(env)
    if hasattr(value, "units"):
        return value
    raise ExprError(f"expected a number or an expression, got {type(value).__name__}", 0)
