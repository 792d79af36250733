"""Laws in place of a parameter (contract extension B1): an element's law checked and set.

A passive type with a law key (`ElementType.law`: a spring's ``force``, a capacitor's
``charge``) may give a law of its kind's variable (`Kind.law_of`: ``x`` the integral of the
across difference, ``v`` the across difference) instead of its parameter. The law is
compiled once (`netsim.read.law_code`); a law that is structurally c·z with c > 0 is the
linear element and is stamped as one (`el.value`, `el.law` None); any other law keeps its
type but takes the type's law kind (`kinds.LAWS`), with its `LawCode` in `el.law`.

Every mistake is an input error at the law's YAML node, at the column of the offending
token when the law is written on one line.
"""
from __future__ import annotations

import dataclasses

from ..errors import InputError, Pos
from .kinds import KINDS, LAWS
from .library import domains

__all__ = ["law_element", "law_from_text", "law_units"]

# compiled laws by (text, type, units, the values of the parameters they read): 10⁴ springs
# of one law compile once
_CODES: dict = {}


def _value_key(q) -> tuple:
    """A parameter's value as a cache key: its magnitude and its unit's text."""
    units = getattr(q, "_units", None)
    if units is not None:
        return float(q.magnitude), units       # (a UnitsContainer: hashable, cheap)
    return float(q), None


def law_units(et) -> tuple:
    """(variable, its unit, the unit the law gives) of a type with a law (or of a kind's copy
    of one): ``("x", "m", "N")`` for a spring, ``("v", "V", "A*s")`` for a capacitor."""
    kind = KINDS[et.kind]
    dom = domains()[et.domain]
    var_unit = (dom.integral if kind.law_of == "x" else dom.across)["unit"]
    out_unit = (dom.through if kind.law_gives == "through" else dom.through_integral)["unit"]
    return kind.law_of, str(var_unit), str(out_unit)


def law_element(el, spec, vals, what: str) -> None:
    """Set `el` from the law under its type's law key in the entry `spec` (an LMap).

    Parameters
    ----------
    el : Element
        The element being built (its type, nodes and position set).
    spec : LMap
        Its YAML entry; the law is ``spec[el.etype.law]``.
    vals : netsim.read.values.Values
        The netlist's parameters (`vals.env`) and warnings (`vals.warnings`).
    what : str
        How messages name the element (``"element K1"``).

    Raises
    ------
    InputError
        When the parameter is given as well, the law is of the wrong variable, has the
        wrong dimension, names an undefined parameter, or is not finite at rest.
    """
    et = el.etype
    key = et.law
    if et.param and et.param in spec:
        raise InputError(f"{what}: give either '{et.param}' or '{key}' (a law), not both",
                         spec.where(key), f"the law {key}: stands for the {et.name}'s {et.param}")
    raw = spec[key]
    if isinstance(raw, bool) or not isinstance(raw, (str, int, float)):
        raise InputError(f"{what} {key}: expected a law, an expression of "
                         f"{KINDS[et.kind].law_of} such as {_example(et)}", spec.where(key))
    text = raw if isinstance(raw, str) else str(raw)
    _set_law(el, text, vals.env, _locator(spec, key, text), f"{what} {key}", vals.warnings)


def law_from_text(el, text: str, env: dict, pos: Pos, what: str, warnings=None) -> None:
    """`law_element` for a law that netsim writes itself (a Shockley diode's
    ``is*(exp(v/(n*vt)) - 1)``): `el.etype` has the kind the law is of (a D-kind copy), `env`
    the names the law reads, `pos` where a mistake is reported, `warnings` a list for a
    hidden parameter's `Note` (None: not reported)."""
    _set_law(el, text, env, lambda offset: pos, what, warnings)


