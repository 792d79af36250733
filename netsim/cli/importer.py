"""Command line of `netsim import DECK.cir [-o NET.yaml]`: a SPICE deck as a netsim netlist.

`register(sub)` adds the subcommand (`netsim.cli.main` lists this module in PLUGINS). The
YAML written is loaded back before it is written, so a deck netsim cannot run is an input
error here, not later.
"""
from __future__ import annotations

import os
import sys

from .common import EXIT_OK


def register(sub) -> None:
    """Add ``import`` to an argparse subparsers object."""
    s = sub.add_parser("import", help="read a SPICE deck (the linear subset) as a netsim netlist")
    s.add_argument("deck", help="the SPICE deck (.cir)")
    s.add_argument("-o", "--output", metavar="NET.yaml", help="write here (default: stdout)")
    s.set_defaults(func=cmd_import)


def cmd_import(args) -> int:
    """`netsim import DECK [-o NET.yaml]`: the netlist on stdout, or written atomically."""
    from ..errors import InputError, Pos
    from ..model.netlist import loads
    from ..model.results import atomic_write, check_writable
    from ..model.spice_import import to_yaml

    try:
        with open(args.deck, encoding="utf-8") as fh:
            text = fh.read()
    except OSError as e:
        raise InputError(f"cannot read the deck: {e.strerror}", Pos(args.deck)) from None
    except UnicodeDecodeError:
        raise InputError("the deck is not UTF-8 text", Pos(args.deck)) from None
    stem = os.path.splitext(os.path.basename(args.output or args.deck))[0]
    yaml_text = to_yaml(text, file=args.deck, name=stem)
    loads(yaml_text, file=args.output or f"<netlist of {args.deck}>")
    if args.output:
        check_writable(args.output, what="the netlist")
        atomic_write(args.output, lambda fh: fh.write(yaml_text), what="the netlist")
        print(f"wrote {args.output}: the netlist of {args.deck}", file=sys.stderr)
    else:
        sys.stdout.write(yaml_text)
    return EXIT_OK
