"""`netsim dual` of a network of several domains (contract extension A3): every converted
domain becomes electrical at its own scale, couplers become the two-ports or the controlled
sources their laws give in the analog, the other domains are copied as they are.

Mobility keeps each converted domain's topology; impedance replaces each converted domain's
sub-network by its planar dual (`netsim.analogies.planar`), a coupler port being a branch of
it. Which type maps to which, with its value rule, is `components/analogies.yaml`
(`netsim.analogies.tables.domain_rows`); what a coupler becomes, `netsim.analogies.coupler_dual`;
how probes pair, `netsim.analogies.multi_probes`; the text, `netsim.analogies.multi_write`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

from ..errors import InputError
from ..model.kinds import KINDS, TRANSFORMER
from ..model.library import couplers, domains, element_types
from ..model.probes import GROUND
from .coupler_dual import PortMap, relation
from .multi_probes import branches as _branches, pair_all, waveform
from .tables import domain_rows, element_name, number_text, sides, units_text, value_text
from .tables import value_of as _qtext
from .law_dual import base_kind, is_law, law_field, law_row, parameter_text, refuse

ELECTRICAL = "electrical"


@dataclass
class AnalogElement:
    """One element of the analog: name, type, nodes and its other fields as YAML-ready values
    (`text` fields are expressions, written quoted), and the source element it stands for."""

    name: str
    type: str
    nodes: tuple
    fields: dict = field(default_factory=dict)
    origin: str = ""
    control_of: object = None       # the source's control Probe, mapped when probes are paired
    gain: tuple = None              # (source element, SI factor of its output, analog unit, its unit)


@dataclass
class MultiDual:
    """The analog of a network of several domains, ready to be written."""

    source: object
    analogy: str
    scales: dict                                    # converted domain -> its scale S
    elements: list = field(default_factory=list)
    branch: dict = field(default_factory=dict)      # source branch (E or M.a) -> (analog element, port suffix)
    ends: dict = field(default_factory=dict)        # source branch -> analog nodes of its port
    faces: dict = field(default_factory=dict)       # analog node -> source branches around it
    probe_map: dict = field(default_factory=dict)   # source probe text -> analog probe text
    initial: dict = field(default_factory=dict)     # analog probe -> SI value
    unpaired: list = field(default_factory=list)

    @property
    def scale(self):
        """The one scale of every converted domain, or the mapping when they differ."""
        vals = set(self.scales.values())
        return vals.pop() if len(vals) == 1 else dict(self.scales)

    def converted(self, domain: str) -> bool:
        return domain in self.scales

    def port_map(self, domain: str) -> PortMap:
        """How a quantity of `domain` maps (SI factors of across and through, swapped or not)."""
        if domain not in self.scales:
            return PortMap()
        return PortMap(self.analogy == "impedance", 1.0, 1.0 / self.scales[domain])


def needs_multi(net, scale, only) -> bool:
    """Whether `net` needs this module (several domains, couplers, controlled sources, a
    domain other than translational and electrical, per-domain scales or --domains), or is
    one of today's one-domain networks that `netsim.analogies.dual` writes as it always did."""
    doms = set(net.node_domain.values())
    special = any(el.etype.ports and len(el.etype.ports) != 1 or el.control is not None
                  or KINDS[el.kind].couples for el in net.elements.values())
    return (special or len(doms) != 1 or not doms <= set(sides("mobility"))
            or isinstance(scale, dict) or only is not None)


def scales_for(net, scale, only) -> dict:
    """Converted domain -> scale: every non-electrical domain of `net` (or those in `only`),
    each at `scale` (a number, or a mapping domain -> S whose "*" is the default)."""
    present = [d for d in dict.fromkeys(net.node_domain.values()) if d != ELECTRICAL]
    for el in net.elements.values():
        present += [p.domain for p in el.ports if p.domain != ELECTRICAL and p.domain not in present]
    if only is not None:
        for d in only:
            if d not in present:
                raise InputError(f"dual --domains: {net.name} has no {d} domain", net.where(),
                                 f"its domains: {', '.join(present) or 'electrical only'}")
        present = [d for d in present if d in only]
    table = scale if isinstance(scale, dict) else {"*": scale}
    for d in table:
        if d != "*" and d not in present:
            raise InputError(f"dual --scale {d}=...: {d} is not a converted domain of {net.name}",
                             net.where(), f"converted: {', '.join(present) or 'none'}")
    if not present:
        raise InputError(f"dual: {net.name} has no domain to convert into electrical", net.where(),
                         "use --to DOMAIN to convert an electrical network")
    return {d: float(table.get(d, table.get("*", 1.0))) for d in present}