def _set_law(el, text: str, env, locate, what: str, warnings) -> None:
    """Compile `text` as `el`'s law and set `el.value` (a linear law) or `el.law`."""
    from ..read.expr import ExprError, parse
    from ..read.law_code import compile_law

    et = el.etype
    variable, var_unit, out_unit = law_units(et)
    names = set(env) | {variable}
    try:
        expr = parse(text, names)
        _check_variable(expr, et, env, variable, locate, what)
        key = (text, et.name, et.kind, variable, var_unit, out_unit,
               tuple(sorted((n, _value_key(env[n])) for n in expr.names()
                            if n != variable and n in env)))
        code = _CODES.get(key)
        if code is None:
            code = compile_law(expr, env, variable, var_unit, out_unit, f"{_a(et.name)}'s law")
            if len(_CODES) >= 10_000:
                _CODES.clear()
            _CODES[key] = code
    except ExprError as exc:
        hint = exc.hint
        if "undefined" in exc.message and not hint:
            hint = "parameters must be defined above the place they are used"
        raise InputError(f"{what}: {exc.message}", locate(exc.offset), hint) from None
    if variable in env and variable in expr.names() and warnings is not None:
        from ..errors import Note

        warnings.append(Note(locate(_offset_of(expr, variable)),
                             f"{what}: the parameter '{variable}' is hidden in the law, where "
                             f"{variable} is the {et.name}'s {_meaning(et, variable)}",
                             "rename the parameter to use it in a law"))
    slope = code.linear_slope
    if slope is not None and slope > 0:
        from ..read.values import check_number

        p = slope if KINDS[et.kind].law_gives == "integral" else 1.0 / slope
        value = 1.0 / p if et.reciprocal else p
        check_number(value, locate(0), f"{what}: the law's {et.param or 'parameter'}",
                     positive=True)
        el.value, el.law = value, None
        return
    el.value, el.law = None, code
    el.etype = dataclasses.replace(et, kind=LAWS[et.kind])


def _offset_of(expr, name: str) -> int:
    """The offset of the first token that reads parameter `name` in `expr` (0 if none)."""
    from ..read.expr_eval import _LOAD

    return next((ins[2] for ins in expr._code if ins[0] == _LOAD and ins[1] == name), 0)


def _meaning(et, variable: str) -> str:
    """What `variable` is for a type of `et`'s domain: ``deflection x(p) - x(n)``."""
    dom = domains()[et.domain]
    if variable == "x":
        q = str(dom.integral.get("quantity", "integral"))
        q = "deflection" if q in ("displacement", "angle") else q
        return f"{q} x(p) - x(n) from rest"
    return f"{dom.across.get('quantity', 'across')} difference v(p) - v(n)"


def _other_type(et, variable: str) -> str | None:
    """A type of `et`'s domain whose law is of `variable` (the same law key first)."""
    cands = [t for t in domains()[et.domain].types.values()
             if t.law and KINDS[t.kind].law_of == variable]
    pool = [t for t in cands if t.law == et.law] or cands
    return pool[0].name if pool else None


def _check_variable(expr, et, env, variable: str, locate, what: str) -> None:
    """A law of the other variable (``force: b*v`` on a spring, with no parameter v) is an
    error naming the type whose law that variable is."""
    from ..read.expr import ExprError

    other = "v" if variable == "x" else "x"
    if other not in expr.names() or other in env:
        return
    kind_name = et.name
    who = _other_type(et, other)
    tail = f"; a law of {other} is {_a(who)}'s" if who else ""
    raise ExprError(f"{_a(kind_name)}'s law is of {variable}, its {_meaning(et, variable)}{tail}",
                    _offset_of(expr, other), f"write type: {who}" if who else None)


def _a(noun: str) -> str:
    """`noun` with its indefinite article: ``a spring``, ``an inductor``."""
    return ("an " if noun[:1] in "aeiou" else "a ") + noun


def _example(et) -> str:
    """An example law for a type's messages."""
    return "k1*x + k3*x^3" if KINDS[et.kind].law_of == "x" else "c2*v*abs(v)"


def _locator(spec, key, text: str):
    """offset -> Pos: the column of an offset into the law, when the law stands on one
    line of the source as written (plain or quoted without escapes); else the node's Pos.
    (Worked out only when asked: a large netlist's positions cost more than its laws.)"""
    def locate(offset: int) -> Pos:
        pos = spec.where(key)
        line = _source_line(spec, pos)
        if line is None or not pos.line:
            return pos
        start = pos.col - 1
        quote = 1 if line[start:start + 1] in ("'", '"') else 0
        if line[start + quote:start + quote + len(text)] != text:
            return pos
        return Pos(pos.file, pos.line, pos.col + quote + max(0, min(offset, len(text))))
    return locate


def _source_line(spec, pos: Pos) -> str | None:
    """The text of line `pos.line` of the document `spec` was read from, if known."""
    src = getattr(spec, "_s", None)
    try:
        if hasattr(src, "line"):
            return src.line(pos.line - 1)
        if isinstance(src, str) and not src.startswith("<"):
            from ..read.yamlpos import read_file

            lines = read_file(src).splitlines()
            return lines[pos.line - 1] if 0 < pos.line <= len(lines) else None
    except (InputError, OSError, IndexError):
        return None
    return None
