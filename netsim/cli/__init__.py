"""Floor 8, the command line: the only place that parses argv and prints.

One module per command group; `main` is the console script.
"""
from .main import build_parser, main  # noqa: F401  (the console script: netsim.cli:main)
