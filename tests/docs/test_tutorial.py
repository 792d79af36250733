"""docs/tutorial.md runs as written.

The tutorial is executed top to bottom in a temporary copy of the project (its `netlists/`):
every ```yaml block that the text just before it tells the reader to save ("Save this as
`FILE`") is written to FILE, and every line of every ```sh block is run with bash, in order.
A command must exit 0 unless its line says `# exit status N`. No command may print a
traceback or an internal error. A ```text block that directly follows a ```sh block is that
command's output: its lines (except timings) must appear in what the command printed, so the
tutorial never shows output that netsim no longer gives.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import stat
import subprocess
import sys

import pytest

from conftest import ROOT, netsim_env

TUTORIAL = ROOT / "docs" / "tutorial.md"
SAVE = re.compile(r"[Ss]ave\s+(?:this|it)(?:\s+[\w -]+?)?\s+as\s+`([^`]+)`")
STATUS = re.compile(r"#.*exit status (\d+)")
TIMING = re.compile(r"\(\w+, \d+\.\d+ s\)")


def parse(text: str) -> list:
    """The tutorial as steps: ("save", file, body), ("sh", command, status, output-or-None)."""
    steps, prose, lines, i = [], [], text.splitlines(), 0
    while i < len(lines):
        m = re.match(r"^```(\w*)\s*$", lines[i])
        if not m:
            prose.append(lines[i])
            i += 1
            continue
        lang, body, i = m.group(1), [], i + 1
        while i < len(lines) and not lines[i].startswith("```"):
            body.append(lines[i])
            i += 1
        i += 1
        before = "\n".join(prose).strip().split("\n\n")[-1] if prose else ""
        if lang == "yaml":
            save = SAVE.search(before)
            if save:
                steps.append(("save", save.group(1), "\n".join(body) + "\n"))
        elif lang == "sh":
            for cmd in body:
                if cmd.strip() and not cmd.lstrip().startswith("#"):
                    st = STATUS.search(cmd)
                    steps.append(["sh", cmd.strip(), int(st.group(1)) if st else 0, None])
        elif lang == "text" and not "\n".join(prose).strip() and steps and steps[-1][0] == "sh":
            steps[-1][3] = body
        prose = [] if lang else prose
    return steps


def test_tutorial_is_parsed():
    """The tutorial saves the netlists it uses and runs the commands it promises."""
    steps = parse(TUTORIAL.read_text(encoding="utf-8"))
    saved = [s[1] for s in steps if s[0] == "save"]
    cmds = [s[1] for s in steps if s[0] == "sh"]
    assert {"mass.yaml", "broken.yaml", "rail.yaml"} <= set(saved), saved
    for word in ("netsim check", "netsim run", "--plot", "netsim dual", "netsim compare mech elec",
                 "netsim draw", "netsim schema"):
        assert any(word in c for c in cmds), f"the tutorial never runs {word!r}"
    assert "yaml-language-server: $schema=" in TUTORIAL.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def ran(tmp_path_factory):
    """Every step run once, in order, in a temporary copy of the project."""
    root = tmp_path_factory.mktemp("tutorial")
    shutil.copytree(ROOT / "netlists", root / "netlists")
    bindir = root / ".bin"
    bindir.mkdir()
    wrapper = bindir / "netsim"
    wrapper.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m netsim "$@"\n')
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IEXEC)
    env = netsim_env(PATH=f"{bindir}{os.pathsep}{os.environ.get('PATH', '')}", MPLBACKEND="Agg")
    done = []
    for step in parse(TUTORIAL.read_text(encoding="utf-8")):
        if step[0] == "save":
            (root / step[1]).write_text(step[2], encoding="utf-8")
            continue
        _, cmd, status, output = step
        p = subprocess.run(["bash", "-c", cmd], cwd=root, env=env, capture_output=True, text=True,
                           timeout=300)
        done.append((cmd, status, output, p))
    return root, done


def test_every_command_runs(ran):
    """Each command exits as the tutorial says (0 unless `# exit status N`), never a traceback."""
    _, done = ran
    assert done
    for cmd, status, _, p in done:
        info = f"\n$ {cmd}\n--- exit {p.returncode}\n--- stdout:\n{p.stdout}--- stderr:\n{p.stderr}"
        assert "Traceback" not in p.stderr + p.stdout, info
        assert "internal error" not in p.stderr, info
        assert p.returncode == status, f"expected exit status {status}" + info


def _number(tok: str):
    """The float a table cell holds, or None."""
    try:
        return float(tok)
    except ValueError:
        return None


def same_line(shown: str, printed: str) -> bool:
    """Equal words; numbers equal to 1e-4 relative or 1e-6 absolute (a solver may move the last
    digits of a mean that is small beside the probe's peak)."""
    a, b = shown.split(), printed.split()
    if len(a) != len(b):
        return False
    for x, y in zip(a, b):
        fx, fy = _number(x), _number(y)
        if fx is None or fy is None:
            if x != y:
                return False
        elif abs(fx - fy) > max(1e-4 * max(abs(fx), abs(fy)), 1e-6):
            return False
    return True


def test_outputs_are_current(ran):
    """The output the tutorial shows is what the command prints (timings aside)."""
    _, done = ran
    shown = [(cmd, out, p) for cmd, _, out, p in done if out]
    assert len(shown) >= 5
    for cmd, out, p in shown:
        printed = (p.stdout + p.stderr).splitlines()
        for line in out:
            if line.strip() and not TIMING.search(line):
                assert any(same_line(line, q) for q in printed), \
                    f"the tutorial shows a line that `{cmd}` does not print:\n{line}\n---\n{p.stdout}{p.stderr}"


def test_files_the_tutorial_promises(ran):
    """The CSV, PNGs, the analog netlist and the schema the text talks about exist."""
    root, _ = ran
    for rel in ("results/mass.csv", "results/rail.csv", "results/rail.png",
                "results/rail_network.png", "results/rail_mobility_s100_network.png",
                "results/soft/rail.csv", "rail_elec.yaml", "results/rail_vs_rail_mobility_s100.png",
                "results/rail2dof_mech_vs_rail2dof_elec.png"):
        path = root / rel
        assert path.is_file() and path.stat().st_size > 0, f"{rel} was not written"
    assert (root / "results/mass.csv").read_text().startswith("t [s],x(top) [m]")
    schema = json.loads((root / "netlist.schema.json").read_text())
    assert schema["$schema"].endswith("2020-12/schema")
