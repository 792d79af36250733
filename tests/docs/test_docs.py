"""The README and docs stand alone in a clone (issue 11.15)."""
from __future__ import annotations

import re
import shlex

import pytest

from conftest import ROOT

CONTRACT = ROOT.parent / "shared" / "spec" / "netlist-format.md"


def test_readme_links_resolve_inside_the_project():
    for md in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for target in re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", md.read_text()):
            if "://" in target:
                continue
            path = (md.parent / target).resolve()
            assert path.exists(), f"{md.name} links {target}, which a clone does not have"
            assert ROOT in path.parents or path == ROOT, f"{md.name} links outside the project: {target}"


def test_the_format_reference_is_the_contract():
    if not CONTRACT.exists():
        pytest.skip("the contract is not beside this checkout")
    ours = (ROOT / "docs" / "netlist-format.md").read_text()
    body = ours.split("-->\n\n", 1)[1]
    assert body == CONTRACT.read_text(), "docs/netlist-format.md differs from the contract"


def test_readme_shell_examples_keep_values_with_units_together():
    """`--set k=1.2 kN/m` unquoted is split by the shell into `k=1.2` and a file `kN/m`."""
    text = (ROOT / "README.md").read_text()
    for m in re.finditer(r"`(netsim [^`]+|--set [^`]+|--vary [^`]+)`", text):
        words = shlex.split(m.group(1))
        for i, w in enumerate(words[:-1]):
            if w in ("--set", "--vary"):
                nxt = words[i + 2] if i + 2 < len(words) else ""
                assert not re.match(r"^[A-Za-z]+(/|\*|\^|$)", nxt) or nxt.startswith("-"), m.group(1)


CODE_PATH = re.compile(r"`((?:netsim|components|tests|netlists|docs|read|model|engine|analysis|analogies"
                       r"|studies|report|cli|integrators)/[\w./-]*)`")


def _code_paths(text):
    """The paths in `backticks` of Markdown text, resolved: netsim/..., components/..., tests/...,
    netlists/... from the repository root, FLOOR/... inside netsim/, integrators/... inside
    netsim/engine/; a module may be named without its .py."""
    for rel in CODE_PATH.findall(text):
        first = rel.split("/")[0]
        base = {"integrators": ROOT / "netsim" / "engine"}.get(first)
        if base is None:
            base = ROOT if first in ("netsim", "components", "tests", "netlists", "docs") else ROOT / "netsim"
        yield rel, base / rel.rstrip("/")


def test_the_paths_the_architecture_names_exist():
    """README's "How it works" and docs/architecture.md name modules and folders: each exists (the
    tree moves; the docs must move with it)."""
    readme = (ROOT / "README.md").read_text()
    how = readme.split("\n## How it works\n", 1)[1].split("\n## ", 1)[0]
    for name, text in (("README.md (How it works)", how),
                       ("docs/architecture.md", (ROOT / "docs" / "architecture.md").read_text())):
        missing = [rel for rel, path in _code_paths(text)
                   if not path.exists() and not path.with_name(path.name + ".py").exists()]
        assert not missing, f"{name} names paths that do not exist: {missing}"


def test_the_architecture_table_names_every_module_of_its_floor():
    """Each floor's row of the table in docs/architecture.md names every module (and subpackage)
    directly in that floor's folder, as `name` or `name/`."""
    rows = {}
    for line in (ROOT / "docs" / "architecture.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[1].startswith("`netsim/") and cells[1].endswith("/`"):
            rows[cells[1].strip("`")] = cells[2]
    floors = sorted(p.parent for p in (ROOT / "netsim").glob("*/__init__.py"))
    assert sorted(rows) == [f"netsim/{f.name}/" for f in floors], "one row per floor folder"
    for folder in floors:
        names = [p.stem for p in folder.glob("*.py") if p.stem != "__init__"]
        names += [p.parent.name + "/" for p in folder.glob("*/__init__.py")]
        row = rows[f"netsim/{folder.name}/"]
        missing = sorted(n for n in names if f"`{n}`" not in row)
        assert not missing, f"docs/architecture.md's row of netsim/{folder.name}/ does not name {missing}"
