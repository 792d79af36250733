"""The summary `netsim check` prints of a network (`text`) and its JSON form (`as_dict`).

What is written comes from `netsim.report.check.explain`: domains, nodes, the elements by
kind (under the kind's title in `netsim.model.kinds.KINDS`) with their values, the states,
the analyses, the probes and the parameters. Long lists are cut (`LIST_MAX`, `GROUP_MAX`):
a network of 10⁵ elements is summarised, not listed. Light: no numpy, pint or networkx.
"""
from __future__ import annotations

from ..model.kinds import KINDS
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
    wc = max(len(_connection(e)) for e in els)
    for kind, what in KINDS.items():
        group = [e for e in els if e.kind == kind]
        if not group:
            continue
        lines.append(f"  {what.title} ({len(group)}):")
        for e in group[:GROUP_MAX]:
            val = fmt(e.value, e.etype.unit) if e.etype.param else _wave_text(e)
            conn = _connection(e)
            lines.append(f"    {e.name:<{wn}}  {e.etype.name:<{wt}}  {conn:<{wc}}  {val}")
        if len(group) > GROUP_MAX:
            lines.append(f"    ... ({len(group) - GROUP_MAX} more; `netsim check --json` lists them all)")
    return lines


def _connection(el) -> str:
    """Its nodes as ``p -> n``, port by port (``p0 -> n0, p1 -> n1`` for two ports)."""
    nodes = el.nodes
    return ", ".join(f"{nodes[k]} -> {nodes[k + 1]}" for k in range(0, len(nodes), 2))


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
    L.append(f"states: order {st['order']}" + (f", plus {ni} integral{'s' if ni != 1 else ''} for"
                                              " x probes" if ni else "") + ":")
    L.append(f"  across (A-kind):  {len(st['across'])}  " + _some(s for s, _ in st["across"]))
    L.append(f"  through (T-kind): {len(st['through'])}  " + _some(s for s, _ in st["through"]))
    if ni:
        L.append(f"  integrals:        {ni}  " + _some(st["integrals"]))
    if st["fixed_across"]:
        L.append("  not states (fixed by across sources or other A-kind elements): "
                 + _some(n for _, n in st["fixed_across"]))
    if st["fixed_through"]:
        L.append("  not states (fixed by through sources or other T-kind elements in a cut-set): "
                 + _some(n for _, n in st["fixed_through"]))
    L += _analyses_lines(net)
    L.append(f"probes ({len(net.probes)}): " + _some(f"{p.text} [{p.unit}]" for p in net.probes))
    if net.parameters:
        L.append(f"parameters ({len(net.parameters)}): " + _some(net.parameters))
    return "\n".join(L)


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


def as_dict(rep) -> dict:
    """The report as a JSON-ready dict (`netsim check --json`)."""
    net, st = rep.net, rep.states
    return {"netlist": net.name, "file": net.file, "nodes": list(net.nodes),
            "domains": sorted(set(net.node_domain.values())),
            "elements": {e.name: {"type": e.etype.name, "kind": e.kind, "nodes": list(e.nodes),
                                  "value": e.value, "unit": e.etype.unit} for e in net.elements.values()},
            "states": {"order": st["order"], "across": [s for s, _ in st["across"]],
                       "through": [s for s, _ in st["through"]], "integrals": st["integrals"]},
            "analyses": list(net.analyses), "probes": [p.text for p in net.probes],
            "warnings": [n.line() for n in rep.warnings],
            "topology": None if rep.topology is None else rep.topology.lines()[0]}
