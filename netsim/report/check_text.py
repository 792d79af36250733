"""The summary `netsim check` prints of a network (`text`) and its JSON form (`as_dict`).

What is written comes from `netsim.report.check.explain`: domains, nodes, the elements by
kind (under the kind's title in `netsim.model.kinds.KINDS`) with their values, the states,
the analyses, the probes and the parameters. Long lists are cut (`LIST_MAX`, `GROUP_MAX`):
a network of 10⁵ elements is summarised, not listed. Light: no numpy, pint or networkx.
"""
from __future__ import annotations

from ..model.kinds import KINDS
from .check_nonlinear import LAW_STATE, element_dict, law_states, mode_effects, value_text
from .si import fmt

LIST_MAX = 40   # names listed per line of `netsim check`; longer lists end "... (N more)"
GROUP_MAX = 20  # elements listed per kind


def _some(names) -> str:
    """The first LIST_MAX names, comma separated, and how many more there are."""
    names = list(names)
    more = len(names) - LIST_MAX
    return ", ".join(names[:LIST_MAX]) + (f", ... ({more} more)" if more > 0 else "")


def _elements_lines(net) -> list:
    """The elements, grouped by kind then type, with their values (the first GROUP_MAX
    of each kind: a 10⁵-element network is summarised, not listed)."""
    lines = []
    els = list(net.elements.values())
    wn = max(len(e.name) for e in els)
    wt = max(len(e.etype.name) for e in els)
    plain = [len(_connection(e)) for e in els if not KINDS[e.kind].coupler]
    titles = {}                   # kinds of one title (the two controlled sources) listed as one
    for kind, what in KINDS.items():
        titles.setdefault(what.title, []).append(kind)
    for kinds_ in titles.values():
        what = KINDS[kinds_[0]]
        group = [e for e in els if e.kind in kinds_]
        if not group:
            continue
        # couplers' port lists are long: aligned among themselves, not widening the rest
        wc = max([len(_connection(e)) for e in group] if what.coupler or not plain else plain)
        lines.append(f"  {what.title} ({len(group)}):")
        for e in group[:GROUP_MAX]:
            val = _value_text(e, net)
            conn = _connection(e)
            lines.append(f"    {e.name:<{wn}}  {e.etype.name:<{wt}}  {conn:<{wc}}  {val}")
        if len(group) > GROUP_MAX:
            lines.append(f"    ... ({len(group) - GROUP_MAX} more; `netsim check --json` lists them all)")
    return lines


def _connection(el) -> str:
    """Its nodes as ``p -> n``, port by port: a coupler's ports with their names and
    domains (``a (electrical): m2 -> ground, b (rotational): rotor -> ground``); a
    coupling's elements (``L1, L2``)."""
    nodes = el.nodes
    if el.coupled:
        return ", ".join(el.coupled)
    if KINDS[el.kind].coupler:
        return ", ".join(f"{pt.name} ({pt.domain}): {nodes[2 * k]} -> {nodes[2 * k + 1]}"
                         for k, pt in enumerate(el.etype.ports))
    return ", ".join(f"{nodes[k]} -> {nodes[k + 1]}" for k in range(0, len(nodes), 2))


def _value_text(el, net) -> str:
    """What `check` lists as an element's value: its parameter, a source's waveform, a
    controlled source's gain and control, a coupling's k and M."""
    nonlinear = value_text(el, net)
    if nonlinear is not None:
        return nonlinear
    if el.control is not None:
        return f"gain {gain_text(el)} \u00d7 {el.control.ref.text}"
    if el.coupled:
        return f"k {el.value:.4g}" + (f", M {fmt(m, 'H')}" if (m := mutual_m(el, net)) else "")
    return fmt(el.value, el.etype.unit) if el.etype.param else _wave_text(el)


def _factors(unit: str, sign: int, out: dict) -> None:
    """Add the exponents of an ASCII unit (``N*m``, ``m^3/s``, ``V*s/rad``) times `sign` to
    `out` (one ``/`` at most, as the library writes units)."""
    num, _, den = unit.partition("/")
    for part, s in ((num, sign), (den, -sign)):
        for f in filter(None, (x.strip("() ") for x in part.split("*"))):
            base, _, exp = f.partition("^")
            if base != "1":
                out[base] = out.get(base, 0) + s * (int(exp) if exp else 1)


