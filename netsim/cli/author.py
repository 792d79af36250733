"""Command line of netlist authoring: `netsim check`, `netsim schema` and `netsim draw`.

`register(sub)` adds the three subcommands to the main parser's subparsers (`netsim.cli.main`
imports this module when it exists). Heavy modules are imported inside the commands:
`check` needs pint and networkx only, `schema` nothing heavy, `draw` matplotlib.
"""
from __future__ import annotations

import os
import sys

from .common import add_json, add_out, add_set, overrides


def register(sub) -> None:
    """Add ``check``, ``schema`` and ``draw`` to an argparse subparsers object."""
    c = sub.add_parser("check", help="validate a netlist and explain the network, without simulating")
    c.add_argument("netlist", help="the netlist file (YAML)")
    add_json(c, "the summary")
    add_set(c)
    c.set_defaults(func=cmd_check)

    s = sub.add_parser("schema", help="print the JSON Schema of the netlist format (for editors)")
    s.add_argument("-o", "--output", metavar="FILE", help="write it here (default: stdout)")
    s.set_defaults(func=cmd_schema)

    d = sub.add_parser("draw", help="draw the network (nodes, ground, element symbols) as a PNG")
    d.add_argument("netlist", help="the netlist file (YAML)")
    d.add_argument("-o", "--output", metavar="PNG",
                   help="the PNG to write (default DIR/NAME_network.png)")
    add_out(d)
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
    from ..model.netlist import load
    from ..report.draw import draw_file

    from ..model.results import check_name, check_writable

    net = load(args.netlist)
    if args.output:
        check_writable(args.output, what="the drawing")
    else:
        check_writable(args.out, folder=True, what="the drawing")
        check_name(net, args.out)
    png = args.output or os.path.join(args.out, f"{net.name}_network.png")
    path, names = draw_file(net, png, with_source=not args.single,
                            warn=lambda msg: print(f"netsim: warning: {msg}", file=sys.stderr))
    print(f"wrote {path}: {' | '.join(names)}")
    return 0


def cmd_check(args) -> int:
    """`netsim check NETLIST`: print the summary; warnings on stderr; 2 on input errors, 3 singular."""
    from ..model.netlist import load
    import json

    from ..model.results import check_name
    from ..report.check import explain
    from ..report.check_text import as_dict, text

    net = load(args.netlist, overrides=overrides(args.set))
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
