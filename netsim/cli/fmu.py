"""Command line of `netsim fmu` (being built: it registers no subcommand yet)."""
from __future__ import annotations


def register(sub) -> None:
    """Add ``fmu`` to an argparse subparsers object (nothing yet)."""