def unit_ratio(top: str, bottom: str) -> str:
    """The ASCII unit top/bottom with common factors cancelled: a gain's unit from the
    source's unit and its control's (``N`` over ``m/s`` is ``N*s/m``; ``V`` over ``V`` is
    ``""``)."""
    exps = {}
    _factors(top, 1, exps)
    _factors(bottom, -1, exps)

    def side(items):
        return "*".join(b if e == 1 else f"{b}^{e}" for b, e in items)

    num = side((b, e) for b, e in exps.items() if e > 0)
    den = side((b, -e) for b, e in exps.items() if e < 0)
    if not den:
        return num
    return f"{num or '1'}/{den if '*' not in den else '(' + den + ')'}"


def gain_text(el) -> str:
    """A controlled source's gain with its unit, e.g. ``2000 N*s/m``."""
    return fmt(el.value, unit_ratio(el.etype.unit, el.control.unit))


def mutual_m(el, net):
    """M = k·√(L1·L2) of a coupling, from its two inductors' values (None if not known)."""
    try:
        l1, l2 = (net.elements[n].value for n in el.coupled)
        return el.value * (l1 * l2) ** 0.5
    except (KeyError, TypeError):
        return None


def _wave_text(el) -> str:
    """A short description of a source's waveform as written."""
    raw = el.raw.get("waveform") if hasattr(el.raw, "get") else None
    if isinstance(raw, dict):
        return f"{raw.get('shape', '?')} waveform" + (f", derivative {raw['derivative']}"
                                                      if raw.get("derivative") else "")
    return f"constant {raw}" if raw is not None else ""


def text(rep) -> str:
    """The summary `netsim check` prints on stdout.

    Parameters
    ----------
    rep : netsim.report.check.Report
        What `explain` found.

    Returns
    -------
    str
        Lines of the netlist's name, domains, nodes, elements by kind, states, analyses,
        probes and parameters (no newline at the end; the warnings go to stderr apart).
    """
    from ..model.library import domains

    net = rep.net
    doms = sorted(set(net.node_domain.values()) | {e.domain for e in net.elements.values()})
    L = [f"{net.file}: {net.name} -- {net.title}" if net.title != net.name else f"{net.file}: {net.name}"]
    for d in doms:
        dom = domains()[d]
        L.append(f"domain {d}: across {dom.across['quantity']} {dom.across['symbol']} [{dom.across['unit']}],"
                 f" through {dom.through['quantity']} {dom.through['symbol']} [{dom.through['unit']}]")
    L.append(f"nodes ({len(net.nodes)} + ground): {_some(net.nodes)}")
    L.append(f"elements ({len(net.elements)}):")
    L += _elements_lines(net)
    st = rep.states
    ni = len(st["integrals"])
    plus = f", plus {ni} integral{'s' if ni != 1 else ''} for x probes" if ni else ""
    if st["order"] is None:         # a switched network whose start could not be reduced
        L.append(f"states: per mode, not counted{plus}: the configuration the run starts in"
                 f" could not be reduced ({st['failed']}); the stores:")
    else:
        L.append(f"states: order {st['order']}" + (_modes_how(st, plus) if st.get("per_mode")
                                                   else plus + _how(st)) + ":")
    L.append(f"  across (A-kind):  {len(st['across'])}  " + _some(s for s, _ in st["across"]))
    L.append(f"  through (T-kind): {len(st['through'])}  " + _some(s for s, _ in st["through"]))
    if st.get("deflections") or st.get("fixed_deflections"):
        L.append(f"  deflections:      {len(st['deflections'])}  "
                 + _some(s for s, _ in st["deflections"]))
    if ni:
        L.append(f"  integrals:        {ni}  " + _some(st["integrals"]))
    for kind, names in law_states(net).items():
        L.append(f"  laws: {_some(names)}: {LAW_STATE[kind]}")
    if st.get("per_mode"):
        fixed = st["fixed_across"] + st["fixed_through"] + st["fixed_deflections"]
        if fixed and st["order"] is not None:
            L.append("  not states in these modes (fixed by the sources, the switched elements'"
                     " modes and the other stores): " + _some(n for _, n in fixed))
        L += [f"  per mode: {e}" for e in mode_effects(net)]
    elif st["method"] == "reduction":
        if st["fixed_across"] or st["fixed_through"]:
            L.append("  not states (fixed by the other stores and the sources, through couplers,"
                     " controlled sources or couplings): "
                     + _some(n for _, n in st["fixed_across"] + st["fixed_through"]))
    elif st["fixed_across"]:
        L.append("  not states (fixed by across sources or other A-kind elements): "
                 + _some(n for _, n in st["fixed_across"]))
    if st["fixed_through"] and st["method"] != "reduction":
        L.append("  not states (fixed by through sources or other T-kind elements in a cut-set): "
                 + _some(n for _, n in st["fixed_through"]))
    L += _analyses_lines(net)
    L.append(f"probes ({len(net.probes)}): " + _some(f"{p.text} [{p.unit}]" for p in net.probes))
    if net.parameters:
        L.append(f"parameters ({len(net.parameters)}): " + _some(net.parameters))
    return "\n".join(L)


