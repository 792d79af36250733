"""docs/notebooks/rail2dof.ipynb runs as committed and shows what docs/paper.md says.

The notebook is executed top to bottom by nbclient in a python3 kernel (ipykernel) whose
working folder is the project's root, every cell within CELL_TIMEOUT and the whole within
TOTAL_LIMIT seconds. Then its outputs are read:

- it was committed clean (no outputs, no execution counts), and no cell failed;
- the objects it shows gave their rich forms (`netsim.notebook`): the networks an SVG with
  every element's label, the result and the comparisons an HTML table, G(s) LaTeX and HTML;
- the numbers it prints are docs/paper.md's, to the digits paper.md prints (half a unit of
  its last digit), and equal what the command line gives on its own path, in a separate
  process (`netsim run --json`, `netsim tf --json`: to 1e-9 relative, the notebook printing
  10 significant digits; its HTML table to the 6 digits `netsim run` prints, 5e-6 relative).
"""
from __future__ import annotations

import json
import re
import time

import pytest

from conftest import ROOT, netsim_env, run_netsim

NOTEBOOK = ROOT / "docs" / "notebooks" / "rail2dof.ipynb"
PAPER = ROOT / "docs" / "paper.md"
CELL_TIMEOUT = 60        # s, per cell
TOTAL_LIMIT = 120        # s, the whole notebook with its kernel's start: 10 s idle, 30 s on a loaded 2-core box
NUMBER = r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?"

WHY = "the test extras are not installed (pip install 'netsim[test]')"
nbformat = pytest.importorskip("nbformat", reason=WHY)
nbclient = pytest.importorskip("nbclient", reason=WHY)
pytest.importorskip("ipykernel", reason=WHY)


@pytest.fixture(scope="module")
def committed():
    return nbformat.read(NOTEBOOK, as_version=4)


@pytest.fixture(scope="module")
def executed(committed):
    """(the executed notebook, seconds it took): the kernel imports the netsim under test."""
    nb = nbformat.from_dict(json.loads(json.dumps(committed)))
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("PYTHONPATH", netsim_env()["PYTHONPATH"])
        mp.delenv("NETSIM_DEBUG", raising=False)
        client = nbclient.NotebookClient(nb, timeout=CELL_TIMEOUT, kernel_name="python3",
                                         resources={"metadata": {"path": str(ROOT)}})
        t0 = time.perf_counter()
        client.execute()
        took = time.perf_counter() - t0
    return nb, took


@pytest.fixture(scope="module")
def stdout(executed):
    """Every line the notebook printed."""
    return [line for cell in executed[0].cells for o in cell.get("outputs", [])
            if o.output_type == "stream" and o.name == "stdout" for line in o.text.splitlines()]


@pytest.fixture(scope="module")
def printed(stdout):
    """{label: the number printed after "label = "} of every such line."""
    found = (re.match(rf"^(.+?) = ({NUMBER})(?:\s|$|,)", line) for line in stdout)
    return {m.group(1): float(m.group(2)) for m in found if m}


@pytest.fixture(scope="module")
def number_lists(stdout):
    """{label: [numbers]} of the lines "numerator = a, b, c" (and denominator, poles)."""
    found = (re.match(r"^(numerator|denominator|poles \(1/s\)) = (.*)$", line) for line in stdout)
    return {m.group(1): [float(x) for x in re.findall(NUMBER, m.group(2))] for m in found if m}


def shown(nb, last_line: str) -> dict:
    """The data of what the cell ending in `last_line` displayed (its execute_result)."""
    for cell in nb.cells:
        if cell.cell_type == "code" and cell.source.strip().splitlines()[-1] == last_line:
            (res,) = [o for o in cell.outputs if o.output_type == "execute_result"]
            return res["data"]
    raise AssertionError(f"no cell ends with {last_line!r}")


def paper(pattern: str) -> list:
    """The numbers that `pattern`'s groups capture in docs/paper.md (Unicode minus read as -,
    every run of white space as one space)."""
    text = re.sub(r"\s+", " ", PAPER.read_text(encoding="utf-8").replace("−", "-"))
    m = re.search(pattern, text)
    assert m, f"docs/paper.md no longer says {pattern!r}"
    return list(m.groups())


