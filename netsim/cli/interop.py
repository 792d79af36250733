"""Command line of netsim among other tools: `netsim spice` (an ngspice deck of a netlist).

`register(sub)` adds the subcommand to the main parser's subparsers (`netsim.cli.main` lists
this module in PLUGINS). The deck writer (`netsim.report.spice`) and everything it needs
(numpy, pint) are imported inside the command, so `netsim --help` stays fast.
"""
from __future__ import annotations

import sys

from .common import EXIT_OK, add_set, overrides, positive_float


def register(sub) -> None:
    """Add ``spice`` to an argparse subparsers object."""
    s = sub.add_parser("spice", help="write an ngspice deck of the netlist (of its electrical"
                       " analog for another domain)")
    s.add_argument("netlist", help="the netlist file (YAML)")
    s.add_argument("-o", "--output", metavar="DECK.cir", help="write here (default: stdout)")
    s.add_argument("--analogy", choices=("mobility", "impedance"), default="mobility",
                   help="the analog of a mechanical or multi-domain netlist: mobility"
                   " (force-current; default) or impedance (force-voltage)")
    s.add_argument("--scale", action="append", metavar="S|DOMAIN=S",
                   help="impedance scale S of the analogy (default 1; the paper uses 100), or"
                   " one domain's (repeatable), as netsim dual")
    s.add_argument("--domains", metavar="D1,D2",
                   help="the domains to convert into electrical (default every other one)")
    s.add_argument("--tmax", type=positive_float, default=None, metavar="SECONDS",
                   help="ngspice's largest time step (default a tenth of the output step)")
    s.add_argument("--pwl-rtol", type=positive_float, default=None, metavar="R",
                   help="tolerance of a waveform sampled as a PWL, times its peak (default"
                   " the netlist's rtol, not below 1e-6)")
    add_set(s)
    s.set_defaults(func=cmd_spice)


def cmd_spice(args) -> int:
    """`netsim spice NETLIST [-o DECK]`: the deck on stdout, or written atomically to DECK."""
    from ..analogies.options import parse_domains, parse_scales
    from ..model.netlist import load
    from ..model.results import atomic_write, check_writable
    from ..report.spice import deck, electrical

    net = load(args.netlist, overrides=overrides(args.set))
    if args.output:
        check_writable(args.output, what="the deck")
    enet = electrical(net, args.analogy, parse_scales(args.scale), parse_domains(args.domains))
    stem = None
    if args.output:
        import os

        stem = os.path.splitext(os.path.basename(args.output))[0]
    text = deck(enet, tmax=args.tmax, pwl_rtol=args.pwl_rtol,
                data=stem if stem is not None else enet.name)
    if args.output:
        atomic_write(args.output, lambda fh: fh.write(text), what="the deck")
        what = f"the {args.analogy} analog of {net.name}" if enet is not net else net.name
        print(f"wrote {args.output}: an ngspice deck of {what}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return EXIT_OK
