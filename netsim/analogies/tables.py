"""The analogy tables (components/analogies.yaml) read for `netsim dual`, and the text of
the factors and units it writes.

Nothing here names an element type or writes a unit by hand: the pairs of types come from
the analogy table, the units from the domains' across and through variables
(`netsim.model.library`), and a dual element's name prefix from its type (its parameter's
name, or its domain's symbol for a source).
"""
from __future__ import annotations

import re

from ..model.kinds import ACROSS_SOURCE
from ..model.library import analogies, domains, element_types

_DERIVED_PREFIX = "Y"   # a source driven by the derivative of its waveform (a displacement)


def sides(analogy: str) -> tuple:
    """(mechanical domain, electrical domain) of an analogy, as its `across:` row lists them."""
    return tuple(analogies()[analogy]["across"])


def rows(analogy: str, from_domain: str) -> dict:
    """type -> (analog type, row of the analogy table), in the direction `from_domain` needs
    (from the mechanical side: every row; back from the electrical side: the rows without a
    derivative, so a voltage source goes back to a velocity source)."""
    spec = analogies()[analogy]["elements"]
    mech, elec = sides(analogy)
    if from_domain == mech:
        return {m: (row[elec], row) for m, row in spec.items()}
    return {row[elec]: (m, row) for m, row in spec.items() if not row.get("derivative")}


def derived_row(analogy: str, elec_type: str):
    """(mechanical type, row) of the row that maps to `elec_type` through a derivative of the
    waveform (a displacement source's), or None."""
    mech, elec = sides(analogy)
    return next(((m, row) for m, row in analogies()[analogy]["elements"].items()
                 if row[elec] == elec_type and row.get("derivative")), None)


def counterpart(analogy: str, variable: str) -> str:
    """The electrical variable ("across" or "through") that the mechanical `variable` maps to:
    the one whose quantity the table's row names (mobility: velocity -> voltage, across)."""
    mech, elec = sides(analogy)
    quantity = analogies()[analogy][variable][elec]
    return "across" if domains()[elec].across["quantity"] == quantity else "through"


def factor_text(analogy: str, signal: str, S: float, to_elec: bool) -> str:
    """Text of the factor that turns a source's signal into its analog's (velocity -> voltage,
    force -> current / S, and back): `signal` is the mechanical variable it carries."""
    mech, elec = sides(analogy)
    m_unit = _unit(mech, signal)
    e_unit = _unit(elec, counterpart(analogy, signal))
    if signal == "across":
        return f"1 {ratio_text(e_unit, m_unit)}" if to_elec else f"1 {ratio_text(m_unit, e_unit)}"
    if to_elec:
        return f"{number_text(1 / S)} {ratio_text(e_unit, m_unit)}"
    return f"{number_text(S)} {ratio_text(m_unit, e_unit)}"


def scale_texts(analogy: str, S: float, source_domain: str) -> tuple:
    """(across, through) of the `scale:` a dual declares, keyed by the *source's* variables
    as the contract defines it: the dual's value times it is the source's."""
    mech, elec = sides(analogy)
    out = []
    for var in ("across", "through"):
        if source_domain == mech:
            mvar, dual = var, (elec, counterpart(analogy, var))
        else:
            mvar = next(m for m in ("across", "through") if counterpart(analogy, m) == var)
            dual = (mech, mvar)
        num = 1 if mvar == "across" else (S if source_domain == mech else 1 / S)
        out.append(f"{number_text(num)} {ratio_text(_unit(source_domain, var), _unit(*dual))}")
    return tuple(out)


def _unit(domain: str, variable: str) -> str:
    """The ASCII unit of a domain's across or through variable."""
    return getattr(domains()[domain], variable)["unit"]


def prefix(type_name: str) -> str:
    """The name prefix of a dual element of this type: its parameter's name in capitals (C, L,
    R; M, K, B), a source's domain symbol (V, I; V, F), Y for a derivative-driven source."""
    et = element_types()[type_name]
    if et.param:
        return et.param.upper()
    if et.derivative:
        return _DERIVED_PREFIX
    dom = domains()[et.domain]
    return (dom.across if et.kind == ACROSS_SOURCE else dom.through)["symbol"].upper()


def prefixes() -> set:
    """Every prefix a dual element can have (to recognise a name that already has one)."""
    return {prefix(name) for name in element_types()}


def element_name(old: str, new_type: str, taken: set) -> str:
    """A readable dual name: prefix of the new type, or the original name back if it had one."""
    p = prefix(new_type)
    head, sep, rest = old.partition("_")
    name = rest if sep and head in prefixes() and rest and rest[0].upper() == p else f"{p}_{old}"
    name = name.replace(".", "_")
    base, i = name, 2
    while name in taken:
        name, i = f"{base}{i}", i + 1
    taken.add(name)
    return name


def ratio_text(num: str, den: str) -> str:
    """The unit `num / den` written as `unit_text` writes it, numerator's factors first, then
    the denominator's denominator, then the denominator's and the numerator's denominators
    as negative powers: ``ratio_text("V", "m/s")`` is ``V·s·m^-1``."""
    (nn, nd), (dn, dd) = _split(num), _split(den)
    text = "*".join(nn + dd)
    for tok in dn + nd:
        text += "/" + tok
    return unit_text(text)


