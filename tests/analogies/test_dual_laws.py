"""`netsim dual` of networks with laws and switched elements (contract extension B4).

References, each independent of netsim.analogies:
- the source netlist itself: `netsim compare NET DUAL.yaml` through the CLI at the contract's
  default tolerance 1e-6 (relative to each source probe's RMS), at S = 1 and S = 100;
- the laws written here from the netlists' numbers (numpy): the dual's compiled law at a few
  points is g(x)/S, its exact derivative g'(x)/S (λ = x·1 V·s/m, u = v·1 V·s/m), to 1e-12;
- the netlists' own text: a refusal points at the line and column of the element or law.
"""
from __future__ import annotations

import os
import re
import shutil
import textwrap

import numpy as np
import pytest

import netsim
from netsim.cli.main import main
from netsim.model import library
from netsim.model.kinds import LAW_A, LAW_D, LAW_T

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "netlists")


def _path(name):
    return os.path.join(HERE, f"{name}.yaml")


def _dual(name_or_path, tmp_path, *args, out="dual.yaml"):
    src = name_or_path if os.path.isabs(name_or_path) else _path(name_or_path)
    dst = str(tmp_path / out)
    assert main(["dual", src, *args, "-o", dst]) == 0
    return dst


def _where(name, key, element):
    """(line, col) of `key`'s value in `element`'s one-line entry of netlist `name`."""
    with open(_path(name)) as fh:
        for i, line in enumerate(fh, 1):
            if re.match(rf"\s*{re.escape(element)}:", line):
                if key is None:
                    return i, line.index(element) + 1
                return i, line.index(f"{key}:") + len(key) + 3
    raise AssertionError(f"{element} not in {name}")


@pytest.mark.parametrize("scale", ["1", "100"])
@pytest.mark.parametrize("name", ["duffing", "quad_damper", "shockley_rc", "linear_law", "dcm_law",
                                  "hydraulic_laws", "thermal_law", "duffing_initial"])
def test_cli_dual_of_laws_then_compare(name, scale, tmp_path, capsys):
    """The mobility dual of a network with laws runs and equals the source's probes scaled
    by S, every pair within the default tolerance (1e-6 of the source probe's RMS)."""
    out = _dual(name, tmp_path, "--scale", scale)
    capsys.readouterr()
    assert main(["compare", _path(name), out]) == 0
    text = capsys.readouterr().out
    assert "every pair within tolerance" in text
    rels = [float(row.split()[-2]) for row in text.splitlines() if "<->" in row and row.endswith(" ok")]
    assert rels and max(rels) <= 1e-6


@pytest.mark.parametrize("scale", [1.0, 100.0])
def test_spring_law_becomes_inductor_law_g_over_S(scale, tmp_path):
    """Duffing's spring f = k1 x + k3 x^3 becomes i = (k1 λ + k3 λ^3)/S, and its exact
    derivative (k1 + 3 k3 λ^2)/S: λ in V·s standing for x in m at 1 V·s per m."""
    dual = netsim.load(_dual("duffing", tmp_path, "--scale", repr(scale)))
    el = dual.elements["L_K"]
    assert el.etype.name == "inductor" and el.kind == LAW_T and el.law is not None
    lam = np.array([-0.04, -0.01, 0.0, 0.003, 0.025, 0.05])
    g, dg = el.law(lam)
    k1, k3 = 400.0, 2e6                                     # duffing.yaml's numbers
    np.testing.assert_allclose(g, (k1 * lam + k3 * lam ** 3) / scale, rtol=1e-12, atol=0)
    np.testing.assert_allclose(dg, (k1 + 3 * k3 * lam ** 2) / scale, rtol=1e-12, atol=0)


