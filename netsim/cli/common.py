"""What every command module of the command line shares: the exit statuses of the contract,
the position of a command-line mistake, the reading of ``--set NAME=VALUE``, and the options
several commands take alike (``--out DIR``, ``--set``, ``--json``).

It lives apart from `netsim.cli.main` (the entry point, which imports every command module)
so that a command module never imports the entry point: no import cycle. Only the standard
library and `netsim.errors` are imported here (`netsim --help` stays fast).
"""
from __future__ import annotations

from ..errors import InputError, Pos

EXIT_OK, EXIT_MISMATCH, EXIT_INPUT, EXIT_SIM = 0, 1, 2, 3
CLI = Pos("<command line>")   # where a mistake in an option's value is reported


def overrides(pairs) -> dict:
    """``--set NAME=VALUE`` items as ``{NAME: VALUE}`` (every command that takes --set).

    Parameters
    ----------
    pairs : list of str or None
        The items as argparse collected them (``action="append"``).

    Returns
    -------
    dict
        Parameter name -> its value text, both stripped; the netlist reader parses the value.

    Raises
    ------
    InputError
        An item without ``=`` or without a name.
    """
    out = {}
    for item in pairs or []:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise InputError(f"--set {item!r}: write NAME=VALUE, e.g. --set 'b1=45 N*s/m' (quoted: the shell splits at spaces)")
        out[name.strip()] = value.strip()
    return out


def add_out(p) -> None:
    """``--out DIR``: the folder a command writes its results in (default results/)."""
    p.add_argument("--out", default="results", metavar="DIR", help="output directory (default results/)")


def add_set(p, help: str = "override a parameter") -> None:
    """``--set NAME=VALUE`` (repeatable): a parameter's value instead of the netlist's."""
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help=help)


def add_json(p, instead_of: str = "the table") -> None:
    """``--json``: one JSON object on stdout instead of the text."""
    p.add_argument("--json", action="store_true", help=f"print one JSON object instead of {instead_of}")


def positive_float(text):
    """An argparse type: a positive number (`--tol`, `--tmax`), else argparse's error (exit 2)."""
    import argparse

    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not v > 0:
        raise argparse.ArgumentTypeError(f"must be positive: {text!r}")
    return v