def _split(unit: str) -> tuple:
    """A unit's numerator and denominator factors, as written (``m/s^2`` -> [m], [s^2])."""
    num, den, sign = [], [], 1
    for tok in re.split(r"([*/])", unit.replace(" ", "")):
        if tok in ("*", "/"):
            sign = -1 if tok == "/" else 1
        elif tok:
            (num if sign > 0 else den).append(tok)
    return num, den


def unit_text(unit: str) -> str:
    """A unit written so no parameter name can capture a part of it: `N*s/m` -> `N·s·m^-1`.

    In an expression a word after `*` or `/` may be a parameter; after `·` it is always a unit.
    """
    out, sign = [], 1
    for tok in re.split(r"([*/])", unit.replace(" ", "")):
        if tok in ("*", "/"):
            sign = -1 if tok == "/" else 1
            continue
        base, _, power = tok.partition("^")
        p = sign * int(power or 1)
        out.append(base if p == 1 else f"{base}^{p}")
    return "·".join(out)


def number_text(x: float) -> str:
    """A number as short as it can be written without loss."""
    return f"{x:.17g}" if float(f"{x:.17g}") == x and len(f"{x:.17g}") < len(repr(x)) else repr(x)


def domain_rows(analogy: str, domain: str) -> dict:
    """type -> (electrical type, row) of one domain's rows of an analogy, towards electrical:
    the translational rows are the analogy's own entry, the other domains' rows their
    domain's entry (`rotational: {mobility: ..., impedance: ...}`); {} for a domain the
    table has no rows for."""
    table = analogies()
    elec = sides(analogy)[1]
    if domain == sides(analogy)[0]:
        spec = table[analogy]["elements"]
    else:
        spec = ((table.get(domain) or {}).get(analogy) or {}).get("elements") or {}
    return {name: (row[elec], row) for name, row in spec.items()}


def units_text(num: list, den: list) -> str:
    """The unit of the product of the units in `num` over the product of those in `den`,
    written as `unit_text` writes it (``units_text(["A", "m/s"], ["N", "V"])`` is
    ``A·m·N^-1·s^-1·V^-1``); "" when every unit is empty."""
    top, bottom = [], []
    for unit, into, other in [(u, top, bottom) for u in num] + [(u, bottom, top) for u in den]:
        n, d = _split(unit) if unit else ([], [])
        into += n
        other += d
    text = "*".join(top) + "".join("/" + t for t in bottom)
    return unit_text(text) if text else ""


def value_text(rule: str, x: str, S: float, src_unit: str, dst_unit: str) -> str:
    """The analog's parameter from the source's text `x` under a row's value rule, with the
    units that make it read in the analog's unit: divide x/S, multiply x·S, invert S/x,
    reciprocal 1/(S·x)."""
    s = number_text(S)
    if rule == "divide":
        return f"({x}) / ({s} {units_text([src_unit], [dst_unit])})"
    if rule == "multiply":
        return f"({x}) * ({s} {units_text([dst_unit], [src_unit])})"
    if rule == "invert":
        return f"({s} {units_text([dst_unit, src_unit], [])}) / ({x})"
    if rule == "reciprocal":
        return f"1 / (({x}) * ({s} {units_text([], [dst_unit, src_unit])}))"
    raise ValueError(f"unknown value rule {rule!r}")


def value_of(el, raw, unit: str) -> str:
    """The text of a value with its unit attached when the netlist gave a bare number."""
    from ..read.values import Values

    if el.in_part:  # part parameters are not in the generated netlist: write the number
        return f"{el.value!r} {unit_text(unit)}"
    q = Values(el.env).quantity(raw, el.pos, el.name)
    return f"({raw}) * 1 {unit_text(unit)}" if q.dimensionless else str(raw) if isinstance(raw, str) else repr(raw)


def converted_waveform(el, raw, conv: str, d_add: int) -> dict:
    """An analog source's waveform mapping: `raw` (the source's) with `d_add` more orders of
    derivative and its gain times the conversion factor `conv` (a gain of exactly 1 left
    out); an InputError when the analog would need a derivative beyond 2."""
    from ..errors import InputError
    from ..read.expr import evaluate
    from ..read.values import Values

    wave = dict(raw)
    order = int(wave.pop("derivative", 0)) + d_add
    if not 0 <= order <= 2:
        raise InputError(f"element {el.name}: the dual would need derivative {order} of the"
                         " waveform", el.pos)
    if order:
        wave["derivative"] = order
    old = wave.pop("gain", None)
    total = evaluate(conv, {})
    if old is not None:
        total = total * Values(el.env).quantity(old, raw.where("gain"), f"{el.name} gain")
    if not (total.dimensionless and abs(float(total.to_base_units().magnitude) - 1) < 1e-12):
        wave["gain"] = f"({old}) * {conv}" if old is not None else conv
    return wave