def test_damper_and_diode_laws_direct_evaluation(tmp_path):
    """A quadratic damper f = c2 v|v| becomes i = c2 u|u|/S; the dual of a Shockley diode
    (a law netsim wrote from `model: shockley`) and of a resistor law become damper laws
    f = S·i(u), their constants written in."""
    S = 100.0
    q = netsim.load(_dual("quad_damper", tmp_path, "--scale", "100", out="q.yaml"))
    u = np.array([-1.5, -0.2, 0.0, 0.1, 0.7])
    el = q.elements["R_B"]
    assert el.kind == LAW_D
    np.testing.assert_allclose(el.law(u)[0], 30.0 * u * np.abs(u) / S, rtol=1e-12, atol=0)
    np.testing.assert_allclose(el.law(u)[1], 60.0 * np.abs(u) / S, rtol=1e-12, atol=0)
    m = netsim.load(_dual("shockley_rc", tmp_path, "--scale", "100", out="m.yaml"))
    v = np.array([-1.0, 0.0, 0.3, 0.6, 0.75])
    d1, d2 = m.elements["B_D1"], m.elements["B_D2"]
    assert d1.etype.name == d2.etype.name == "damper" and d1.kind == d2.kind == LAW_D
    np.testing.assert_allclose(d1.law(v)[0], S * 1e-12 * np.expm1(v / (1.5 * 0.02585)),
                               rtol=1e-12, atol=1e-25)
    np.testing.assert_allclose(d2.law(v)[0], S * 1e-14 * np.expm1(v / 0.02585),
                               rtol=1e-12, atol=1e-25)


def test_dual_law_units_are_checked(tmp_path, capsys):
    """The dual's law is read like any law: its scale's units are what makes it give A (a
    current law given N·V^-1 instead of N·A^-1 is an input error naming both units)."""
    out = _dual("duffing", tmp_path, "--scale", "100")
    text = open(out).read()
    assert "current: " in text and "(100 N·A^-1)" in text
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("(100 N·A^-1)", "(100 N·V^-1)"))
    capsys.readouterr()
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "error:" in err and "Traceback" not in err and " A" in err


def test_round_trip_mechanical_electrical_mechanical(tmp_path, capsys):
    """mech -> elec -> mech at S = 100 gives the original law text back (the scale and the
    variable's unit ratio undone), equal to the original at a few points (1e-12), and the
    second dual compares with the first within tolerance."""
    elec = _dual("duffing", tmp_path, "--scale", "100", out="e.yaml")
    back = _dual(elec, tmp_path, "--scale", "100", out="m.yaml")
    assert 'force: "k1*x + k3*x^3"' in open(back).read()
    el = netsim.load(back).elements["K"]
    assert el.etype.name == "spring" and el.kind == LAW_T
    x = np.array([-0.03, 0.0, 0.01, 0.04])
    np.testing.assert_allclose(el.law(x)[0], 400.0 * x + 2e6 * x ** 3, rtol=1e-12, atol=1e-15)
    capsys.readouterr()
    assert main(["compare", elec, back]) == 0
    assert "every pair within tolerance" in capsys.readouterr().out


def test_linear_law_written_as_law_or_parameter(tmp_path, capsys):
    """A linear law is written as a law under mobility (its text rewritten) and as the
    parameter it stands for under impedance (C = S/k); both compare within tolerance."""
    mob = open(_dual("linear_law", tmp_path, out="m.yaml")).read()
    assert re.search(r"L_K: \{type: inductor.*current: ", mob)
    imp = _dual("linear_law", tmp_path, "--analogy", "impedance", "--scale", "100", out="i.yaml")
    text = open(imp).read()
    assert re.search(r"C_K: \{type: capacitor.* C: ", text) and "current:" not in text
    capsys.readouterr()
    assert main(["compare", _path("linear_law"), imp]) == 0
    assert "every pair within tolerance" in capsys.readouterr().out


@pytest.mark.parametrize("name,element,key", [
    ("duffing", "K", "force"), ("dcm_law", "K1", "torque"), ("shockley_rc", "D1", "model")])
