"""Command line of netlist authoring: `netsim check`, `netsim schema` and `netsim draw`.

`register(sub)` adds the three subcommands to the main parser's subparsers (`netsim.cli.main`
imports this module when it exists). Heavy modules are imported inside the commands:
`check` needs pint and networkx only, `schema` nothing heavy, `draw` matplotlib.
"""
from __future__ import annotations

import os
import sys

from ..report.check import KIND_TITLES, Report   # light: no numpy, pint or networkx at import
from ..report.si import fmt


def register(sub) -> None:
    """Add ``check``, ``schema`` and ``draw`` to an argparse subparsers object."""
    c = sub.add_parser("check", help="validate a netlist and explain the network, without simulating")
    c.add_argument("netlist", help="the netlist file (YAML)")
    c.add_argument("--json", action="store_true", help="print one JSON object instead of the summary")
    c.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a parameter")
    c.set_defaults(func=cmd_check)

    s = sub.add_parser("schema", help="print the JSON Schema of the netlist format (for editors)")
    s.add_argument("-o", "--output", metavar="FILE", help="write it here (default: stdout)")
    s.set_defaults(func=cmd_schema)

    d = sub.add_parser("draw", help="draw the network (nodes, ground, element symbols) as a PNG")
    d.add_argument("netlist", help="the netlist file (YAML)")
    d.add_argument("-o", "--output", metavar="PNG",
                   help="the PNG to write (default DIR/NAME_network.png)")
    d.add_argument("--out", default="results", metavar="DIR", help="output directory (default results/)")
    d.add_argument("--single", action="store_true",
                   help="draw only this netlist, not the one it is the analog_of")
    d.set_defaults(func=cmd_draw)


def cmd_schema(args) -> int:
    """`netsim schema [-o FILE]`: the JSON Schema of the netlist format."""
    from ..model.schema import schema_text

    text = schema_text()
    if args.output:
        from ..model.results import atomic_write

        atomic_write(args.output, lambda fh: fh.write(text), what="the schema")
        print(f"wrote {args.output}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0


def cmd_draw(args) -> int:
    """`netsim draw NETLIST [-o PNG]`: the network's picture (with its source network for a dual)."""
    import netsim
    from ..report.draw import draw_file

    from ..model.results import check_name, check_writable

    net = netsim.load(args.netlist)
    if args.output:
        check_writable(args.output, what="the drawing")
    else:
        check_writable(args.out, folder=True, what="the drawing")
        check_name(net, args.out)
    png = args.output or os.path.join(args.out, f"{net.name}_network.png")
    path, names = draw_file(net, png, with_source=not args.single)
    print(f"wrote {path}: {' | '.join(names)}")
    return 0


# ------------------------------------------------------------------ netsim check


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
    wc = max(len(f"{e.nodes[0]} -> {e.nodes[1]}") for e in els)
    for kind in KIND_TITLES:
        group = [e for e in els if e.kind == kind]
        if not group:
            continue
        lines.append(f"  {KIND_TITLES[kind]} ({len(group)}):")
        for e in group[:GROUP_MAX]:
            val = fmt(e.value, e.etype.unit) if e.etype.param else _wave_text(e)
            conn = f"{e.nodes[0]} -> {e.nodes[1]}"
            lines.append(f"    {e.name:<{wn}}  {e.etype.name:<{wt}}  {conn:<{wc}}  {val}")
        if len(group) > GROUP_MAX:
            lines.append(f"    ... ({len(group) - GROUP_MAX} more; `netsim check --json` lists them all)")
    return lines


def _wave_text(el) -> str:
    """A short description of a source's waveform as written."""
    raw = el.raw.get("waveform") if hasattr(el.raw, "get") else None
    if isinstance(raw, dict):
        return f"{raw.get('shape', '?')} waveform" + (f", derivative {raw['derivative']}"
                                                      if raw.get("derivative") else "")
    return f"constant {raw}" if raw is not None else ""


def text(rep: Report) -> str:
    """The human summary printed on stdout."""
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


def as_dict(rep: Report) -> dict:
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


def cmd_check(args) -> int:
    """`netsim check NETLIST`: print the summary; warnings on stderr; 2 on input errors, 3 singular."""
    import json

    import netsim
    from ..report.check import explain

    from .common import overrides as _overrides

    from ..model.results import check_name

    net = netsim.load(args.netlist, overrides=_overrides(args.set))
    check_name(net)   # `run` could not name its results after it
    rep = explain(net)
    if getattr(args, "json", False):
        print(json.dumps(as_dict(rep), indent=2))
    else:
        print(text(rep))
        n = len(rep.warnings)
        verdict = ("the network is singular (see below)" if rep.topology is not None else
                   "no analyses, so nothing for netsim run to do (netsim tf and modes work)"
                   if not net.analyses else "ready for netsim run")
        print(f"{n} warning{'s' if n != 1 else ''}; {verdict}")
    sys.stdout.flush()
    for note in rep.warnings:
        print(note.line(), file=sys.stderr)
    if rep.topology is not None:
        raise rep.topology
    return 0
