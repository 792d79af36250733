"""`netsim dual`: the analogous network of the other domain, written as a normal netlist.

Mobility keeps the topology and maps kind to kind. Impedance swaps A and T kinds and
replaces the topology by its planar dual: each mesh (face of a planar embedding, found
with networkx) becomes a node, one face becomes ground, and each element joins the two
faces it separates. Through an element, the dual's through variable is the original's
across difference and vice versa, so probes pair one to one; the generated netlist says
`analog_of`, `map` and `scale`, and `netsim compare` needs nothing more.

Which type maps to which, and the units of the factors written, come from the library
(`netsim.analogies.tables`); the text that reads back exactly from `netsim.analogies.yamltext`.
Laws (extension B4) map to their analog type's law under mobility, and what has no analog
(switched elements; nonlinear laws under impedance) is refused: `netsim.analogies.law_dual`.
"""
from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass, field

from ..errors import InputError
from ..model.kinds import ACROSS_STORE, KINDS, SOURCES, THROUGH_STORE, A, D, T
from ..model.library import analogies, domains, element_types
from ..model.probes import GROUND
from .tables import (converted_waveform, derived_row, element_name, factor_text, number_text, rows, scale_texts,
                     sides, unit_text)
from .tables import value_of as _qtext
from .law_dual import base_kind, is_law, law_field, law_row, parameter_text, refuse
from .yamltext import flow, node_text, parameter_lines

@dataclass
class DualElement:
    """One element of the dual network, with the text of its value and where it came from."""

    name: str
    type: str
    nodes: tuple
    value: str | None = None        # text of the parameter value
    law: tuple | None = None        # (law key, law text): the analog of a law (extension B4)
    waveform: object = None         # YAML-ready waveform (text or dict)
    origin: str = ""


@dataclass
class Dual:
    """A dual network ready to be written."""

    source: object
    analogy: str
    scale: float
    domain: str
    elements: list = field(default_factory=list)
    probe_map: dict = field(default_factory=dict)   # source probe text -> dual probe text
    node_map: dict = field(default_factory=dict)    # dual node -> source node (mobility)
    elem_map: dict = field(default_factory=dict)    # dual element -> source element
    faces: dict = field(default_factory=dict)       # dual node -> source elements around it
    unpaired: list = field(default_factory=list)
    ends: dict = field(default_factory=dict)        # source element -> natural ends of its dual


def _value(el, dual_type: str, rule: str, S: float, mech_is_source: bool) -> str:
    """The dual element's value: divide (x / S, or x * S back) or invert (S / x)."""
    et, dt = el.etype, element_types()[dual_type]
    x = parameter_text(el, _qtext)
    if rule == "invert":
        inner = re.fullmatch(r"\(([^()]*) [^()]*\) / \((.*)\)", x)   # S / (S / X) is X
        if inner and float(inner.group(1)) == S:
            return inner.group(2)
        return f"({number_text(S)} {unit_text(dt.unit + '*' + et.unit)}) / ({x})"
    if mech_is_source:
        return f"({x}) / ({number_text(S)} {unit_text(et.unit + '/' + dt.unit)})"
    inner = re.fullmatch(rf"\((.*)\) / \(([^()]*) {re.escape(unit_text(dt.unit + '/' + et.unit))}\)", x)
    if inner and float(inner.group(2)) == S:                           # (X / S) * S is X
        return inner.group(1)
    return f"({x}) * ({number_text(S)} {unit_text(dt.unit + '/' + et.unit)})"


def _waveform(el, row: dict, analogy: str, S: float, to_elec: bool):
    """The dual source's waveform: the same shape, its signal converted into the other domain."""
    et = el.etype
    if el.in_part:
        raise InputError(f"element {el.name}: the dual of a source inside a part is not supported yet",
                         el.pos, "write the source at the top level of the netlist")
    conv = factor_text(analogy, row["signal"], S, to_elec)
    raw = el.raw["waveform"]
    d_add = row.get("derivative", 0) if to_elec else -row.get("derivative", 0) if _is_displacement(el) else 0
    if not isinstance(raw, dict):
        if d_add:
            raise InputError(f"element {el.name}: a constant displacement has no dual source", el.pos)
        return f"({_qtext(el, raw, et.unit)}) * {conv}"
    return converted_waveform(el, raw, conv, d_add)