def digits_tol(text: str) -> float:
    """Half a unit of the last digit of a number as written."""
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 0.5 * 10.0 ** -decimals


def near_paper(value: float, text: str) -> bool:
    return abs(value - float(text)) <= digits_tol(text) * (1 + 1e-9)


@pytest.fixture(scope="module")
def run_json(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    p = run_netsim(["run", ROOT / "netlists" / "rail2dof_mech.yaml", "--json", "--out", out], cwd=out)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)["analyses"]["transient"]["probes"]


@pytest.fixture(scope="module")
def tf_json():
    p = run_netsim(["tf", ROOT / "netlists" / "rail2dof_mech.yaml", "--output", "v(body)", "--json"],
                   cwd=ROOT)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


# ------------------------------------------------------------------ the notebook itself

def test_the_notebook_is_committed_without_outputs(committed):
    code = [c for c in committed.cells if c.cell_type == "code"]
    assert code and all(c.outputs == [] and c.execution_count is None for c in code)
    assert committed.metadata.kernelspec.name == "python3"
    assert NOTEBOOK.stat().st_size < 30_000
    nbformat.validate(committed)
    md = [c for c in committed.cells if c.cell_type == "markdown"]
    assert len(md) >= len(code) // 2, "each step is explained for a student"


def test_the_notebook_runs_within_its_time(executed):
    nb, took = executed
    assert took < TOTAL_LIMIT, f"the notebook took {took:.1f} s"
    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.output_type == "error"]
    assert not errors
    stderr = [o.text for c in nb.cells for o in c.get("outputs", [])
              if o.output_type == "stream" and o.name == "stderr"]
    assert not stderr, f"the notebook wrote to stderr: {stderr}"


# ------------------------------------------------------------------ its rich outputs

@pytest.mark.parametrize("line, elements", [("mech", ["M1", "M2", "K1", "B1", "K2", "B2", "Y"]),
                                            ("elec", ["C_M1", "C_M2", "L_K1", "R_B1", "L_K2", "R_B2", "V_Y"])])
def test_the_networks_are_drawn(executed, line, elements):
    svg = shown(executed[0], line)["image/svg+xml"]
    assert svg.startswith("<svg")
    assert all(f'id="label:{e}"' in svg for e in elements)


def test_the_result_shows_its_table_matching_netsim_run(executed, run_json):
    html = shown(executed[0], "res")["text/html"]
    assert "data:image/png;base64," in html
    rows = re.findall(r"<tr><td[^>]*>([^<]+)</td><td[^>]*>([^<]*)</td><td[^>]*>([^<]+)</td>", html)
    assert [r[0] for r in rows] == list(run_json)
    for probe, unit, rms in rows:
        assert unit == run_json[probe]["unit"]
        assert float(rms) == pytest.approx(run_json[probe]["rms"], rel=5e-6)


@pytest.mark.parametrize("line, ok", [("cmp", ["ok"] * 9), ("built_cmp", None)])
def test_the_comparisons_show_a_row_per_pair(executed, line, ok):
    html = shown(executed[0], line)["text/html"]
    verdicts = re.findall(r"<td[^>]*>(ok|NO)</td></tr>", html)
    assert len(verdicts) == 9
    if ok is not None:
        assert verdicts == ok
    else:       # the circuit as built differs beyond 1e-6 on every pair but the rail's own two
        assert verdicts.count("ok") == 2


def test_g_of_s_is_shown_in_latex_with_the_coefficients_of_netsim_tf(executed, tf_json):
    data = shown(executed[0], "G")
    assert {"text/latex", "text/html", "image/png"} <= set(data)
    m = re.fullmatch(r"\$\$G\(s\) = \\frac\{\\mathrm\{v\(body\)\}\}\{\\mathrm\{v\(rail\)\}\} = "
                     r"\\frac\{(.*)\}\{(.*)\}\$\$", data["text/latex"])
    assert m, data["text/latex"]
    for text, ref in ((m.group(1), tf_json["num"]), (m.group(2), tf_json["den"][1:])):
        coefs = [float(c) for c in re.findall(rf"({NUMBER})(?:\\,s|(?= [+-] )|$)", text)]
        assert coefs == pytest.approx(ref, rel=1e-9)
    sym = shown(executed[0], 'symbolic_transfer_function(mech, output="v(body)")')["text/latex"]
    assert "b_{1} b_{2}\\,s^{2}" in sym and "m_{1} m_{2}\\,s^{4}" in sym


