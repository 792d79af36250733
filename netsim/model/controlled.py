"""Controlled sources and couplings: elements whose law reads other parts of the network.

A source with `control: PROBE` and `gain: VALUE` in place of its waveform has the value
gain × PROBE(t), PROBE any across or through probe of the network in any domain (contract
extension A2); its kind becomes the controlled kind of its source kind
(`netsim.model.kinds.CONTROLLED`), its coefficient p the gain in SI, the gain's unit
converting the probe's unit into the source's. SPICE's E, G, H and F are the electrical
library's `vcvs`, `vccs`, `ccvs` and `cccs`: sources that only take a control.

A mutual inductance couples two inductors (SPICE's K): M = k·√(L1·L2).

The probe and the coupled elements may be named before they are defined, so both are
resolved once every element is read (`resolve`).
"""
from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

from ..errors import InputError
from .kinds import CONTROLLED, T
from .probes import GROUND, ProbeRef, parse_probe


def can_be_controlled(et) -> bool:
    """A source type that a probe may drive: not one driven through its waveform's
    derivative (a displacement or angle source)."""
    return et.kind in CONTROLLED and not et.derivative


@lru_cache(maxsize=None)
def _controlled_type(et):
    """The type of a controlled element of type `et`: its kind the controlled one."""
    return replace(et, kind=CONTROLLED[et.kind])


def controlled(el, spec, vals, what: str, prefix: str, port_map: dict):
    """Make `el` a controlled source from its `control:` and `gain:` (the probe's syntax
    is checked here, its targets and the gain's unit once the network is read)."""
    et = el.etype
    if not can_be_controlled(et):
        raise InputError(f"{what}: a {et.name} is driven through its waveform's derivative"
                         " and cannot be controlled", spec.where_key("control")
                         if "control" in spec else spec.where_key("gain"),
                         "control a velocity source instead")
    if "waveform" in spec:
        raise InputError(f"{what}: give either 'waveform' or 'control' and 'gain', not both",
                         spec.where_key("waveform"))
    for key in ("control", "gain"):
        if key not in spec:
            example = "control: v(body), gain: 2000 N*s/m" if key == "gain" else "control: v(cp, cn)"
            raise InputError(f"{what}: missing '{key}' (a controlled source has {example})",
                             spec.pos)
    raw = spec["control"]
    try:
        ref = parse_probe(raw)
    except ValueError as exc:
        raise InputError(f"{what} control: {exc}", spec.where("control")) from None
    if ref.letter not in "vf" or ref.element:
        raise InputError(f"{what} control: '{ref.text}' is not an across or through probe",
                         spec.where("control"), "write v(node), v(a, b), f(element) or i(element)")
    if prefix:                     # inside a part: its nodes and elements, its ports mapped
        if ref.letter == "f":
            targets = (f"{prefix}{ref.targets[0]}",)
        else:
            targets = tuple(n if n == GROUND else port_map.get(n, f"{prefix}{n}")
                            for n in ref.targets)
        ref = ProbeRef(ref.text, ref.letter, targets, alias=ref.alias)
    el.etype = _controlled_type(et)
    el.control = ref                # a ProbeRef until `resolve` makes it a Probe
    el.waveform = None


def resolve(net):
    """Resolve every controlled source's probe and gain, and every coupling's elements,
    now that the network is complete."""
    from .analyses import resolve_probe
    from ..read.values import Values

    vals = None
    for el in net.elements.values():
        if el.control is not None and isinstance(el.control, ProbeRef):
            spec = el.raw
            pos = net.where_element(el, "control")
            ref = el.control
            probe = resolve_probe(net, ref.text if not el.in_part else _text(ref), pos)
            if el.in_part:
                probe = replace(probe, ref=replace(probe.ref, text=ref.text))
            el.control = probe
            gain_unit = f"({el.etype.unit})/({probe.unit})"
            v = Values(el.env, net.warnings) if el.env else (vals or Values(net.parameters))
            el.value = v.si(spec["gain"], net.where_element(el, "gain"),
                            f"element {el.name} gain", gain_unit)
        elif el.etype.couples:
            _couple(net, el)


def _text(ref: ProbeRef) -> str:
    """A probe's text with its (part-mapped) targets."""
    sym = ref.text.split("(", 1)[0].strip()
    return f"{sym}({', '.join(ref.targets)})"


def _couple(net, el):
    """The two inductors a mutual inductance couples: existing T-kind elements of its
    domain, two different ones (its M = k·√(L1·L2): `mutual`)."""
    where = net.where_element(el, el.etype.couples)
    names = el.coupled
    if names[0] == names[1]:
        raise InputError(f"element {el.name}: it couples '{names[0]}' with itself", where)
    for name in names:
        other = net.elements.get(name)
        if other is None:
            from ..read.spelling import suggest

            raise InputError(f"element {el.name}: no element '{name}' to couple", where,
                             suggest(name, [n for n, e in net.elements.items() if e.kind == T]))
        if other.kind != T or other.domain != el.domain:
            raise InputError(f"element {el.name}: '{name}' is a {other.etype.name}; a"
                             f" {el.etype.name} couples two inductors", where)


def mutual(net, el) -> float:
    """The mutual coefficient M = k·√(p1·p2) of a coupling (p: each T-kind element's
    coefficient, an inductor's L)."""
    import math

    p1, p2 = (net.elements[n].p for n in el.coupled)
    return el.value * math.sqrt(p1 * p2)
