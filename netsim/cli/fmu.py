"""Command line of `netsim fmu` (an FMI 2.0 Model Exchange FMU of a linear netlist).

`register(sub)` adds the subcommand to the main parser's subparsers (`netsim.cli.main` lists
this module in PLUGINS). The generator (`netsim.report.fmu`) and what it needs (numpy, scipy,
pint) are imported inside the command, so `netsim --help` stays fast.
"""
from __future__ import annotations

import sys

from .common import EXIT_OK, add_set, overrides


def register(sub) -> None:
    """Add ``fmu`` to an argparse subparsers object."""
    s = sub.add_parser("fmu", help="write an FMI 2.0 Model Exchange FMU of a linear netlist"
                       " (compiled with the system C compiler)")
    s.add_argument("netlist", help="the netlist file (YAML)")
    s.add_argument("-o", "--output", metavar="MODEL.fmu", required=True,
                   help="write the FMU here (atomically)")
    s.add_argument("--input", action="append", default=[], metavar="SOURCE",
                   help="expose this source as an FMU input (its drive: a displacement"
                   " source's velocity) instead of compiling its waveform (repeatable)")
    s.add_argument("--probe", action="append", metavar="P",
                   help="an output of the FMU (repeatable); replaces the netlist's probes")
    s.add_argument("--cc", metavar="COMPILER", default=None,
                   help="the C compiler (default: $CC, else cc, gcc or clang on the PATH)")
    add_set(s)
    s.set_defaults(func=cmd_fmu)


def cmd_fmu(args) -> int:
    """`netsim fmu NETLIST -o MODEL.fmu`: build, and say on stderr what was written."""
    from ..errors import Pos
    from ..model.netlist import load
    from ..report.fmu import build_fmu

    net = load(args.netlist, overrides=overrides(args.set), probes=args.probe or None)
    for note in getattr(net, "warnings", ()):
        print(note.line(), file=sys.stderr)
    res = build_fmu(net, args.output, args.input, cc=args.cc, pos=Pos("<command line>", 0, 0))
    spec = res.spec
    ins = ", ".join(f"{s.name} ({s.label})" for s in spec.sources if s.external is not None)
    print(f"wrote {res.path}: FMI 2.0 Model Exchange FMU '{spec.identifier}' of {net.name},"
          f" {spec.A.shape[0]} states, {len(spec.outputs)} outputs"
          + (f", inputs {ins}" if ins else "") + f", {len(spec.events)} time events"
          f" ({res.seconds:.2f} s)", file=sys.stderr)
    for note in spec.notes:
        print(f"netsim: note: {note}", file=sys.stderr)
    return EXIT_OK
