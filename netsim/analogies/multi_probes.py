"""The probes of a multi-domain analog (`netsim.analogies.multi`): which analog probe measures
what a source probe measures, the controls of controlled sources and the initial state
mapped the same way, and a converted source's waveform.

A probe of an unconverted domain, or of a domain converted by mobility, keeps its nodes
(an across) or names its element's analog (a through, `i(...)`). Under impedance a through
becomes the across of its branch's ends in the planar dual, and a node's across the through
of the analog of an element across that node (an across store first, then a passive, a
source, a coupler port), as `netsim.analogies.dual` pairs them in one domain.
"""
from __future__ import annotations

from ..errors import InputError
from ..model.kinds import KINDS, A, D, T
from ..model.library import domains
from ..model.probes import GROUND
from .tables import converted_waveform, number_text, ratio_text, units_text

ELECTRICAL = "electrical"


def pair_all(d) -> None:
    """Map every control, probe and initial value of the source into the analog (in place)."""
    d._locked = set()
    for ae in d.elements:
        if ae.control_of is not None:
            _map_control(d, ae)
    used = set()
    for pr in d.source.probes:
        text = _distinct(analog_probe(d, pr), used)
        if text is None:
            d.unpaired.append(pr.text)
        else:
            d.probe_map[pr.text] = text
            used.add(text)
    tr = d.source.analyses.get("transient")
    x0 = {}
    for pr, val, pos in (tr.initial if tr is not None else []):
        if d.analogy == "impedance" and d.converted(pr.domain) and pr.ref.is_node \
                and pr.ref.letter == "x" and len(pr.ref.targets) == 1:
            x0[pr.ref.targets[0]] = val
            continue
        text = analog_probe(d, pr)
        if text is None:
            raise InputError(f"initial {pr.text}: netsim cannot set its {d.analogy} analog", pos)
        pm = d.port_map(pr.domain)
        d.initial[text] = val * (pm.cf if _through_like(pr) else pm.cx)
    if x0:
        _preload(d, x0)


def _preload(d, x0) -> None:
    """Initial displacements (angles, ...) under impedance: each T-kind element they stretch
    starts with its through (x0(p) − x0(n)) / p, the across of its dual; each x probe of a
    displaced node starts at its x0 (an offset of the dual's integral)."""
    for name, el in d.source.elements.items():
        if el.kind == T and d.converted(el.etype.domain) and set(el.nodes) & set(x0):
            a, b = d.ends[name]
            key = _nodes("v", (a, b))
            f0 = (x0.get(el.nodes[0], 0.0) - x0.get(el.nodes[1], 0.0)) / el.p
            d.initial[key] = d.initial.get(key, 0.0) + f0 * d.port_map(el.etype.domain).cf
    for pr in d.source.probes:
        t = pr.ref.targets
        text = d.probe_map.get(pr.text)
        if pr.ref.is_node and pr.ref.letter == "x" and text and d.converted(pr.domain):
            off = x0.get(t[0], 0.0) - (x0.get(t[1], 0.0) if len(t) == 2 else 0.0)
            if off:
                d.initial[text] = off


def _distinct(text, used):
    """`text`, or the same probe written another way when another source probe already pairs
    with it (two springs in series have one torque: their duals one across): `v(a)` as
    `v(a,ground)`; None when there is no other way."""
    if text is None or text not in used:
        return text
    letter, _, rest = text.partition("(")
    nodes = rest[:-1].split(",")
    if len(nodes) == 1 and letter in "vxa" and f"{letter}({nodes[0]},{GROUND})" not in used:
        return f"{letter}({nodes[0]},{GROUND})"
    if len(nodes) == 2 and nodes[1] == GROUND and f"{letter}({nodes[0]})" not in used:
        return f"{letter}({nodes[0]})"
    return None


def _through_like(pr) -> bool:
    return pr.ref.letter == "f" or bool(pr.ref.element)


def _by_name(d, name):
    return next(ae for ae in d.elements if ae.name == name)


def analog_probe(d, pr):
    """The analog probe's text for source probe `pr` (a resolved Probe), or None."""
    ref = pr.ref
    swap = d.converted(pr.domain) and d.analogy == "impedance"
    th = domains()[ELECTRICAL].through["symbol"]
    if ref.is_node:
        if not swap:
            return _nodes(ref.letter, ref.targets)
        want = tuple(ref.targets) if len(ref.targets) == 2 else (ref.targets[0], GROUND)
        found = _across_branch(d, pr.domain, want)
        if found is None:
            return None
        return f"{th if ref.letter == 'v' else ref.letter}({found})"
    name = ref.targets[0]
    branch = name if ref.port is None else f"{name}.{'ab'[ref.port]}"
    if not swap:
        el_name, suffix = d.branch[branch]
        return f"{th if ref.letter == 'f' else ref.letter}({el_name}{suffix})"
    return _nodes("v" if ref.letter == "f" else ref.letter, d.ends[branch])