def build(net, analogy: str = "mobility", scale=1.0, domains=None, to=None):
    """The dual of a loaded network under `analogy` (mobility or impedance), scale S.

    Parameters
    ----------
    net : Network
    analogy : str
        "mobility" or "impedance".
    scale : float or dict
        The impedance scale S, or a mapping domain -> S (its "*" the default of the others).
    domains : list of str, optional
        The domains to convert into electrical (default every non-electrical one).
    to : str, optional
        The domain an electrical network goes back to (today's one-domain dual).

    Returns
    -------
    Dual or MultiDual
        `netsim.analogies.multi`'s for several domains, couplers, controlled sources or a
        domain other than these two; today's one-domain networks as they always were.
    """
    from .multi import build_multi, needs_multi

    if isinstance(scale, dict) and (to is not None or not needs_multi(net, scale, domains)):
        scale = float(scale.get(to, scale.get("*", 1.0)))
    if to is None and needs_multi(net, scale, domains):
        return build_multi(net, analogy, scale, domains)
    if to is not None and set(net.node_domain.values()) != {sides(analogy)[1]}:
        raise InputError(f"dual --to {to}: only an electrical network is converted back",
                         net.where(), "without --to, every other domain is converted into electrical")
    if to is not None and to != sides(analogy)[0]:
        raise InputError(f"dual --to {to}: an electrical network goes back to"
                         f" {sides(analogy)[0]} only", net.where())
    refuse(net, analogy)
    doms = set(net.node_domain.values())
    if len(doms) != 1:
        raise InputError("dual: the netlist must have exactly one domain", net.where())
    dom = doms.pop()
    mech, elec = sides(analogy)
    if dom not in (mech, elec):
        raise InputError(f"dual: no analogy is defined for the {dom} domain", net.where())
    to_elec = dom == mech
    table = rows(analogy, dom)
    d = Dual(net, analogy, scale, elec if to_elec else mech)
    if analogy == "impedance":
        from .planar import face_nodes

        ends, d.faces = face_nodes(net, table)
    else:
        ends = {name: el.nodes for name, el in net.elements.items()}
    taken: set = set()
    for el in net.elements.values():
        new_type, row = table[el.etype.name] if el.etype.name in table else (None, None)
        if new_type is None and el.law is not None:     # a word model's law (a Shockley diode)
            new_type, row = law_row(table, el)
        if new_type is None:
            raise InputError(f"element {el.name}: {el.etype.name} has no {analogy} analog", el.pos)
        back = derived_row(analogy, el.etype.name) if not to_elec and _is_displacement(el) else None
        if back is not None:                    # a displacement source back to what it came from
            new_type, row = back
        _check_analog(el, new_type, analogy)
        name = element_name(el.name, new_type, taken)
        nodes = ends[el.name]
        de = DualElement(name, new_type, nodes, origin=f"{el.name} ({el.etype.name})")
        if is_law(el) and analogy == "mobility":
            de.law = law_field(el, new_type, scale, to_elec)
        elif el.etype.param:
            de.value = _value(el, new_type, row["value"], scale, to_elec)
        else:
            de.waveform = _waveform(el, row, analogy, scale, to_elec)
        if element_types()[new_type].grounded and GROUND not in de.nodes:
            raise InputError(f"element {el.name}: its dual {new_type} would join {nodes[0]} and"
                             f" {nodes[1]}, but a {new_type} is referenced to ground", el.pos,
                             f"no face of this circuit touches every {el.etype.name};"
                             " try --analogy mobility")
        if element_types()[new_type].grounded and de.nodes[0] == GROUND:
            de.nodes = (de.nodes[1], GROUND)
        d.elements.append(de)
        d.elem_map[name] = el.name
    if analogy == "mobility":
        d.node_map = {n: n for n in net.nodes}
    d.ends = ends
    _pair_probes(d, net, ends)
    return d


def _check_analog(el, new_type: str, analogy: str):
    """The analogy table (data) must map a type to one of its kind's analog kind (the kind
    table's): else the library is inconsistent, an InputError naming both types."""
    kind = base_kind(el)                        # a law's analog is of its passive kind's analog
    want = KINDS[kind].analog_of(analogy)
    got = element_types()[new_type].kind
    if got != want:
        raise InputError(f"element {el.name}: the {analogy} table maps {el.etype.name} ({kind})"
                         f" to {new_type} ({got}), but the analog of a {kind} kind is {want}",
                         el.pos, "correct components/analogies.yaml")


def _is_displacement(el) -> bool:
    """Whether an electrical source's waveform is a derivative of another (the dual of a
    displacement source, which goes back to one)."""
    raw = el.raw.get("waveform")
    return isinstance(raw, dict) and int(raw.get("derivative", 0)) >= 1 and raw.get("shape") != "constant"


