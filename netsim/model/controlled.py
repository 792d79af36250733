"""Controlled sources and couplings: elements whose law reads other parts of the network.

A source with `control: PROBE` and `gain: VALUE` in place of its waveform has the value
gain × PROBE(t), PROBE any across or through probe of the network in any domain (contract
extension A2); its kind becomes the controlled kind of its source kind
(`netsim.model.kinds.CONTROLLED`), its coefficient p the gain in SI, the gain's unit
converting the probe's unit into the source's. SPICE's E, G, H and F are the electrical
library's `vcvs`, `vccs`, `ccvs` and `cccs`: sources that only take a control.

A mutual inductance couples two inductors (SPICE's K): M = k·√(L1·L2).

The probe and the coupled elements may be named before they are defined, so both are
resolved once every element is read (`resolve`, on the elements the reader collected).
Messages about a control point at its `control:` or `gain:` value; for an element of a
part, at the part instance (the netlist's line, not the library's).
"""
from __future__ import annotations

import math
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


def key_error(et, key: str, spec, what: str):
    """The InputError for a key of the control syntax that type `et` does not take (a
    `control` on a displacement source, a `waveform` on a vcvs), or None for any other key
    (the reader's generic 'has no key' message then)."""
    if key in ("control", "gain") and et.kind in CONTROLLED and et.derivative:
        return InputError(f"{what}: a {et.name} is driven through its waveform's derivative"
                          " and cannot be controlled", spec.where(key), _instead(et))
    if not et.law and key in _law_keys(et.domain):
        art = "an" if et.name[:1] in "aeiou" else "a"
        return InputError(f"{what}: {art} {et.name} has no law (extension B1); laws are for "
                          + _law_types(et.domain), spec.where_key(key),
                          f"{art} {et.name} takes " + (f"its parameter '{et.param}'" if et.param else
                                                   ", ".join(n for n, _ in et.params) or
                                                   "a waveform"))
    if key == "waveform" and et.control:
        return InputError(f"{what}: a {et.name} is a controlled source and takes no"
                          " waveform; its value is gain × its control probe",
                          spec.where_key(key), f"write control: {_example(et)}, gain: VALUE,"
                          " or use an independent source for a waveform")
    return None


def _law_keys(domain: str) -> set:
    """The law keys of the types of `domain` (the library's data: a spring's ``force``)."""
    from .library import domains

    return {t.law for t in domains()[domain].types.values() if t.law}


def _law_types(domain: str) -> str:
    """The types of `domain` that take a law, with their key and variable, from the
    library: ``the translational spring (force: a law of x), damper (force: a law of v)``."""
    from .kinds import KINDS
    from .library import domains

    have = [t for t in domains()[domain].types.values() if t.law]
    return f"the {domain} " + ", ".join(f"{t.name} ({t.law}: a law of {KINDS[t.kind].law_of})"
                                         for t in have)


def _instead(et) -> str:
    """The hint for a source that cannot be controlled: the source of its domain and kind
    that can (a velocity source for a displacement source)."""
    from .library import element_types

    for other in element_types().values():
        if other.domain == et.domain and other.kind == et.kind and can_be_controlled(other) \
                and not other.control:
            return f"control a {other.name} instead"
    return "give it a waveform"


def _example(et) -> str:
    """A control probe to show in a message about a source of type `et` (SPICE's order for
    the electrical library's E, G, H, F)."""
    return "v(cp, cn) or i(Vsense)" if et.control else "v(node)"


