"""Whether the units of paired probes correspond: by name the same unit; through `analog_of`
the analog's unit times its `scale` entry, or, for a bare-number scale, the units of the
analogy (mobility or impedance, from the kind table) that explains more pairs.
"""
from __future__ import annotations

from ..model.kinds import KINDS, A
from .pairing import flat_domains, is_analog_of, plan, scale_units


ANALOGIES = tuple(name for name, _ in KINDS[A].analog)   # mobility, impedance: the kind table's


def _analog_unit(sp, domain: str, analogy: str) -> str:
    """The unit of the probe that stands for source probe `sp` in `domain` under `analogy`:
    mobility keeps the kind (velocity <-> voltage, force <-> current), impedance swaps it
    (velocity <-> current, force <-> voltage), each with its integral and rate."""
    from ..model.library import domains

    letter, element = sp.ref.letter, bool(sp.ref.element)
    if KINDS[A].analog_of(analogy) != A:       # the analogy swaps across and through
        if letter in "xa":
            element = not element
        else:
            letter = "v" if letter == "f" else "f"
    return domains()[domain].probe_unit(letter, element)


def unit_warnings(net_a, net_b, pairs) -> list:
    """Messages for the pairs of `plan` whose units do not correspond.

    Without `analog_of`, probes pair by name and their units must be the same (f(C1) in N
    is no partner of i(C1) in A). With it, the analog's value times its `scale` entry (the
    source probe's kind picks it: across or through) must have the source probe's unit; a
    scale given as a bare number (or none) stands for the units of the analogy, mobility
    (m/s <-> V, N <-> A) or impedance (m/s <-> A, N <-> V), whichever explains more pairs.
    """
    from ..read.units import parse_unit

    def dim(unit):
        return parse_unit(unit).dimensionality

    b_is_analog = is_analog_of(net_b, net_a)
    a_is_analog = not b_is_analog and is_analog_of(net_a, net_b)
    out = []
    if not (b_is_analog or a_is_analog):
        for pa, pb, _ in pairs:
            if dim(pa.unit) != dim(pb.unit):
                out.append(f"probe {pa.text} [{pa.unit}] of {net_a.name} is paired by name with"
                           f" {pb.text} [{pb.unit}] of {net_b.name}, but their units differ and"
                           f" nothing relates them (give {net_b.name} 'analog_of:', 'map:' and"
                           " 'scale:' if it is an analog)")
        return out
    analog, source = (net_b, net_a) if b_is_analog else (net_a, net_b)
    flat_for = flat_domains(source, analog)
    rows = []   # (source probe, analog probe, scale key, analogies that explain the pair)
    for pa, pb, _ in pairs:
        sp, ap = (pa, pb) if b_is_analog else (pb, pa)
        key = "through" if sp.ref.letter == "f" or sp.ref.element else "across"
        us = scale_units(analog, sp.domain, flat_for)[key]
        if us is not None:
            if dim(ap.unit) * us.dimensionality != dim(sp.unit):
                out.append(f"probe {sp.text} [{sp.unit}] of {source.name} is paired with"
                           f" {ap.text} [{ap.unit}] of {analog.name}, but {ap.unit} times"
                           f" scale {key} ({us:~}) is not {sp.unit}: their units do not correspond")
            continue
        if dim(ap.unit) == dim(sp.unit):
            continue
        fits = set() if sp.domain == ap.domain else {
            a for a in ANALOGIES if dim(_analog_unit(sp, ap.domain, a)) == dim(ap.unit)}
        rows.append((sp, ap, key, fits))
    if rows:
        best = max(ANALOGIES, key=lambda a: sum(a in r[3] for r in rows))
        for sp, ap, key, fits in rows:
            if best not in fits:
                want = _analog_unit(sp, ap.domain, best) if sp.domain != ap.domain else sp.unit
                out.append(f"probe {sp.text} [{sp.unit}] of {source.name} is paired with"
                           f" {ap.text} [{ap.unit}] of {analog.name}, but"
                           + (f" under the {best} analogy {sp.unit} stands for {want}"
                              if sp.domain != ap.domain else " the units differ")
                           + f" and scale {key} gives no unit: their units do not correspond")
    return out


def plan_units(net_a, net_b) -> list:
    """`unit_warnings` of the pairs that `plan` makes, without simulating."""
    return unit_warnings(net_a, net_b, plan(net_a, net_b)[0])
