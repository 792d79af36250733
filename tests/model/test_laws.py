"""Netlists with laws (contract extension B1): the Element each law gives, and every bad law
through the command line (exit 2, `FILE:LINE:COL: error:` at the law's token).

References: the contract's table of B1 (which variable, which unit, which kind) and the
base contract's parameters (k = slope, b = slope, R = 1/slope, L = 1/slope, C = slope),
computed by hand here; values compared to 1e-15 relative (one rounding in 1/slope).
"""
from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest

import netsim
from conftest import run, run_netsim
from netsim.errors import InputError, Pos
from netsim.model import kinds
from netsim.model.laws import law_from_text, law_units
from netsim.read.law_code import LawCode

HEAD = "netsim: 1\nname: laws\n"
PARAMS = "parameters: {k1: 400 N/m, k3: 2e6 N/m^3, c2: 30 N*s^2/m^2, b1: 57.53 N*s/m}\n"


def load(elements: str, params: str = PARAMS, domain: str = "translational"):
    text = HEAD + f"domain: {domain}\n" + params + "elements:\n" + textwrap.indent(
        textwrap.dedent(elements), "  ")
    return netsim.loads(text, file="laws.yaml")


def test_cubic_spring_is_a_law_of_x():
    el = load("K1: {type: spring, nodes: [a, b], force: k1*x + k3*x^3}\n").elements["K1"]
    assert el.value is None and el.kind == kinds.LAW_T and el.etype.name == "spring"
    assert isinstance(el.law, LawCode) and el.law.variable == "x" and el.law.linear_slope is None
    z = np.array([-0.01, 0.0, 0.003])
    g, dg = el.law(z)
    np.testing.assert_allclose(g, 400 * z + 2e6 * z ** 3, rtol=1e-15)
    np.testing.assert_allclose(dg, 400 + 6e6 * z ** 2, rtol=1e-15)
    assert el.raw["force"] == "k1*x + k3*x^3"                    # kept for writers


def test_quadratic_damper_is_a_law_of_v():
    el = load("B1: {type: damper, nodes: [a, b], force: c2*v*abs(v)}\n").elements["B1"]
    assert el.value is None and el.kind == kinds.LAW_D and el.law.variable == "v"
    assert el.law(-0.2) == pytest.approx((-30 * 0.04, 30 * 0.4), rel=1e-15)


def test_diode_law_on_a_resistor():
    el = load("D1: {type: resistor, nodes: [a, b], current: 1e-14 A*(exp(v/25.85 mV) - 1)}\n",
              params="", domain="electrical").elements["D1"]
    assert el.kind == kinds.LAW_D and el.value is None
    g, dg = el.law(0.6)
    assert g == pytest.approx(1e-14 * math.expm1(0.6 / 0.02585), rel=1e-13)
    assert dg == pytest.approx(1e-14 / 0.02585 * math.exp(0.6 / 0.02585), rel=1e-14)


def test_capacitor_charge_law_is_a_law_kind_of_its_own():
    el = load("C1: {type: capacitor, nodes: [a, b], charge: 1 uF*v + 2 nF/V*v^2}\n",
              params="", domain="electrical").elements["C1"]
    assert el.kind == kinds.LAW_A and el.value is None
    assert el.law(3.0) == pytest.approx((1e-6 * 3 + 2e-9 * 9, 1e-6 + 4e-9 * 3), rel=1e-15)
    assert law_units(el.etype) == ("v", "V", "A*s")


@pytest.mark.parametrize("entry, domain, value", [
    ("{type: spring, nodes: [a, b], force: 2*k1*x}", "translational", 800.0),        # k
    ("{type: damper, nodes: [a, b], force: b1*v/2}", "translational", 57.53 / 2),     # b
    ("{type: resistor, nodes: [a, b], current: v/(50 ohm)}", "electrical", 50.0),    # R
    ("{type: inductor, nodes: [a, b], current: x/(2 mH)}", "electrical", 2e-3),      # L
    ("{type: capacitor, nodes: [a, b], charge: 4.7 uF*v}", "electrical", 4.7e-6),    # C
    ("{type: torsion_spring, nodes: [a, b], torque: 3 N*m/rad*x}", "rotational", 3.0),
    ("{type: fluid_capacitance, nodes: [a, 0], volume: 2e-9 m^3/Pa*v}", "hydraulic", 2e-9),
    ("{type: thermal_resistance, nodes: [a, b], heat: v/(4 K/W)}", "thermal", 4.0),
    ("{type: spring, nodes: [a, b], force: k1*(x - 1 mm) + 0.4 N}", "translational", 400.0),
])
def test_a_linear_law_is_the_linear_element(entry, domain, value):
    el = load(f"E: {entry}\n", domain=domain).elements["E"]
    assert el.law is None and el.kind in (kinds.A, kinds.T, kinds.D)
    assert el.value == pytest.approx(value, rel=1e-15)


