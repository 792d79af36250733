"""Command line of `netsim serve` (being built: it registers no subcommand yet)."""
from __future__ import annotations


def register(sub) -> None:
    """Add ``serve`` to an argparse subparsers object (nothing yet)."""