def controlled(el, spec, what: str, prefix: str, port_map: dict):
    """Make `el` a controlled source from its `control:` and `gain:`: the probe's syntax
    is checked here, its targets (mapped into the part the element is in) and the gain's
    unit by `resolve`, once the network is read."""
    et = el.etype
    has_control, has_gain = "control" in spec, "gain" in spec
    at = spec.where("control") if has_control else spec.where("gain") if has_gain else spec.pos
    if "waveform" in spec:
        raise InputError(f"{what}: both 'waveform' and 'control'; a controlled source's value is"
                         " gain × its control probe, in place of a waveform", at,
                         "remove the waveform, or control and gain")
    if not has_control or not has_gain:
        if has_control or has_gain:
            given, missing = ("control", "gain") if has_control else ("gain", "control")
            msg = f"{what}: '{given}' without '{missing}'"
        else:
            msg = f"{what}: a {et.name} needs 'control' and 'gain'"
        raise InputError(msg + " (its value is gain × the control probe)", at,
                         f"write control: {_example(et)}, gain: VALUE (in {et.unit} per the"
                         " probe's unit)")
    try:
        ref = parse_probe(spec["control"])
    except ValueError as exc:
        raise InputError(f"{what} control: {exc}", at) from None
    if ref.letter not in "vf":
        raise InputError(f"{what} control: '{ref.text}' is not an across or through probe",
                         at, "write v(node), v(a, b), f(element) or i(element)")
    if prefix:                     # inside a part: its nodes and elements, its ports mapped
        if ref.letter == "f":
            targets = (f"{prefix}{ref.targets[0]}",)
        else:
            targets = tuple(n if n == GROUND else port_map.get(n, f"{prefix}{n}")
                            for n in ref.targets)
        ref = replace(ref, targets=targets)
    el.etype = _controlled_type(et)
    el.control = ref                # a ProbeRef until `resolve` makes it a Probe
    el.waveform = None


def resolve(net, elements):
    """Resolve each controlled source's probe and gain, and each coupling's elements, of
    `elements` (those the reader collected), now that the network is complete."""
    couplings = []
    for el in elements:
        if isinstance(el.control, ProbeRef):
            _resolve_control(net, el)
        elif el.coupled:
            _couple(net, el)
            couplings.append(el)
    if couplings:
        _check_energy(net, couplings)


def _resolve_control(net, el):
    """The control's Probe (its targets exist, in the domain its symbol names) and the gain
    in SI, its unit the source's over the probe's."""
    from ..read.values import Values
    from .analyses import resolve_ref

    ref = el.control
    try:
        probe = resolve_ref(net, ref, net.where_element(el, "control"))
    except InputError as exc:
        message = exc.message.removeprefix(f"probe {ref.text}: ")
        raise InputError(f"element {el.name} control {ref.text}: {message}", exc.pos,
                         exc.hint) from None
    src = el.etype.unit
    unit = gain_unit(src, probe.unit)
    pos = net.where_element(el, "gain")
    try:
        gain = Values(el.env, net.warnings).si(el.raw["gain"], pos, f"element {el.name} gain",
                                               unit)
    except InputError as exc:
        raise InputError(exc.message, exc.pos, exc.hint or
                         f"the gain turns {probe.text} ({probe.unit}) into the {el.etype.name}'s"
                         f" {src}" + ("" if unit else ": a plain number")) from None
    el.control = probe
    el.value = gain


def _factors(unit: str) -> tuple:
    """A unit's factors above and below the line ("N*s/m" -> (["N", "s"], ["m"])), for the
    simple products and quotients of the library's units."""
    num, _, den = unit.partition("/")
    up = [f for f in num.split("*") if f.strip() not in ("", "1")]
    down = [f for d in den.split("/") for f in d.strip("()").split("*") if f.strip()] if den else []
    return [f.strip() for f in up], [f.strip() for f in down]


def gain_unit(source: str, probe: str) -> str:
    """The unit of a gain that turns a probe's value into a source's: source / probe,
    simplified ("N" over "m/s" -> "N*s/m"; "V" over "V" -> "", a plain number)."""
    s_up, s_down = _factors(source)
    p_up, p_down = _factors(probe)
    up, down = s_up + p_down, s_down + p_up
    for f in list(up):
        if f in down:
            up.remove(f)
            down.remove(f)
    if not down:
        return "*".join(up)
    below = down[0] if len(down) == 1 else "(" + "*".join(down) + ")"
    return ("*".join(up) or "1") + "/" + below