def _nodes(letter: str, targets) -> str:
    targets = tuple(targets)
    if len(targets) == 2 and targets[1] == GROUND:
        targets = targets[:1]
    return f"{letter}({','.join(targets)})"


def _across_branch(d, domain, want):
    """The analog (element name and port suffix) whose through is the source's across
    `want`, turning a passive analog round if it must (its law does not care)."""
    groups = ((A,), (T, D), None, "port")
    found = branches(d, domain)
    for group in groups:
        for name, nodes, el, k in found:
            if not _in_group(el, k, group) or tuple(nodes) not in (want, want[::-1]):
                continue
            an, suffix = d.branch[name]
            ae = _by_name(d, an)
            natural = suffix or tuple(ae.nodes) == tuple(d.ends[name])
            if tuple(nodes) == want and natural:
                d._locked.add(an)
                return an + suffix
            if (tuple(nodes) == want[::-1] and not suffix and k is None and natural
                    and KINDS[el.kind].passive and an not in d._locked):
                ae.nodes = tuple(ae.nodes)[::-1]
                d._locked.add(an)
                return an
    return None


def branches(d, domain):
    """(name, nodes, element, port index) of every branch of one domain's sub-network."""
    out = []
    for el in d.source.elements.values():
        if KINDS[el.kind].coupler:
            out += [(f"{el.name}.{'ab'[k]}", p.nodes, el, k) for k, p in enumerate(el.ports)
                    if p.domain == domain]
        elif el.ports and el.etype.domain == domain:
            out.append((el.name, el.nodes[:2], el, None))
    return out


def _in_group(el, k, group) -> bool:
    if group == "port":
        return k is not None
    if k is not None:
        return False
    if group is None:
        return not KINDS[el.kind].passive
    return el.kind in group


def _map_control(d, ae) -> None:
    """A controlled source's control mapped to the analog probe, its gain to the analog's
    units: gain' = gain · k_out / k_control, k the SI factor of each quantity."""
    pr = ae.control_of
    if pr.ref.letter not in "vf" or pr.ref.element:
        raise InputError(f"element {ae.name}: the dual of a control {pr.text} is not supported",
                         pr.pos, "control by an across (v) or a through (f/i) probe")
    text = analog_probe(d, pr)
    if text is None:
        raise InputError(f"control {pr.text}: no single probe of the {d.analogy} analog measures it",
                         pr.pos, "use --analogy mobility")
    el, k_out, out_unit, _src_unit = ae.gain
    pm = d.port_map(pr.domain)
    through = pr.ref.letter == "f"
    k_c = pm.cf if through else pm.cx
    if d.converted(pr.domain):
        var = "through" if through != (d.analogy == "impedance") else "across"
        e_unit = getattr(domains()[ELECTRICAL], var)["unit"]
    else:
        e_unit = pr.unit
    ae.fields["control"] = text
    ae.fields["gain"] = f"{number_text(el.value * k_out / k_c)} {units_text([out_unit], [e_unit])}".strip()


def waveform(el, row: dict, analogy: str, S: float, analog_unit: str):
    """The analog source's waveform: the same shape, its signal (the row's `signal`, across
    or through of the element's domain) times 1 (across) or 1/S (through), in analog units;
    a source driven by its waveform's derivative (an angle) keeps that derivative."""
    from ..read.expr import evaluate
    from ..read.values import Values
    from .tables import value_of as _qtext
    from .yamltext import quantity_text

    et = el.etype
    if el.in_part:
        raise InputError(f"element {el.name}: the dual of a source inside a part is not supported yet",
                         el.pos, "write the source at the top level of the netlist")
    x_unit = getattr(domains()[et.domain], row["signal"])["unit"]
    k = 1.0 if row["signal"] == "across" else 1.0 / S
    conv = f"{number_text(k)} {ratio_text(analog_unit, x_unit)}"
    raw = el.raw["waveform"]
    d_add = row.get("derivative", 0)
    if not isinstance(raw, dict):
        if d_add:
            raise InputError(f"element {el.name}: a constant {et.unit} source has no dual source", el.pos)
        text = _qtext(el, raw, et.unit)
        try:
            evaluate(f"({text}) * {conv}", dict(el.env))
        except Exception:       # an offset unit (degC) does not multiply: its value in SI
            text = quantity_text(Values(el.env).quantity(raw, el.pos, el.name).to_base_units())
        return f"({text}) * {conv}"
    return converted_waveform(el, raw, conv, d_add)