def test_impedance_of_a_law_is_refused_at_the_law(name, element, key, capsys):
    """Under impedance the first nonlinear law is an input error at its text, exit 2,
    suggesting --analogy mobility."""
    assert main(["dual", _path(name), "--analogy", "impedance"]) == 2
    err = capsys.readouterr().err
    line, col = _where(name, key, element)
    assert err.startswith(f"{_path(name)}:{line}:{col}: error: element {element}: its law")
    assert "--analogy mobility" in err and "Traceback" not in err


@pytest.mark.parametrize("analogy", ["mobility", "impedance"])
def test_switched_element_is_refused_naming_it(analogy, capsys):
    """A stop has no analog: exit 2 at the element, naming it, under either analogy."""
    assert main(["dual", _path("stop_mass"), "--analogy", analogy]) == 2
    err = capsys.readouterr().err
    line, col = _where("stop_mass", None, "S")
    assert err.startswith(f"{_path('stop_mass')}:{line}:{col}: error: element S: a stop is a"
                          " switched element")
    assert "Traceback" not in err


def test_capacitor_law_has_no_mechanical_analog(tmp_path, capsys):
    """A capacitor law's mobility analog would be a mass law, which B1 does not define:
    exit 2 at the law."""
    net = tmp_path / "caplaw.yaml"
    net.write_text("netsim: 1\nname: caplaw\nelements:\n"
                   "  I1: {type: current_source, nodes: [a, ground], waveform: {shape: step, value: 1 mA}}\n"
                   "  C1: {type: capacitor, nodes: [a, ground], charge: 1 uF*v + 1e-8 A*s/V^3*v^3}\n"
                   "  R1: {type: resistor, nodes: [a, ground], R: 1 kohm}\nprobes: [v(a)]\n")
    assert main(["dual", str(net)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{net}:5:53: error: element C1: its law has no analog: its analog,"
                          " a mass, has no law")


def test_hydraulic_capacitance_law_becomes_charge_law(tmp_path):
    """A fluid capacitance's volume law V = c1 p + c3 p^3 becomes a capacitor's charge law
    q = (c1 u + c3 u^3)/S (an A-kind law, through netsim.analogies.multi), S = 1e6 m^3/(A·s)."""
    S = 1e6
    dual = netsim.load(_dual("hydraulic_laws", tmp_path, "--scale", "1e6"))
    el = dual.elements["C_C"]
    assert el.etype.name == "capacitor" and el.kind == LAW_A
    u = np.array([-3e5, -1e4, 0.0, 5e4, 2e5])
    c1, c3 = 1e-9, 1e-20                                   # hydraulic_laws.yaml's numbers
    np.testing.assert_allclose(el.law(u)[0], (c1 * u + c3 * u ** 3) / S, rtol=1e-12, atol=0)
    np.testing.assert_allclose(el.law(u)[1], (c1 + 3 * c3 * u ** 2) / S, rtol=1e-12, atol=0)


MOUNT = """\
    # A hardening mount: a cubic spring law beside a damper law, between two ports.
    part: hard_mount
    domain: translational
    ports: [top, bottom]
    parameters:
      k1: null
      k3: 1e6 N/m^3
      c2: 5 N*s^2/m^2
    elements:
      K: {type: spring, nodes: [top, bottom], force: k1*x + k3*x^3}
      B: {type: damper, nodes: [top, bottom], force: c2*v*abs(v) + 1 N*s/m*v}
"""

MOUNTED = """\
netsim: 1
name: mounted
parameters: {k1: 300 N/m}
elements:
  F:  {type: force_source, nodes: [body, ground], waveform: {shape: sine, amplitude: 15 N, frequency: 3 Hz}}
  M:  {type: mass, nodes: [body], m: 1 kg}
  S:  {type: part, part: hard_mount, ports: {top: body, bottom: ground}, k1: 500 N/m}
probes: [v(body), x(body), f(S.K), f(S.B)]
analyses:
  transient: {stop: 1 s, step: 1 ms}
"""


@pytest.fixture
def mount_library(tmp_path, monkeypatch):
    """components/ copied with a part of laws added, NETSIM_COMPONENTS pointed at the copy."""
    folder = tmp_path / "components"
    shutil.copytree(library.components_dir(), folder)
    (folder / "parts" / "hard_mount.yaml").write_text(textwrap.dedent(MOUNT))
    monkeypatch.setenv("NETSIM_COMPONENTS", str(folder))
    library.clear_caches()
    yield folder
    monkeypatch.delenv("NETSIM_COMPONENTS")
    library.clear_caches()


def test_laws_inside_a_part_have_their_constants_written_in(mount_library, tmp_path, capsys):
    """A part's law reads the part's parameters (k1 = 500 N/m on the instance, not the
    netlist's 300): the dual writes them in as quantities; i = (500 λ + 1e6 λ^3)/S, and the
    dual compares within tolerance."""
    src = tmp_path / "mounted.yaml"
    src.write_text(MOUNTED)
    out = _dual(str(src), tmp_path, "--scale", "100")
    el = netsim.load(out).elements["L_S_K"]
    lam = np.array([-0.05, 0.0, 0.02])
    np.testing.assert_allclose(el.law(lam)[0], (500.0 * lam + 1e6 * lam ** 3) / 100.0,
                               rtol=1e-12, atol=0)
    capsys.readouterr()
    assert main(["compare", str(src), out]) == 0
    assert "every pair within tolerance" in capsys.readouterr().out


@pytest.mark.parametrize("analogy", ["mobility", "impedance"])
def test_switched_element_of_an_unconverted_domain_is_copied(analogy, tmp_path, capsys):
    """An ideal diode in the electrical part of a loudspeaker needs no analog: only the
    mechanical part is converted, the diode copied as it is; compare within tolerance."""
    out = _dual("speaker_diode", tmp_path, "--analogy", analogy, "--scale", "10")
    assert re.search(r"\n  Dd: \{type: diode, .*vf: ", open(out).read())
    capsys.readouterr()
    assert main(["compare", _path("speaker_diode"), out]) == 0
    assert "every pair within tolerance" in capsys.readouterr().out


def test_law_of_an_unconverted_domain_is_copied(tmp_path, capsys):
    """A Shockley diode in the electrical part is copied as it is (under impedance too: it
    is not converted); the mobility analog compares within tolerance."""
    imp = _dual("speaker_shockley", tmp_path, "--analogy", "impedance", out="i.yaml")
    assert re.search(r"\n  Dd: \{type: diode, .*model: \"shockley\"", open(imp).read())
    out = _dual("speaker_shockley", tmp_path, "--scale", "10")
    capsys.readouterr()
    assert main(["compare", _path("speaker_shockley"), out]) == 0
    assert "every pair within tolerance" in capsys.readouterr().out


def test_switched_element_of_a_converted_domain_is_refused(tmp_path, capsys):
    """A stop on the cone of a loudspeaker (the mechanical part is converted, through
    netsim.analogies.multi) is an input error at the stop, exit 2."""
    text = open(_path("speaker_diode")).read()
    net = tmp_path / "stopped.yaml"
    net.write_text(text.replace("probes:", "  St: {type: stop, nodes: [cone, ground], k: 1e5 N/m,"
                                " upper: 1 mm}\nprobes:"))
    line = net.read_text().splitlines().index(next(
        ln for ln in net.read_text().splitlines() if ln.startswith("  St:"))) + 1
    assert main(["dual", str(net)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{net}:{line}:3: error: element St: a stop is a switched element")


def test_dual_law_starts_at_g_of_the_initial_flux(tmp_path):
    """Released from x0 = 0.03 m, the spring's force starts at k1 x0 + k3 x0^3 = 66 N and
    the dual inductor's current at 66 N / S (S = 100), the dual's λ0 = 0.03 V·s."""
    dual = netsim.load(_dual("duffing_initial", tmp_path, "--scale", "100"))
    res = netsim.simulate(dual)
    x0 = 0.03
    assert res["x(body)"][0] == pytest.approx(x0, rel=1e-12)
    assert res["i(L_K)"][0] == pytest.approx((400.0 * x0 + 2e6 * x0 ** 3) / 100.0, rel=1e-12)