def _pair_probes(d: Dual, net, ends):
    """Each probe of the source with the dual probe that measures the same thing."""
    inv = {v: k for k, v in d.elem_map.items()}
    if d.analogy == "mobility":
        for pr in net.probes:
            ref = pr.ref
            d.probe_map[pr.text] = (f"{_through(d)}({inv[ref.targets[0]]})" if ref.letter == "f"
                                    else pr.text)
        return
    duals = {n: de for n, de in zip(net.elements, d.elements)}
    locked: set = set()
    node_probes = [pr for pr in net.probes if pr.ref.is_node]
    for pr in node_probes:  # across of nodes <-> through of the dual of an element between them
        name = _across_element(net, duals, ends, pr.ref.targets, locked)
        if name is None:
            d.unpaired.append(pr.text)
            continue
        locked.add(name)
        d.probe_map[pr.text] = f"{_through(d) if pr.ref.letter == 'v' else pr.ref.letter}({inv[name]})"
    for pr in net.probes:   # through of E <-> across of E*, x(E), a(E) <-> x, a across E*
        if pr.ref.is_node:
            continue
        name = pr.ref.targets[0]
        a, b = ends[name]
        letter = "v" if pr.ref.letter == "f" else pr.ref.letter
        d.probe_map[pr.text] = f"{letter}({a},{b})" if b != GROUND else f"{letter}({a})"
    d.probe_map = {pr.text: d.probe_map[pr.text] for pr in net.probes if pr.text in d.probe_map}


def _across_element(net, duals, ends, targets, locked):
    """An element whose across is the probed difference, its dual oriented to carry it as +through.

    A passive dual may be turned round (its law does not care); a source or a mass may not.
    """
    want = tuple(targets) if len(targets) == 2 else (targets[0], GROUND)
    grounded = lambda n: element_types()[duals[n].type].grounded  # noqa: E731
    for kinds in ((A,), (T, D), SOURCES):
        for name, el in net.elements.items():
            if el.kind in kinds and el.nodes == want and duals[name].nodes == ends[name] \
                    and (name in locked or True):
                return name
        for name, el in net.elements.items():
            if el.kind in kinds and el.nodes == want[::-1] and name not in locked \
                    and KINDS[el.kind].passive and not grounded(name):
                duals[name].nodes = duals[name].nodes[::-1]      # turn the passive dual round
                return name
    return None


def _through(d: Dual) -> str:
    """The through probe letter of the dual's domain (i for current, f for force)."""
    return domains()[d.domain].through["symbol"]


def write(d: Dual, out_path: str | None) -> str:
    """The dual as netlist text (readable, commented)."""
    if not isinstance(d, Dual):
        from .multi_write import write_multi

        return write_multi(d, out_path)
    src = d.source
    base = os.path.dirname(os.path.abspath(out_path)) if out_path else os.getcwd()
    rel = os.path.relpath(os.path.abspath(src.file), base) if not src.file.startswith("<") else src.file
    table = analogies()[d.analogy]
    S = d.scale
    other = d.domain
    mech, elec = sides(d.analogy)
    L = [f"# {table['title']} of {src.name} ({rel}), written by `netsim dual`.",
         f"# Impedance scale S = {S:g}; each element says which element of {src.name} it stands for."]
    if d.faces:
        L.append("# Nodes are the meshes of the source network:")
        L += [f"#   {n}: inside {', '.join(v)}" for n, v in d.faces.items()]
    L += ["netsim: 1", f"name: {dual_name(src.name, d.analogy, S)}",
          f"title: {json.dumps(f'{src.title} — {d.analogy} analog', ensure_ascii=False)}",
          f"domain: {other}", f"analog_of: {json.dumps(rel)}"]
    L += parameter_lines(src)
    L.append("elements:")
    ptypes = element_types()
    for de in d.elements:
        et = ptypes[de.type]
        fields = [f"type: {de.type}", f"nodes: [{', '.join(node_text(n) for n in de.nodes)}]"]
        if de.law is not None:
            fields.append(f"{de.law[0]}: {json.dumps(de.law[1], ensure_ascii=False)}")
        elif de.value is not None:
            fields.append(f"{et.param}: {json.dumps(de.value)}")
        else:
            wave = de.waveform
            if isinstance(wave, dict) and wave.get("shape") == "table" and "file" in wave:
                wave = {**wave, "file": os.path.relpath(os.path.join(src.base_dir, str(wave["file"])), base)}
            fields.append(f"waveform: {flow(wave)}")
        L.append(f"  {de.name}: {{{', '.join(fields)}}}   # from {de.origin}")
    L.append("map:                        # this netlist's names -> the source's")
    if d.analogy == "mobility":
        L += [f"  {node_text(k)}: {node_text(v)}" for k, v in d.node_map.items()]
        L += [f"  {k}: {v}" for k, v in d.elem_map.items()]
    else:
        L += [f"  {json.dumps(v)}: {json.dumps(k)}" for k, v in d.probe_map.items()]
    # keyed by the kind of the *source's* probe, as the contract defines `scale`
    across, through = scale_texts(d.analogy, S, mech if other == elec else elec)
    L.append(f"scale: {{across: {across}, through: {through}}}   # this value x scale = {src.name}'s")
    tr = (src.doc.get("analyses") or {}).get("transient")
    if tr is not None:
        fields = {k: v for k, v in tr.items() if k != "initial"}
        init = _initial(d, src)
        if init:
            fields["initial"] = init
        L.append("analyses:")
        L.append(f"  transient: {flow(fields)}")
    L.append("probes:")
    L += [f"  - {json.dumps(v)}" for v in d.probe_map.values()]
    return "\n".join(L) + "\n"


