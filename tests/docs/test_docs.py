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
