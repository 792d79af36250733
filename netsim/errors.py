"""Errors that the command line turns into exit statuses and `FILE:LINE:COL: error:` lines."""
from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

_ESCAPES = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def _escape_char(c: str) -> str:
    if c in _ESCAPES:
        return _ESCAPES[c]
    n = ord(c)
    return f"\\x{n:02x}" if n < 0x100 else f"\\u{n:04x}" if n < 0x10000 else f"\\U{n:08x}"


def escape(text) -> str:
    """`text` with every character that is not printable (control characters, line breaks,
    tabs, invisible formatting characters, lone surrogates) written as a Python-style escape
    (`\\n`, `\\x1b`, `\\u200b`), so that user text quoted in a message stays on one line and
    cannot drive the terminal. Printable text (`µF`, `Ω`, a backslash) is left as it is."""
    text = str(text)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else _escape_char(c) for c in text)


def excerpt(text, limit: int = 40) -> str:
    """At most `limit` characters of `text` (a cell or line of a file the user named), escaped
    as `escape` does, with "..." when cut: enough to recognise a value, never a whole line
    of a file that the netlist had no business reading."""
    text = str(text)
    out, n = [], 0
    for c in text:
        e = c if c.isprintable() else _escape_char(c)
        if n + len(e) > limit:
            return "".join(out) + "..."
        out.append(e)
        n += len(e)
    return "".join(out)


class Pos(NamedTuple):
    """A place in a source file: 1-based line and column (a tuple: cheap to make by the million)."""

    file: str
    line: int = 0
    col: int = 0

    def __str__(self) -> str:
        if self.line:
            return f"{self.file}:{self.line}:{self.col}"
        return self.file


class NetsimError(Exception):
    """Base of netsim's own errors; `exit_code` is the process status it maps to."""

    exit_code = 3

    def __init__(self, message: str, pos: Pos | None = None, hint: str | None = None):
        super().__init__(message)
        self.message = message
        self.pos = pos
        self.hint = hint

    def lines(self) -> list[str]:
        """The error as the lines printed on stderr: one line each, whatever user text the
        message quotes (a newline or control character in it is shown escaped)."""
        where = f"{escape(self.pos)}: " if self.pos else "netsim: "
        text = f"{where}error: {escape(self.message)}"
        if self.hint:
            text += f" ({escape(self.hint)})"
        return [text]


class InputError(NetsimError):
    """Bad input: the netlist, a value, a name, a file or the command line (exit 2)."""

    exit_code = 2


class InputErrors(InputError):
    """Several input errors reported together."""

    def __init__(self, errors: list[InputError]):
        super().__init__(errors[0].message, errors[0].pos, errors[0].hint)
        self.errors = errors

    def lines(self) -> list[str]:
        return [line for e in self.errors for line in e.lines()]


class SimulationError(NetsimError):
    """The simulation itself failed: a singular network or a solver failure (exit 3)."""

    exit_code = 3


class MissingDependency(InputError):
    """An optional (or broken core) dependency is not installed: exit 2, naming the pip extra."""


# the top-level module -> (pip extra, what needs it); pyproject.toml's optional-dependencies
EXTRAS = {
    "sympy": ("symbolic", "symbolic transfer functions (netsim tf --symbolic)"),
    "control": ("control", "python-control systems (netsim.to_control)"),
    "mpmath": ("symbolic", "symbolic transfer functions (netsim tf --symbolic)"),
    "dask": ("dask", "sweeps on Dask (netsim sweep --dask/--scheduler)"),
    "distributed": ("dask", "sweeps on Dask (netsim sweep --dask/--scheduler)"),
    "pyarrow": ("parquet", "the Parquet copy of sweep results"),
}
# modules of the core dependencies -> their distribution names
CORE = {"numpy": "numpy", "scipy": "scipy", "networkx": "networkx", "yaml": "pyyaml",
        "pint": "pint", "matplotlib": "matplotlib"}


def missing_dependency(exc: ImportError) -> MissingDependency | None:
    """The user's message for an ImportError of a module netsim knows, else None.

    `exc.name` is the module that failed (set by the import system, also for
    ``sys.modules[name] = None``); only the top-level package counts."""
    name = getattr(exc, "name", None)
    if not name:
        import re

        m = re.search(r"module named '([^']+)'", str(exc))
        name = m.group(1) if m else ""
    top = name.split(".")[0]
    if top in EXTRAS:
        extra, needs = EXTRAS[top]
        return MissingDependency(f"{needs} need {top}, which is not installed or cannot be imported",
                                 None, f"pip install 'netsim[{extra}]'")
    if top in CORE:
        return MissingDependency(f"netsim needs {top}, which is not installed or cannot be imported",
                                 None, f"pip install {CORE[top]}, or reinstall netsim")
    return None


@dataclass
class Note:
    """One warning: where, what, and what to do."""

    pos: Pos
    message: str
    hint: str | None = None

    def line(self) -> str:
        """The warning as printed on stderr, `FILE:LINE:COL: warning: MESSAGE (hint)`."""
        text = f"{escape(str(self.pos))}: warning: {escape(self.message)}"
        return text + (f" ({escape(self.hint)})" if self.hint else "")