def build_multi(net, analogy: str, scale, only=None) -> MultiDual:
    """The analog of `net`: each converted domain electrical at its scale (see the module)."""
    d = MultiDual(net, analogy, scales_for(net, scale, only))
    refuse(net, analogy, set(d.scales))
    _lay_out(d)
    taken = {n for n, el in net.elements.items() if not _touches_converted(d, el)}
    for el in net.elements.values():
        if KINDS[el.kind].coupler:
            _coupler(d, el, taken)
        elif KINDS[el.kind].couples or not d.converted(el.etype.domain):
            _copy(d, el)
        else:
            _one_port(d, el, taken)
    pair_all(d)
    return d


def _touches_converted(d, el) -> bool:
    return any(d.converted(p.domain) for p in el.ports)


def _lay_out(d):
    """The analog nodes of every branch: its own nodes (mobility, unconverted domains), or the
    faces of its domain's planar dual (impedance), named DOMAIN_m1, DOMAIN_m2, ..."""
    net = d.source
    for el in net.elements.values():
        for k, p in enumerate(el.ports):
            d.ends[f"{el.name}.{'ab'[k]}" if len(el.ports) == 2 else el.name] = p.nodes
    if d.analogy != "impedance":
        return
    from .planar import face_nodes

    for domain in d.scales:
        branches = _branches(d, domain)
        if not branches:
            continue
        view = SimpleNamespace(
            name=f"the {domain} part of {net.name}", where=net.where,
            elements={n: SimpleNamespace(nodes=tuple(nodes), pos=el.pos, etype=el.etype)
                      for n, nodes, el, _ in branches})
        prefix = f"{domain}_m"
        while any(str(n).startswith(prefix) for n in net.nodes):
            prefix = "_" + prefix
        ends, faces = face_nodes(view, {}, grounded=(), prefix=prefix)
        d.ends.update(ends)
        d.faces.update({k: v for k, v in faces.items() if k != "ground"})


def _copy(d, el):
    """An element of an unconverted domain, as the netlist wrote it (its control mapped
    when it reads a converted domain)."""
    if el.in_part:
        raise InputError(f"element {el.name}: an element of a part in a domain that is not"
                         " converted cannot be copied into the analog yet", el.pos,
                         "convert its domain too (--domains), or write the part's elements out")
    fields = {k: v for k, v in el.raw.items() if k not in ("type", "nodes")}
    ae = AnalogElement(el.name, el.etype.name, tuple(el.raw.get("nodes") or ()), fields,
                       origin=f"{el.name} (as it is)")
    if el.control is not None and d.converted(el.control.domain):
        ae.origin = f"{el.name} (its control mapped)"
        _controlled(d, ae, el, el.etype.unit, 1.0)
    d.elements.append(ae)
    d.branch[el.name] = (el.name, "")
    if len(el.ports) == 2:
        for k in range(2):
            d.branch[f"{el.name}.{'ab'[k]}"] = (el.name, f".{'ab'[k]}")


def _one_port(d, el, taken):
    """A passive element or a source of a converted domain: its row's electrical type."""
    dom = el.etype.domain
    rows = domain_rows(d.analogy, dom)
    new_type, row = rows.get(el.etype.name) or (   # a word model's law: its law's row
        law_row(rows, el) if el.law is not None else (None, None))
    if new_type is None:
        raise InputError(f"element {el.name}: {el.etype.name} has no {d.analogy} analog", el.pos,
                         "components/analogies.yaml lists the types of each domain's rows")
    nt = element_types()[new_type]
    name = element_name(el.name, new_type, taken)
    ae = AnalogElement(name, new_type, tuple(d.ends[el.name]), origin=f"{el.name} ({el.etype.name})")
    S = d.scales[dom]
    if el.etype.param or is_law(el):
        kind = base_kind(el)
        want = KINDS[kind].analog_of(d.analogy)
        if nt.kind != want:
            raise InputError(f"element {el.name}: the {d.analogy} table maps {el.etype.name}"
                             f" ({kind}) to {new_type} ({nt.kind}), but the analog of a"
                             f" {kind} kind is {want}", el.pos, "correct components/analogies.yaml")
        if is_law(el) and d.analogy == "mobility":
            key, text = law_field(el, new_type, S, True)
            ae.fields[key] = text
        else:
            x = parameter_text(el, _qtext)
            ae.fields[nt.param] = value_text(row["value"], x, S, el.etype.unit, nt.unit)
    elif el.control is not None:
        _controlled(d, ae, el, nt.unit, 1.0 / S if row["signal"] == "through" else 1.0)
    else:
        ae.fields["waveform"] = waveform(el, row, d.analogy, S, nt.unit)
    d.elements.append(ae)
    d.branch[el.name] = (name, "")


