"""The engine knows kinds, never element types: no type name and no unit of the library in
netsim/engine/ (the contract, netlist-format.md §2).

The names and units are read from components/*.yaml (every domain file's element types,
their parameter and source units, and the units of the domain's variables); the engine's
string constants (docstrings and comments aside: they may explain with a mass) must not
hold them (a bare kind literal 'A' reads as the unit ampere: kinds are named through
netsim.model.kinds). netsim/analysis/ is not held to this yet: its stage roles are called
mass/spring/damper in its results (`modes.stage_damping`).
"""
from __future__ import annotations

import ast
import re
from pathlib import Path

import netsim
from netsim.read.yamlpos import load_file

ENGINE = Path(netsim.__file__).resolve().parent / "engine"
COMPONENTS = Path(__file__).resolve().parents[2] / "components"
# a string that is a unit's text but means something else, kept on purpose
# (by file name, so that a file moving between engine's folders keeps its exemption)
NOT_UNITS = {("fpenv.py", "m"): "ctypes.util.find_library('m'): the C math library"}
# type names that are also words of the base contract, which the engine's messages use
NOT_TYPES = {"stop": "the transient's end time (`stop:`), older than the stop element of B2"}


def _library():
    """(type names, unit texts) of every domain file of components/."""
    names, units = set(), set()
    for path in sorted(COMPONENTS.glob("*.yaml")):
        doc = load_file(str(path))
        if not isinstance(doc, dict) or "domain" not in doc:
            continue                                # analogies.yaml: tables, not a domain
        for key in ("across", "through", "integral", "rate", "through_integral", "through_rate"):
            units.add(str(doc[key]["unit"]))
        for tname, spec in doc["elements"].items():
            names.add(tname)
            param = spec.get("parameter") or {}
            units.add(str(param.get("unit", spec.get("unit", ""))))
    units.discard("")
    return names, units


def _strings(tree):
    """Every string constant of a module that is not a docstring: (line, text)."""
    docs = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                docs.add(id(body[0].value))
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docs:
            yield node.lineno, node.value


def test_library_is_read():
    names, units = _library()
    assert {"mass", "resistor"} <= names and {"m/s", "N", "V"} <= units


def test_engine_names_no_element_type_and_no_unit():
    names, units = _library()
    word = re.compile(r"\b(" + "|".join(map(re.escape, sorted(names - set(NOT_TYPES)))) + r")\b")
    found = []
    for path in sorted(ENGINE.rglob("*.py")):
        rel = path.relative_to(ENGINE).as_posix()
        for line, text in _strings(ast.parse(path.read_text(), str(path))):
            if word.search(text):
                found.append(f"{rel}:{line}: element type in {text!r}")
            if text.strip() in units and (path.name, text.strip()) not in NOT_UNITS:
                found.append(f"{rel}:{line}: unit {text!r}")
    assert not found, "\n".join(found)