def coupling(full: str, spec, et, pos, vals, prefix: str):
    """An element that couples others (a mutual inductance) as read: its `inductors:`
    named (checked by `resolve` once all elements are read), its coefficient k with
    0 < |k| <= 1."""
    from .network import Element

    key = et.couples
    raw = spec.get(key)
    if not isinstance(raw, list) or len(raw) != 2 \
            or not all(type(n) in (str, int) for n in raw):
        raise InputError(f"element {full}: '{key}' must name two elements, as [L1, L2]",
                         spec.where(key) if key in spec else spec.pos)
    if et.param not in spec:
        raise InputError(f"element {full}: missing parameter '{et.param}' (0 < |{et.param}|"
                         " <= 1)", spec.pos)
    k = vals.si(spec[et.param], spec.where(et.param), f"element {full} {et.param}", et.unit)
    if not 0 < abs(k) <= 1:
        raise InputError(f"element {full} {et.param}: the coupling coefficient must be"
                         f" 0 < |{et.param}| <= 1, got {k:g}", spec.where(et.param),
                         f"{et.param} = 0 couples nothing: remove the element" if k == 0 else
                         f"|{et.param}| = 1 is the ideal coupling; beyond it the pair would"
                         " store negative energy")
    el = Element(full, et, (), pos, k, raw=spec, in_part=bool(prefix))
    el.coupled = tuple(f"{prefix}{n}" for n in raw)
    return el


def _couple(net, el):
    """The two inductors a mutual inductance couples: existing T-kind elements of its
    domain, two different ones (its M = k·√(L1·L2): `mutual`). Errors at the name in its
    list (or, in a part, at the instance)."""
    key = el.etype.couples
    names = el.coupled

    def where(i):
        return net.where_element(el) if el.in_part else el.raw[key].where(i)

    if names[0] == names[1]:
        raise InputError(f"element {el.name}: it couples '{names[0]}' with itself", where(1),
                         "name two different inductors")
    for i, name in enumerate(names):
        other = net.elements.get(name)
        if other is None:
            from .analyses import did_you_mean

            raise InputError(f"element {el.name}: no element '{name}' to couple", where(i),
                             did_you_mean(name, [n for n, e in net.elements.items()
                                                 if e.kind == T and e.domain == el.domain],
                                          "inductors"))
        if other.kind != T or other.domain != el.domain:
            raise InputError(f"element {el.name}: '{name}' is a {other.etype.name}; a"
                             f" {el.etype.name} couples two inductors", where(i))


def mutual(net, el) -> float:
    """The mutual coefficient M = k·√(p1·p2) of a coupling (p: each T-kind element's
    coefficient, an inductor's L)."""
    p1, p2 = (net.elements[n].p for n in el.coupled)
    return el.value * math.sqrt(p1 * p2)


def _check_energy(net, couplings):
    """Each pair coupled once, and each group of inductors joined by couplings storing
    positive energy: its inductance matrix (L on the diagonal, M = k·√(Li·Lj) off it) not
    indefinite. A pair alone is so for |k| <= 1; three or more may not be (k12 = k13 = k23 =
    −0.9), and such a network has no physical meaning: an input error at the last coupling's k."""
    pairs, group = {}, {}
    for el in couplings:
        key = frozenset(el.coupled)
        if key in pairs:
            raise InputError(f"element {el.name}: {' and '.join(el.coupled)} are coupled already,"
                             f" by {pairs[key].name}", net.where_element(el, el.etype.couples),
                             "give one coupling per pair of inductors")
        pairs[key] = el
        a, b = (group.setdefault(n, {n}) for n in el.coupled)
        if a is not b:
            a |= b
            for n in b:
                group[n] = a
    seen = set()
    for members in group.values():
        if len(members) < 3 or id(members) in seen:
            continue
        seen.add(id(members))
        _check_group(net, sorted(members), [el for el in couplings if el.coupled[0] in members])


def _check_group(net, names, couplings):
    """The inductance matrix of the inductors `names`, coupled by `couplings`, not indefinite."""
    import numpy as np

    ix = {n: i for i, n in enumerate(names)}
    L = np.diag([net.elements[n].p for n in names])
    for el in couplings:
        i, j = (ix[n] for n in el.coupled)
        L[i, j] = L[j, i] = mutual(net, el)
    if np.linalg.eigvalsh(L).min() < -1e-12 * np.abs(L).max():
        last = couplings[-1]
        raise InputError(f"element {last.name} {last.etype.param}: the couplings"
                         f" {', '.join(el.name for el in couplings)} make the inductance matrix of"
                         f" {', '.join(names)} indefinite (it would store negative energy)",
                         net.where_element(last, last.etype.param),
                         "lower the coupling coefficients' magnitudes")
