"""`netsim run` of `analyses: {operating_point: {}}` (B3): its JSON keys and values, the
summary's table, exit 3 for a free body under a net force, exit 2 for a field it does not
take. References: the closed-form sag m·g/k and the divider's 10·R2/(R1 + R2)."""
from __future__ import annotations

import json

import pytest

from netsim.cli.main import main

SAG = """netsim: 1
name: sag
domain: translational
elements:
  M1: {type: mass, nodes: [body], m: 2 kg}
  K1: {type: spring, nodes: [body, ground], k: 1000 N/m}
  W:  {type: force_source, nodes: [ground, body], waveform: {shape: constant, value: -19.62 N}}
analyses:
  operating_point: {}
"""

DIVIDER = """netsim: 1
name: divider
domain: electrical
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: constant, value: 10 V}}
  R1: {type: resistor, nodes: [in, out], R: 3 kohm}
  R2: {type: resistor, nodes: [out, ground], R: 1 kohm}
  C1: {type: capacitor, nodes: [out, ground], C: 1 uF}
  L1: {type: inductor, nodes: [in, out2], L: 1 mH}
  R3: {type: resistor, nodes: [out2, ground], R: 2 kohm}
analyses:
  operating_point: {}
"""


def run(tmp_path, text, *extra):
    path = tmp_path / "net.yaml"
    path.write_text(text)
    return main(["run", str(path), "--out", str(tmp_path / "out"), *extra])


def test_json_keys_and_values(tmp_path, capsys):
    assert run(tmp_path, SAG, "--json") == 0
    op = json.loads(capsys.readouterr().out)["analyses"]["operating_point"]
    assert set(op) == {"across", "integral", "through", "modes"}
    assert op["across"] == {"v(body)": 0.0}
    assert op["integral"]["x(body)"] == pytest.approx(-19.62 / 1000, rel=1e-12)
    assert op["through"]["f(K1)"] == pytest.approx(-19.62, rel=1e-12)
    assert op["through"]["f(M1)"] == 0.0 and op["modes"] == {}


def test_electrical_keys_use_the_domain_symbols(tmp_path, capsys):
    assert run(tmp_path, DIVIDER, "--json") == 0
    op = json.loads(capsys.readouterr().out)["analyses"]["operating_point"]
    assert op["across"]["v(out)"] == pytest.approx(2.5, rel=1e-12)
    assert op["across"]["v(out2)"] == pytest.approx(10.0, rel=1e-12)   # L1 a short
    assert op["through"]["i(L1)"] == pytest.approx(5e-3, rel=1e-12)
    assert op["through"]["i(C1)"] == 0.0
    assert op["integral"] == {}       # no node at 0 V that a through store ties


def test_summary_table(tmp_path, capsys):
    assert run(tmp_path, SAG) == 0
    out = capsys.readouterr().out
    assert "operating point" in out.splitlines()[0]
    rows = {line.split()[0]: line.split()[1:] for line in out.splitlines()[1:]}
    assert float(rows["x(body)"][0]) == pytest.approx(-0.01962, rel=1e-6)
    assert rows["x(body)"][1] == "m" and rows["f(K1)"][1] == "N"
    starts = {line.index(line.split()[1]) + len(line.split()[1]) for line in out.splitlines()[1:]}
    assert len(starts) == 1           # the values end in one column


def test_free_mass_under_a_net_force_exits_3(tmp_path, capsys):
    text = SAG.replace("  K1: {type: spring, nodes: [body, ground], k: 1000 N/m}\n", "")
    assert run(tmp_path, text) == 3
    err = capsys.readouterr().err
    assert "no unique equilibrium: M1 is free under a net force of -19.62 N" in err
    assert "Traceback" not in err


def test_a_field_is_an_input_error(tmp_path, capsys):
    assert run(tmp_path, SAG.replace("operating_point: {}", "operating_point: {tol: 1}")) == 2
    err = capsys.readouterr().err
    assert "net.yaml:" in err and "operating_point: unknown field 'tol'" in err
