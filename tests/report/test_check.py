"""`netsim check`: validation without simulation, the explanation, the warnings, the exit statuses."""
from __future__ import annotations

import glob
import json
import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import netsim
from netsim.report.check import explain
from netsim.report.check_states import states
from netsim.report.si import fmt
from netsim.cli.main import main

REPO = Path(__file__).resolve().parents[2]
RAIL = str(REPO / "netlists" / "rail2dof_mech.yaml")
ALL = sorted(glob.glob(str(REPO / "netlists" / "**" / "*.yaml"), recursive=True)
             + glob.glob(str(REPO / "tests" / "others" / "*.yaml")))


def run(capsys, *argv):
    """cli.main in-process: (status, stdout, stderr)."""
    status = main(list(argv))
    out = capsys.readouterr()
    return status, out.out, out.err


def load(text: str, file="<check>"):
    """A netlist from text: HEAD (if given) then an indented body."""
    if text.startswith(HEAD):
        text = HEAD + textwrap.dedent(text[len(HEAD):]).lstrip("\n")
    return netsim.loads(textwrap.dedent(text).lstrip("\n"), file=file)


def warnings_of(text: str) -> list:
    """The warning lines `netsim check` gives for a netlist text."""
    return [n.line() for n in explain(load(text)).warnings]


HEAD = "netsim: 1\nname: t\ndomain: translational\n"


# ------------------------------------------------------------------ the summary


def test_rail_summary(capsys):
    status, out, err = run(capsys, "check", RAIL)
    assert status == 0, err
    for piece in ("rail2dof_mech", "domain translational", "nodes (3 + ground): body, bogie, rail",
                  "elements (7):", "A, across stores (2):", "T, through stores (2):",
                  "D, dissipators (2):", "across sources (1):", "displacement_source",
                  "states: order 4", "v(body), v(bogie)", "f(K1), f(K2)", "x(body), x(bogie), x(rail)",
                  "analysis transient: 0 .. 6 s", "probes (9)", "0 warnings; ready for netsim run"):
        assert piece in out, f"{piece!r} missing from:\n{out}"
    assert err == ""


def test_values_are_shown_with_units(capsys):
    _, out, _ = run(capsys, "check", str(REPO / "netlists" / "rail2dof_elec.yaml"))
    assert "7.94 mF" in out and "250 mH" in out and "1.738 ohm" in out
    assert fmt(1e-6, "F") == "1 uF" and fmt(400, "N/m") == "400 N/m" and fmt(1e-9, "kg") == "1 ug"


@pytest.mark.parametrize("path", ALL, ids=[os.path.relpath(p, REPO) for p in ALL])
def test_every_shipped_netlist_checks(capsys, path):
    cwd = os.getcwd()
    os.chdir(os.path.dirname(path))     # tables are relative to the netlist; names too
    try:
        status, out, err = run(capsys, "check", os.path.basename(path))
    finally:
        os.chdir(cwd)
    assert status == 0, err
    assert "error" not in err and "Traceback" not in err


def test_json(capsys):
    status, out, _ = run(capsys, "check", "--json", RAIL)
    d = json.loads(out)
    assert status == 0
    assert d["netlist"] == "rail2dof_mech" and d["states"]["order"] == 4
    assert d["elements"]["K1"] == {"type": "spring", "kind": "T", "nodes": ["bogie", "body"],
                                   "value": 400.0, "unit": "N/m"}
    assert d["warnings"] == [] and d["topology"] is None