def test_a_linear_law_and_its_parameter_give_the_same_p():
    a = load("K: {type: spring, nodes: [a, b], force: k1*x}\n").elements["K"]
    b = load("K: {type: spring, nodes: [a, b], k: k1}\n").elements["K"]
    assert a.value == b.value == 400.0 and a.p == b.p and a.etype == b.etype


@pytest.mark.parametrize("law", ["-k1*x", "0*k1*x", "k1*(x - 1 mm)", "k1*x + 0*k3*x^3"])
def test_laws_that_stay_laws(law):
    el = load(f"K: {{type: spring, nodes: [a, b], force: {law}}}\n").elements["K"]
    assert el.law is not None and el.value is None and el.kind == kinds.LAW_T


def test_law_inside_a_block_mapping_and_quoted():
    net = load("K1:\n  type: spring\n  nodes: [a, b]\n  force: 'k1*x + k3*x^3'\n"
               "K2: {type: spring, nodes: [b, 0], force: \"k1*x^3/(1 m^2)\"}\n")
    assert net.elements["K1"].kind == net.elements["K2"].kind == kinds.LAW_T


def test_the_law_kind_copy_keeps_everything_else():
    el = load("K1: {type: spring, nodes: [a, b], force: k3*x^3}\n").elements["K1"]
    base = netsim.model.library.element_types()["spring"]
    assert el.etype.kind == kinds.LAW_T
    assert {f: getattr(el.etype, f) for f in ("name", "domain", "param", "unit", "law", "ports")} \
        == {f: getattr(base, f) for f in ("name", "domain", "param", "unit", "law", "ports")}


def test_a_hidden_parameter_is_a_warning_at_the_law():
    net = load("K1: {type: spring, nodes: [a, b], force: k1*x}\n",
               params="parameters: {k1: 400 N/m, x: 2 mm}\n")
    assert net.elements["K1"].value == 400.0
    notes = [n for n in net.warnings if "hidden" in n.message]
    assert len(notes) == 1
    assert notes[0].pos == Pos("laws.yaml", 6, 47)             # at the x of the law
    assert "the parameter 'x' is hidden in the law" in notes[0].message


def test_a_law_of_v_may_read_a_parameter_called_x():
    el = load("B: {type: damper, nodes: [a, b], force: x*v}\n",
              params="parameters: {x: 5 N*s/m}\n").elements["B"]
    assert el.value == 5.0 and not el.law


def test_law_from_text_shockley_on_a_d_kind_copy():
    import dataclasses

    from netsim.model.library import element_types
    from netsim.model.network import Element
    from netsim.read.expr import evaluate

    et = dataclasses.replace(element_types()["resistor"], kind=kinds.D)
    el = Element("D1", et, ("a", "b"), Pos("d.yaml", 3, 3))
    env = {"is": evaluate("1e-12 A"), "n": evaluate("1.5"), "vt": evaluate("25.85 mV")}
    law_from_text(el, "is*(exp(v/(n*vt)) - 1)", env, Pos("d.yaml", 3, 3), "element D1")
    assert el.kind == kinds.LAW_D and el.value is None
    g, dg = el.law(0.5)
    assert g == pytest.approx(1e-12 * math.expm1(0.5 / (1.5 * 0.02585)), rel=1e-13)
    assert dg == pytest.approx(1e-12 / (1.5 * 0.02585) * math.exp(0.5 / (1.5 * 0.02585)),
                               rel=1e-14)
    with pytest.raises(InputError) as exc:
        law_from_text(el, "is*(exp(v/(n*vt)) - 1)", {}, Pos("d.yaml", 3, 3), "element D1")
    assert exc.value.pos == Pos("d.yaml", 3, 3) and "undefined parameter 'is'" in exc.value.message


