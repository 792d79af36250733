"""The command line's modules: no command module imports the entry point (`netsim.cli.main`
imports them all; what they share is `netsim.cli.common`), and the shared helpers."""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

import netsim.cli
from netsim.cli.common import overrides
from netsim.errors import InputError

CLI = Path(netsim.cli.__file__).resolve().parent
PKG = CLI.parent
ENTRY = {PKG / "__main__.py", CLI / "__init__.py"}   # the console script and python -m netsim


def _imports(path: Path) -> set:
    """The netsim modules a file imports (absolute names), at any depth of its code."""
    parts = list(path.relative_to(PKG.parent).with_suffix("").parts)
    pkg = parts[:-1] if parts[-1] != "__init__" else parts[:-1]
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = pkg[:len(pkg) - node.level + 1] if node.level else []
            mod = ".".join(base + ([node.module] if node.module else []))
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names)
        elif isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
    return out


def test_no_module_but_the_entry_points_imports_cli_main():
    offenders = [str(p.relative_to(PKG.parent)) for p in sorted(PKG.rglob("*.py"))
                 if p not in ENTRY and p != CLI / "main.py" and "netsim.cli.main" in _imports(p)]
    assert not offenders


def test_overrides():
    assert overrides(None) == {}
    assert overrides(["b1 = 45 N*s/m", "m=2"]) == {"b1": "45 N*s/m", "m": "2"}
    assert overrides(["x=a=b"]) == {"x": "a=b"}          # the value may hold '='
    for bad in ("b1", "=3", " =3"):
        with pytest.raises(InputError, match="write NAME=VALUE"):
            overrides([bad])