def dual_name(name: str, analogy: str, scale: float) -> str:
    """The generated netlist's name: NAME_ANALOGY, and _sS when the scale is not the default 1
    (so the duals at two scales write two results): `rail2dof_mech_mobility_s100`; a mapping
    of per-domain scales names each scale that is not 1."""
    if isinstance(scale, dict):
        from .multi_write import dual_name_multi

        return dual_name_multi(name, analogy, {("s" if k == "*" else k): float(v)
                                               for k, v in scale.items()})
    if scale == 1:
        return f"{name}_{analogy}"
    short = f"{scale:g}"
    return f"{name}_{analogy}_s{short if float(short) == scale else repr(float(scale))}"


def _initial(d: Dual, src) -> dict:
    """The source's initial state in the dual's variables, as SI numbers (a bare number is SI)."""
    tr = src.analyses.get("transient")
    if tr is None or not tr.initial:
        return {}
    inv = {v: k for k, v in d.elem_map.items()}
    duals = {d.elem_map[de.name]: de for de in d.elements}
    thr = 1 / d.scale if d.domain == sides(d.analogy)[1] else d.scale   # force <-> current/S
    out = {}

    def across(name, value):          # across of E* between its natural ends
        a, b = d.ends[name]
        key = f"v({a})" if b == GROUND else f"v({a},{b})"
        out[key] = out.get(key, 0.0) + value

    def through(name, value):         # through of E*, minding a dual turned round
        sign = 1.0 if duals[name].nodes == d.ends[name] else -1.0
        out[f"{_through(d)}({inv[name]})"] = sign * value

    x0 = {}
    for pr, val, pos in tr.initial:
        ref = pr.ref
        if d.analogy == "mobility":
            if ref.letter == "f" or ref.element:
                key = f"{_through(d) if ref.letter == 'f' else 'x'}({inv[ref.targets[0]]})"
                out[key] = val * thr
            else:
                out[pr.text] = val
            continue
        if ref.letter == "f":                       # a T-kind through: across of its dual
            across(ref.targets[0], val * thr)
        elif ref.letter == "v":                     # an A-kind across: through of its dual
            want = tuple(ref.targets) if len(ref.targets) == 2 else (ref.targets[0], GROUND)
            name = next(n for n, e in src.elements.items()
                        if KINDS[e.kind].state == ACROSS_STORE and set(e.nodes) == set(want))
            through(name, val if src.elements[name].nodes == want else -val)
        elif ref.letter == "x" and not ref.element:
            x0[ref.targets[0]] = val
        else:
            raise InputError(f"initial {pr.text}: netsim cannot set its impedance analog", pos)
    if x0:   # displacements / flux linkages pre-load T-kind elements and offset x probes
        for name, el in src.elements.items():
            if KINDS[el.kind].state == THROUGH_STORE and set(el.nodes) & set(x0):
                across(name, (x0.get(el.nodes[0], 0.0) - x0.get(el.nodes[1], 0.0)) / el.p * thr)
        for pr in src.probes:
            dual = d.probe_map.get(pr.text, "")
            if pr.ref.is_node and pr.ref.letter == "x" and dual.startswith("x("):
                t = pr.ref.targets
                off = x0.get(t[0], 0.0) - (x0.get(t[1], 0.0) if len(t) == 2 else 0.0)
                if off:
                    out[dual] = off
    return {k: v for k, v in out.items()}