def _modes_how(st, plus: str) -> str:
    """How the order of a network with switched elements was found: in the modes its run
    starts in, by the exact reduction of that configuration."""
    modes = ", ".join(f"{n} {m}" for n, m in st["modes"].items())
    run = "a transient from rest would start" if st.get("from_rest") else "the run starts"
    return (f" in the modes {run} in ({modes}){plus}; it changes with the modes"
            " (the exact reduction of that configuration)")


def _how(st) -> str:
    """How the order was found, when not by the graph rules alone (a network with couplers,
    controlled sources or couplings)."""
    if st.get("method") == "reduction":
        return (" (from the exact reduction: the graph rules do not hold with couplers,"
                " controlled sources or couplings)")
    if st.get("failed"):
        return f" (by the graph rules, which couplers defeat: the exact reduction failed: {st['failed']})"
    return ""


def _analyses_lines(net) -> list:
    """One line per analysis."""
    if not net.analyses:
        return ["analyses: none (netsim run has nothing to do; add analyses: {transient: ...})"]
    out = []
    for kind, an in net.analyses.items():
        if kind == "transient":
            n = int(round((an.stop - an.start) / an.step)) + 1
            init = f", initial {', '.join(p.text for p, _, _ in an.initial)}" if an.initial else ""
            out.append(f"analysis transient: {an.start:g} .. {an.stop:g} s, step {fmt(an.step, 's')}"
                       f" (~{n} points), rtol {an.rtol:g}, method {an.method}{init}")
        else:
            out.append(f"analysis {kind}: " + (", ".join(f"{k}: {v}" for k, v in (an.spec or {}).items())
                                               or "defaults"))
    return out


def _element_dict(e, net) -> dict:
    """One element of `netsim check --json`: type, kind, nodes, value and unit; a coupler's
    ports (name, domain, nodes), a controlled source's control and gain, a coupling's
    elements, k and M."""
    out = {"type": e.etype.name, "kind": e.kind, "nodes": list(e.nodes), "value": e.value,
           "unit": e.etype.unit}
    if KINDS[e.kind].coupler:
        out["ports"] = [{"name": pt.name, "domain": pt.domain, "nodes": list(e.nodes[2 * k:2 * k + 2])}
                        for k, pt in enumerate(e.etype.ports)]
    if e.control is not None:
        out.update(control=e.control.ref.text, gain=e.value,
                   gain_unit=unit_ratio(e.etype.unit, e.control.unit))
    if e.coupled:
        out.update(couples=list(e.coupled), k=e.value, M=mutual_m(e, net))
    out.update(element_dict(e, net))
    return out


def _states_dict(st) -> dict:
    """The states of `netsim check --json`; with how they were found and the stores that
    are not states, for a network with couplers, controlled sources or couplings."""
    out = {"order": st["order"], "across": [s for s, _ in st["across"]],
           "through": [s for s, _ in st["through"]], "integrals": st["integrals"]}
    if st.get("method") == "reduction" or st.get("failed"):
        out.update(method=st["method"], failed=st["failed"],
                   not_states=[n for _, n in st["fixed_across"] + st["fixed_through"]])
    if st.get("per_mode"):
        out.update(method=st["method"], failed=st["failed"], per_mode=True,
                   modes=st["modes"], deflections=[s for s, _ in st["deflections"]],
                   not_states=[n for _, n in st["fixed_across"] + st["fixed_through"]
                               + st["fixed_deflections"]])
    return out


def as_dict(rep) -> dict:
    """The report as a JSON-ready dict (`netsim check --json`)."""
    net, st = rep.net, rep.states
    states = _states_dict(st)
    laws = law_states(net)
    if laws:
        states["laws"] = {name: (f"{KINDS[kind].state} store" if KINDS[kind].state else "no state")
                          for kind, names in laws.items() for name in names}
    return {"netlist": net.name, "file": net.file, "nodes": list(net.nodes),
            "domains": sorted(set(net.node_domain.values())),
            "elements": {e.name: _element_dict(e, net) for e in net.elements.values()},
            "states": states,
            "analyses": list(net.analyses), "probes": [p.text for p in net.probes],
            "warnings": [n.line() for n in rep.warnings],
            "topology": None if rep.topology is None else rep.topology.lines()[0]}