# ------------------------------------------------------------------ its numbers

def test_tables_iv_and_v(printed, run_json):
    exact_a, built_a = paper(r"RMS body acceleration \(Table IV\), m/s² \| 1\.159 \| \*\*([\d.]+)\*\* \| ([\d.]+)")
    exact_v, built_v = paper(r"RMS body velocity = voltage on C1 \(Table V\), m/s or V \| 0\.15773 \| "
                             r"\*\*([\d.]+)\*\* \| ([\d.]+)")
    a, v = printed["RMS body acceleration a(body)"], printed["RMS body velocity v(body)"]
    assert near_paper(a, exact_a) and near_paper(v, exact_v)
    assert a == pytest.approx(run_json["a(body)"]["rms"], rel=1e-9)
    assert v == pytest.approx(run_json["v(body)"]["rms"], rel=1e-9)
    assert near_paper(printed["RMS body acceleration, circuit as built"], built_a)
    assert near_paper(printed["RMS body velocity, circuit as built"], built_v)


def test_table_iii_against_the_exact_analog(stdout):
    """The printed built/exact ratios are paper.md's table's (to its 2 decimals)."""
    for param, mech, elec in (("m1", "M1", "C1"), ("m2", "M2", "C2"), ("b1", "B1", "R1"), ("b2", "B2", "R2")):
        (pct,) = paper(rf"\| [\w ]+ {param} → {elec} \| [^|]+ \| [^|]+ \| [^|]+ \| ([-+][\d.]+) %")
        rows = [ln for ln in stdout if re.match(rf"^{mech} +-> {elec} ", ln)]
        assert len(rows) == 1, (mech, elec, stdout)
        assert rows[0].split()[-2] == pct, (rows[0], pct)


def test_the_analog_agrees_to_rounding(printed):
    assert printed["largest difference, relative to RMS"] <= 1e-9


def test_eq_22(printed, number_lists, tf_json):
    assert printed["largest relative difference from eq. (22)"] <= 1e-12
    num = paper(r"numerator \[([\d.]+), ([\d.]+), ([\d.]+)\]")
    den = paper(r"denominator \[1, ([\d.]+), ([\d.]+), ([\d.]+), ([\d.]+)\]")
    poles = paper(r"Poles (-[\d.]+), (-[\d.]+), (-[\d.]+), (-[\d.]+) s⁻¹")
    gains = paper(r"\|G\| = ([\d.]+) at the crank's 74 rpm \(1\.233 Hz\) and ([\d.]+) at its second "
                  r"harmonic; the largest gain is ([\d.]+) at ([\d.]+) Hz")
    for key, ref_paper, ref_json in (("numerator", num, tf_json["num"]),
                                     ("denominator", ["1"] + den, tf_json["den"]),
                                     ("poles (1/s)", poles, [p[0] for p in tf_json["poles"]])):
        got = number_lists[key]
        assert len(got) == len(ref_paper) and all(near_paper(g, r) for g, r in zip(got, ref_paper)), key
        assert got == pytest.approx(ref_json, rel=1e-9), key
    assert printed["DC gain"] == pytest.approx(1.0, rel=1e-9)
    for label, text in zip(("|G| at the crank's 74 rpm", "|G| at its second harmonic", "largest gain",
                            "largest gain at (Hz)"), gains):
        assert near_paper(printed[label], text), (label, printed[label], text)


def test_the_transfer_function_drives_the_same_motion(printed):
    """scipy's lsim of G(s) on the sampled rail velocity (linear between 1 ms samples) against
    the network's v(body): the interpolation error only (measured 6.8e-6 of the peak)."""
    assert printed["transfer function vs network, largest difference relative to the peak"] < 1e-5