def _controlled(d, ae, el, analog_unit: str, k_out: float):
    """A controlled source's gain and control, kept to be mapped with the probes: the gain
    times k_out (the output's SI factor) over the control's factor, in analog units."""
    ae.fields.pop("control", None)
    ae.fields.pop("gain", None)
    ae.control_of = el.control
    ae.gain = (el, k_out, analog_unit, el.etype.unit)


def _coupler(d, el, taken):
    """A transformer or gyrator: unchanged when neither port is converted, else the ideal
    two-port of its analog laws, or the pair of controlled sources they are."""
    a, b = el.ports
    if not (d.converted(a.domain) or d.converted(b.domain)):
        return _copy(d, el)
    rel = relation(el.kind, d.port_map(a.domain), d.port_map(b.domain))
    et = el.etype
    raw = el.raw[et.param]
    if et.unit:
        P = f"({_qtext(el, raw, et.unit)}) / (1 {units_text([et.unit], [])})"
    else:
        P = str(raw) if isinstance(raw, str) else number_text(float(raw))
    if et.reciprocal:
        P = f"1 / ({P})"
    na, nb = tuple(d.ends[f"{el.name}.a"]), tuple(d.ends[f"{el.name}.b"])
    origin = f"{el.name} ({et.name})"
    doms = [ELECTRICAL if d.converted(p.domain) else p.domain for p in (a, b)]
    kept = [t for t, ct in couplers().items() if ct.kind == rel.shape
            and [pt.domain for pt in ct.ports] == doms]
    if rel.ideal and kept:
        ct = couplers()[kept[0]]
        name = element_name(el.name, kept[0], taken)
        c, k = rel.m1
        if ct.reciprocal:               # its parameter is 1/constant (a gyrator's r = 1/g)
            c, k = 1.0 / c, -k
        value = mono_text((c, k), P)
        if ct.unit:
            value = f"{_paren(value)} * 1 {units_text([ct.unit], [])}"
        d.elements.append(AnalogElement(name, kept[0], na + nb, {ct.param: value}, origin))
        d.branch[f"{el.name}.a"], d.branch[f"{el.name}.b"] = (name, ".a"), (name, ".b")
        return
    _source_pair(d, el, rel, P, (na, nb), doms, taken,
                 "its ports are at different scales" if kept else
                 f"no {rel.shape} type joins {doms[0]} and {doms[1]}")


def _source_pair(d, el, rel, P, nodes, doms, taken, why):
    """The controlled sources a coupler's analog laws are: transformer shape, an across
    source at port a controlled by port b's across and a through source at port b controlled
    by port a's through; gyrator shape, two through sources each controlled by the other
    port's across. Each source is of its port's analog domain."""
    def source(domain, kind):
        return next(t for t, st in element_types().items() if st.domain == domain
                    and st.kind == kind and not st.control and not st.derivative)

    first = "across_source" if rel.shape == TRANSFORMER else "through_source"
    kinds = (first, "through_source")
    names = [element_name(f"{el.name}.{p}", source(doms[k], kinds[k]), taken)
             for k, p in enumerate("ab")]
    controls = ((_v(nodes[1]), 1, "across"),
                (f"i({names[0]})", 0, "through") if rel.shape == TRANSFORMER
                else (_v(nodes[0]), 0, "across"))
    for k, (ctrl, other, cvar), m in zip(range(2), controls, (rel.m1, rel.m2)):
        mine = domains()[doms[k]]
        out_unit = (mine.across if kinds[k] == "across_source" else mine.through)["unit"]
        unit = units_text([out_unit], [getattr(domains()[doms[other]], cvar)["unit"]])
        gain = mono_text(m, P) + (f" * 1 {unit}" if unit else "")
        d.elements.append(AnalogElement(
            names[k], source(doms[k], kinds[k]), nodes[k], {"control": ctrl, "gain": gain},
            f"{el.name} ({el.etype.name}) port {'ab'[k]}, a controlled source ({why})"))
    d.branch[f"{el.name}.a"], d.branch[f"{el.name}.b"] = (names[0], ""), (names[1], "")


def _v(nodes) -> str:
    """The across probe of a node pair."""
    p, n = nodes
    return f"v({p})" if n == GROUND else f"v({p},{n})"


def mono_text(m: tuple, P: str) -> str:
    """The text of c·P^k for the monomial m = (c, k) of a coupler's analog law."""
    c, k = m
    if k == 0:
        return number_text(c)
    head = "" if c == 1 else "-" if c == -1 else f"{number_text(c)} * "
    return f"{head}{_paren(P)}" if k == 1 else f"{number_text(c)} / {_paren(P)}"


def _paren(text: str) -> str:
    """`text` in parentheses unless it is one word or number."""
    return text if text.replace("_", "").replace(".", "").isalnum() else f"({text})"