def test_fast_and_light():
    """Well under a second of work; no scipy solvers, no matplotlib imported."""
    code = ("import sys, time; t = time.perf_counter(); from netsim.cli.main import main;"
            f" s = main(['check', {RAIL!r}]); dt = time.perf_counter() - t;"
            " heavy = sorted(m for m in sys.modules if m.startswith(('scipy.sparse', 'scipy.linalg',"
            " 'scipy.integrate', 'matplotlib')));"
            " print('RESULT', s, dt, heavy, file=sys.stderr)")
    t0 = time.monotonic()
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO)
    wall = time.monotonic() - t0
    line = next(ln for ln in p.stderr.splitlines() if ln.startswith("RESULT"))
    _, status, seconds, heavy = line.split(" ", 3)
    assert status == "0"
    assert heavy == "[]", f"heavy modules imported by check: {heavy}"
    assert wall < 5.0 and float(seconds) < 3.0, f"check took {wall:.2f} s ({seconds} s in-process)"


# ------------------------------------------------------------------ states


def test_states_series_springs_through_massless_node():
    net = load(HEAD + """
    elements:
      M: {type: mass, nodes: [body], m: 1 kg}
      K1: {type: spring, nodes: [ground, j], k: 100 N/m}
      K2: {type: spring, nodes: [j, body], k: 100 N/m}
    """)
    st = states(net)
    assert [s for s, _ in st["across"]] == ["v(body)"]
    assert len(st["through"]) == 1 and len(st["fixed_through"]) == 1
    assert st["order"] == 2


def test_states_capacitor_across_a_voltage_source_is_not_a_state():
    net = load("""
    netsim: 1
    name: c
    domain: electrical
    elements:
      V: {type: voltage_source, nodes: [a, 0], waveform: {shape: step, value: 1 V, at: 1 ms}}
      C0: {type: capacitor, nodes: [a, 0], C: 1 uF}
      R: {type: resistor, nodes: [a, b], R: 1 kohm}
      C1: {type: capacitor, nodes: [b, 0], C: 1 uF}
      L: {type: inductor, nodes: [b, 0], L: 1 mH}
    """)
    st = states(net)
    assert [s for s, _ in st["across"]] == ["v(b)"]
    assert [n for _, n in st["fixed_across"]] == ["C0"]
    assert [s for s, _ in st["through"]] == ["i(L)"]       # the electrical symbol


def test_states_integrals_follow_the_x_probes():
    net = netsim.load(RAIL)
    assert states(net)["integrals"] == ["x(body)", "x(bogie)", "x(rail)"]


# ------------------------------------------------------------------ warnings


def test_warning_unused_parameter():
    w = warnings_of(HEAD + """
    parameters:
      m1: 1 kg
      spare: 3 N/m
      k1: 2*spare
      nobody: 7
    elements:
      M: {type: mass, nodes: [a], m: m1}
      K: {type: spring, nodes: [a, 0], k: k1}
    """)
    assert len(w) == 1 and "'nobody'" in w[0] and ":8:" in w[0]


def test_warning_node_with_one_element():
    w = warnings_of(HEAD + """
    elements:
      M: {type: mass, nodes: [a], m: 1 kg}
      K: {type: spring, nodes: [a, ground], k: 100 N/m}
      B: {type: damper, nodes: [a, typo], b: 1 N*s/m}
    """)
    assert any("node 'typo' is connected to B only" in x and ":7:" in x for x in w), w


def test_warning_damper_only_node():
    w = warnings_of(HEAD + """
    elements:
      M: {type: mass, nodes: [a], m: 1 kg}
      K: {type: spring, nodes: [a, ground], k: 100 N/m}
      B1: {type: damper, nodes: [a, j], b: 1 N*s/m}
      B2: {type: damper, nodes: [j, ground], b: 1 N*s/m}
    """)
    assert any("node 'j' is joined only by dampers (B1, B2)" in x and "stiff" in x for x in w), w


def test_warning_suspicious_mass_and_stiffness():
    w = warnings_of(HEAD + """
    elements:
      M1: {type: mass, nodes: [a], m: 1 kg}
      M2: {type: mass, nodes: [b], m: 1.2 kg}
      M3: {type: mass, nodes: [c], m: 5000 kg}
      K1: {type: spring, nodes: [a, b], k: 100 N/m}
      K2: {type: spring, nodes: [b, c], k: 100 N/m}
      K3: {type: spring, nodes: [c, ground], k: 100 N/m}
    """)
    hit = [x for x in w if "M3 = 5000 kg" in x]
    assert hit and ":7:" in hit[0] and "larger" in hit[0], w
    assert not any("M1 =" in x or "M2 =" in x for x in w)


