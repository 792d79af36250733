"""The analogs of nonlinear elements (contract extension B4) for `netsim dual`.

Under the mobility analogy a law maps to the law of its analog type: a spring law f = g(x)
becomes an inductor law i = g(λ)/S, a damper law f = h(v) a resistor law i = h(u)/S, and
back. The source's across (and its integral) is the analog's times α, a unit ratio of value
1 (1 m/s per V, 1 m per V·s), its through the analog's times σ (S going into electrical,
1/S back), so the analog's law is g_dual(z) = g(α·z)/σ: the law's text with its variable
replaced by ``(z * α)``, divided by σ, whose units check when the analog is read like
those of any law. A law that netsim wrote itself (a Shockley diode's) or one inside a part
has its constants written in as quantities.

Under the impedance analogy a nonlinear law would need a charge- or current-controlled
element, which netsim does not define; switched elements (stop, friction, ideal diode,
switch) have no analog in the library at all: both are input errors at the element.
A law that is linear (stamped as the linear element, `el.law` None) maps under mobility as
a law (its text kept, rewritten) and under impedance as the parameter it stands for.
"""
from __future__ import annotations

from ..errors import InputError
from ..model.kinds import KINDS, LAWS, SWITCHED
from ..model.library import element_types
from .tables import number_text, unit_text, units_text
from .yamltext import quantity_text

__all__ = ["refuse", "is_law", "law_field", "law_row", "base_kind", "parameter_text"]

_BASE = {law: kind for kind, law in LAWS.items()}    # law kind -> the passive kind it is of


def base_kind(el) -> str:
    """The passive kind an element's law is of (LAW_T -> T), or its own kind."""
    return _BASE.get(el.kind, el.kind)


def is_law(el) -> bool:
    """Whether `el` was given by a law: a nonlinear one (`el.law`) or a linear one, stamped
    as the linear element but written as a law under its type's law key."""
    return el.law is not None or bool(el.etype.law and el.etype.law in el.raw)


def law_pos(el):
    """Where `el`'s law is written: its law key's value, the word model's, or the element."""
    raw = el.raw
    for key in (el.etype.law, "model"):
        if key and key in raw and hasattr(raw, "where"):
            return raw.where(key)
    return el.pos


def _law_text(el) -> str:
    """The law's text as written (or as netsim wrote it, for a word model)."""
    key = el.etype.law
    if key and key in el.raw:
        return str(el.raw[key])
    return el.law.text


def refuse(net, analogy: str, converted=None) -> None:
    """An InputError at the first element that has no analog under `analogy`: the first
    switched element (under any analogy: --analogy mobility would not help), else the first
    nonlinear law (under impedance). Only elements of the `converted` domains count (None:
    every domain); the others are copied into the analog as they are."""
    mine = [el for el in net.elements.values()
            if converted is None or el.etype.domain in converted]
    for el in mine:
        if el.kind in SWITCHED:
            raise InputError(
                f"element {el.name}: a {el.etype.name} is a switched element (modes"
                f" {', '.join(KINDS[el.kind].modes)}), which has no analog in the library",
                el.pos, "netsim dual converts linear elements and smooth laws; simulate the"
                " switched network itself")
    for el in mine:
        if analogy == "impedance" and el.law is not None:
            raise InputError(
                f"element {el.name}: its law ({_law_text(el)}) has no impedance analog: it"
                " would need a charge- or current-controlled element, which netsim does not"
                " define", law_pos(el), "use --analogy mobility, which maps a law to a law")


def law_row(table: dict, el):
    """(analog type, row) for a law element whose type has no row of its own (a Shockley
    `diode`): the row of the type of its domain with a law of the same kind, or (None, None)."""
    want = base_kind(el)
    for name, pair in table.items():
        et = element_types().get(name)
        if et is not None and et.law and et.kind == want and et.domain == el.etype.domain:
            return pair
    return None, None


def parameter_text(el, quoted) -> str:
    """The text of `el`'s parameter for a value rule: `quoted(el, raw, unit)` of what the
    netlist wrote, or, for a linear law, the SI value it stands for with its unit."""
    et = el.etype
    if is_law(el):
        return f"{el.value!r} {unit_text(et.unit)}"
    return quoted(el, el.raw[et.param], et.unit)


def _constants(el) -> dict:
    """The names in the law to write in as quantities: a word model's parameters (the
    element's own values), a part's parameters (not in the generated netlist); else none."""
    key = el.etype.law
    if not (key and key in el.raw):          # a word model: its constants, in their units
        from ..read.units import Quantity

        units = {name: str(ps.get("unit", "")) for name, ps in (el.etype.params or ())}
        return {n: Quantity(v, units.get(n, "")) for n, v in el.values.items()}
    return dict(el.env) if el.in_part else {}


def law_field(el, dual_type: str, S: float, to_elec: bool) -> tuple:
    """(law key, law text) of the analog `dual_type` of the law element `el` at scale S,
    going into electrical (`to_elec`) or back: g_dual(z) = g(α·z)/σ (see the module).

    Raises
    ------
    InputError
        At the law, when the analog type has no law (a capacitor law's analog, a mass).
    """
    from ..model.laws import law_units
    from ..read.expr import ExprError, parse
    from ..read.expr_eval import _LOAD

    dt = element_types()[dual_type]
    if not dt.law:
        raise InputError(f"element {el.name}: its law has no analog: its analog, a"
                         f" {dual_type}, has no law", law_pos(el),
                         f"give {el.name} its parameter '{el.etype.param}' to convert it")
    var, var_src, out_src = law_units(el.etype)
    var_dual, var_dst, out_dst = law_units(dt)
    if var_dual != var:
        raise InputError(f"element {el.name}: its law is of {var}, but a {dual_type}'s is of"
                         f" {var_dual}", law_pos(el), "correct components/analogies.yaml")
    text = _law_text(el)
    consts = _constants(el)
    try:
        expr = parse(text, set(el.env) | set(consts) | {var})
    except ExprError as exc:
        raise InputError(f"element {el.name}: {exc.message}", law_pos(el)) from None
    ratio, back = units_text([var_src], [var_dst]), units_text([var_dst], [var_src])
    subs = []                                   # (start, end, new text)
    for ins in expr._code:
        if ins[0] != _LOAD:
            continue
        name, at = ins[1], ins[2]
        if name == var and ratio:
            undo = f" * 1 {back})"              # (x * 1/α) written by a dual the other way
            if text[at - 1:at] == "(" and text.startswith(undo, at + len(name)):
                subs.append((at - 1, at + len(name) + len(undo), var))
            else:
                subs.append((at, at + len(name), f"({var} * 1 {ratio})"))
        elif name in consts:
            subs.append((at, at + len(name), f"({quantity_text(consts[name])})"))
    out = text
    for start, end, new in sorted(subs, reverse=True):
        out = out[:start] + new + out[end:]
    units = units_text([out_src], [out_dst]) if to_elec else units_text([out_dst], [out_src])
    factor = f"({number_text(S)} {units})"
    undo = f") {'*' if to_elec else '/'} {factor}"  # g·σ written by a dual the other way
    if out.startswith("(") and out.endswith(undo) and _balanced(out[1:-len(undo)]):
        law = out[1:-len(undo)]
    else:
        law = f"({out}) {'/' if to_elec else '*'} {factor}"
    return dt.law, law


def _balanced(text: str) -> bool:
    """Whether every parenthesis of `text` is closed within it, none before it is opened."""
    depth = 0
    for ch in text:
        depth += (ch == "(") - (ch == ")")
        if depth < 0:
            return False
    return depth == 0