# ---------------------------------------------------------------- bad laws, through the CLI

BAD = HEAD + "domain: translational\n" + PARAMS + (
    "elements:\n"
    "  M1: {type: mass, nodes: [body], m: 1 kg}\n"
    "  K1: {type: spring, nodes: [body, ground], LAW}\n"
    "analyses:\n  transient: {stop: 1 s, step: 10 ms}\n")


def check_error(tmp_path, law: str, col: int, *needles: str, command="check"):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD.replace("LAW", law))
    status, out, err = run([command, path])
    assert status == 2, err
    lines = err.strip().splitlines()
    assert lines[0].startswith(f"{path}:7:{col}: error: "), lines
    assert "Traceback" not in err
    for n in needles:
        assert n in lines[0], lines[0]
    return lines[0]


def test_cli_law_of_the_wrong_dimension(tmp_path):
    check_error(tmp_path, "force: k1", 52, "element K1 force: the law gives N/m; a spring's law "
                "must give N for x in m")


def test_cli_a_damper_law_on_a_spring_names_damper(tmp_path):
    line = check_error(tmp_path, "force: k1*x + b1*v", 62, "a spring's law is of x, its "
                       "deflection", "a law of v is a damper's")
    assert "type: damper" in line


def test_cli_a_spring_law_on_a_damper_names_spring(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD.replace("type: spring", "type: damper").replace("LAW", "force: k1*x"))
    status, _, err = run(["check", path])
    assert status == 2 and err.startswith(f"{path}:7:55: error: element K1 force: a damper's "
                                          "law is of v")
    assert "a law of x is a spring's" in err


def test_cli_law_undefined_at_rest(tmp_path):
    check_error(tmp_path, "force: k1*1 m*log(x/1 m)", 59,
                "the law is not defined at rest (x = 0): log of a value that is not positive")


def test_cli_log_of_a_length_is_a_dimension_mistake_first(tmp_path):
    check_error(tmp_path, "force: 1 N*log(x)", 56, "log needs a dimensionless value, given m")


def test_cli_parameter_and_law_together(tmp_path):
    check_error(tmp_path, "k: k1, force: k1*x", 59, "give either 'k' or 'force' (a law), not both")


def test_cli_undefined_parameter_in_a_law_with_a_hint(tmp_path):
    check_error(tmp_path, "force: k1*x + k4*x^3", 59, "undefined parameter 'k4'", "did you mean")


def test_cli_quoted_law_column_counts_the_quote(tmp_path):
    check_error(tmp_path, "force: \"k1*x + k4*x^3\"", 60, "undefined parameter 'k4'")


def test_cli_syntax_error_in_a_law(tmp_path):
    check_error(tmp_path, "force: k1*(x -", 59, "unexpected end of expression")  # at the end


def test_cli_a_law_that_is_no_expression(tmp_path):
    check_error(tmp_path, "force: [k1]", 52, "expected a law")


def test_cli_run_reports_the_same_error_in_a_subprocess(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD.replace("LAW", "force: k1"))
    p = run_netsim(["run", path, "--out", tmp_path])
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert p.stderr.startswith(f"{path}:7:52: error: element K1 force: the law gives N/m")
    assert not list(tmp_path.glob("*.csv"))


def test_set_overrides_reach_the_law():
    text = HEAD + "domain: translational\n" + PARAMS + (
        "elements:\n  K1: {type: spring, nodes: [a, b], force: k1*x + k3*x^3}\n"
        "  K2: {type: spring, nodes: [a, b], force: k1*x}\n")
    net = netsim.loads(text, file="laws.yaml", overrides={"k1": "800 N/m", "k3": "1 N/mm^3"})
    assert net.elements["K1"].law.consts == pytest.approx((800.0, 1e9, 3.0), rel=1e-15)
    assert net.elements["K2"].value == 800.0
    plain = netsim.loads(text, file="laws.yaml")
    assert plain.elements["K1"].law.shape == net.elements["K1"].law.shape   # one batch
    assert plain.elements["K1"].law.consts == (400.0, 2e6, 3.0)