def test_warning_one_farad_beside_microfarads():
    w = warnings_of("""
    netsim: 1
    name: c
    domain: electrical
    elements:
      V: {type: voltage_source, nodes: [in, 0], waveform: {shape: step, value: 1 V, at: 1 ms}}
      R1: {type: resistor, nodes: [in, a], R: 1 kohm}
      C1: {type: capacitor, nodes: [a, 0], C: 1 uF}
      R2: {type: resistor, nodes: [a, b], R: 1 kohm}
      C2: {type: capacitor, nodes: [b, 0], C: 2.2 uF}
      R3: {type: resistor, nodes: [b, c], R: 1 kohm}
      C3: {type: capacitor, nodes: [c, 0], C: 1 F}
    """)
    assert any("C3 = 1 F" in x and ":11:" in x for x in w), w
    assert any("stiff" in x for x in w), w


def test_warning_two_values_far_apart():
    w = warnings_of(HEAD + """
    elements:
      M1: {type: mass, nodes: [a], m: 1 kg}
      M2: {type: mass, nodes: [b], m: 5000 kg}
      K1: {type: spring, nodes: [a, b], k: 100 N/m}
      K2: {type: spring, nodes: [b, ground], k: 100 N/m}
    """)
    assert any("M2 = 5000 kg" in x and "M1 = 1 kg" in x for x in w), w


def test_warning_stiff_tiny_mass():
    w = warnings_of(HEAD + """
    elements:
      M: {type: mass, nodes: [a], m: 1 kg}
      K: {type: spring, nodes: [a, ground], k: 100 N/m}
      Mt: {type: mass, nodes: [j], m: 1 mg}
      B: {type: damper, nodes: [a, j], b: 100 N*s/m}
      B2: {type: damper, nodes: [j, ground], b: 100 N*s/m}
    """)
    assert any("stiff" in x and "'j'" in x for x in w), w


def test_warning_source_fixes_an_a_kind_element_at_start():
    w = warnings_of(HEAD + """
    elements:
      M: {type: mass, nodes: [a], m: 1 kg}
      V: {type: velocity_source, nodes: [a, ground], waveform: 1 m/s}
    """)
    assert any("V is 1 m/s at t = 0, directly across M" in x for x in w), w


def test_no_warnings_on_the_rail():
    assert explain(netsim.load(RAIL)).warnings == []


# ------------------------------------------------------------------ errors and exit statuses


def test_input_error_exit_2(tmp_path, capsys):
    p = tmp_path / "bad.yaml"
    p.write_text(HEAD + "elements:\n  M: {type: mas, nodes: [a], m: 1 kg}\n")
    status, out, err = run(capsys, "check", str(p))
    assert status == 2 and out == ""
    assert err.startswith(f"{p}:5:") and "did you mean 'mass'" in err


def test_singular_network_keeps_exit_3_and_still_explains(tmp_path, capsys):
    """The contract's exit table: a singular network is status 3 (issue 5 says 2; the spec wins)."""
    p = tmp_path / "float.yaml"
    p.write_text(HEAD + "elements:\n  M: {type: mass, nodes: [a], m: 1 kg}\n"
                 "  K: {type: spring, nodes: [f1, f2], k: 1 N/m}\n")
    status, out, err = run(capsys, "check", str(p))
    assert status == 3
    assert "nodes (3 + ground)" in out and "singular" in out
    assert f"{p}:6:3: error:" in err and "'f1', 'f2'" in err


def test_warnings_alone_exit_0(tmp_path, capsys):
    p = tmp_path / "w.yaml"
    p.write_text(HEAD + "parameters:\n  unused: 1\nelements:\n  M: {type: mass, nodes: [a], m: 1 kg}\n"
                 "  K: {type: spring, nodes: [a, 0], k: 1 N/m}\n")
    status, out, err = run(capsys, "check", str(p))
    assert status == 0 and "1 warning;" in out
    assert f"{p}:5:3: warning: parameter 'unused'" in err


@pytest.mark.parametrize("analysis, fragment", [
    ("ac: {input: Q}", "input 'Q'"),
    ("ac: {points: many}", "points"),
    ("ac: {start: 1 m}", "frequency"),
    ("ac: {start: 10 Hz, stop: 1 Hz}", "above start"),
    ("ac: {outputs: [v(zz)]}", "no node 'zz'"),
    ("ac: {inputs: V}", "unknown field 'inputs'"),
    ("transfer_function: {output: v(nowhere)}", "no node 'nowhere'"),
    ("modes: {order: 2}", "unknown field 'order'"),
])
def test_frequency_analyses_are_validated(tmp_path, capsys, analysis, fragment):
    p = tmp_path / "f.yaml"
    p.write_text(HEAD + "elements:\n  M: {type: mass, nodes: [a], m: 1 kg}\n"
                 "  K: {type: spring, nodes: [a, 0], k: 1 N/m}\n"
                 "  V: {type: force_source, nodes: [0, a], waveform: 1 N}\n"
                 f"analyses:\n  {analysis}\n")
    status, _, err = run(capsys, "check", str(p))
    assert status == 2, err
    assert err.startswith(f"{p}:9:") and fragment in err, err


@pytest.mark.parametrize("extra, fragment, line", [
    ("scale: 3", "'scale' must be", 3),
    ("scale: {across: 2, thru: 1}", "unknown key 'thru'", 3),
    ("analog_of: [a]", "'analog_of' must be", 3),
    ("analog_of: x.yaml\nmap: {zz: q}", "map: 'zz' is no node", 4),
])
def test_analog_keys_are_validated(tmp_path, capsys, extra, fragment, line):
    """`netsim run` ignores map/scale; check reads them as `netsim compare` would."""
    p = tmp_path / "a.yaml"
    p.write_text(f"netsim: 1\nname: a\n{extra}\nelements:\n  M: {{type: mass, nodes: [a], m: 1 kg}}\n"
                 "  K: {type: spring, nodes: [a, 0], k: 1 N/m}\n")
    status, _, err = run(capsys, "check", str(p))
    assert status == 2 and fragment in err and err.startswith(f"{p}:{line}:"), err


def test_map_without_analog_of_warns():
    w = warnings_of(HEAD + """
    map: {a: b}
    elements:
      M: {type: mass, nodes: [a], m: 1 kg}
      K: {type: spring, nodes: [a, 0], k: 1 N/m}
    """)
    assert any("'map' is used only with 'analog_of'" in x for x in w), w


def test_check_summarises_a_large_network(tmp_path, capsys):
    """`netsim check` on 300 masses lists the first few of each kind and says how many more
    (a 10^5-element netlist printed over a megabyte); --json keeps them all."""
    import json

    from netsim.cli.main import main

    lines = ["netsim: 1", "name: big", "domain: translational", "elements:",
             "  F: {type: force_source, nodes: [ground, m1], waveform: 1}"]
    for k in range(1, 301):
        lines += [f"  K{k}: {{type: spring, nodes: [m{k}, m{k + 1}], k: 10}}",
                  f"  M{k}: {{type: mass, nodes: [m{k}], m: 1}}"]
    lines += ["  M301: {type: mass, nodes: [m301], m: 1}"]
    path = tmp_path / "big.yaml"
    path.write_text("\n".join(lines))
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out
    assert "... (281 more; `netsim check --json` lists them all)" in out   # 301 masses
    assert "... (261 more)" in out and len(out) < 20000                    # 301 nodes listed 40
    assert main(["check", str(path), "--json"]) == 0
    assert len(json.loads(capsys.readouterr().out)["elements"]) == 602
