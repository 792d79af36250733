"""What a student hits in the first hour, and the hardening of values and YAML reading.

Items of the issues "What a student hits in the first hour" (4, 6, 8, 17) and "Hardening"
(8, 9, 10, 11). References:

* textbook single-degree-of-freedom relations k = m·ωn², c = 2ζ·m·ωn, f = ωn/2π, with the
  radian dimensionless (SI Brochure, 9th ed., 2.3.4: rad = m/m = 1);
* the contract (netlist-format.md): a sine's `frequency` is cycles per second, rad/s and
  rpm converted with their 2π; a crank `speed` in Hz is revolutions per second; `ground`,
  `gnd` and `0` are the reference node; input errors are `FILE:LINE:COL: error:` (exit 2);
* IEEE 754 binary64: the smallest normal number is 2**-1022 = 2.2250738585072014e-308.
"""
from __future__ import annotations

import math
import sys
import warnings

import pytest

import netsim
from netsim.read import yamlpos
from netsim.cli.main import main
from netsim.errors import InputError
from netsim.read.units import DimensionError, Quantity, to_si

TWO_PI = 2.0 * math.pi


def sdof(params: str, waveform: str = "1 N", extra: str = "", nodes=("x", "ground")) -> str:
    """A mass on a spring and a damper to ground, driven by a force source."""
    a, b = nodes
    return ("netsim: 1\nname: sdof\ndomain: translational\nparameters:\n" + params
            + "elements:\n"
            f"  M: {{type: mass, nodes: [{a}], m: m}}\n"
            f"  K: {{type: spring, nodes: [{a}, {b}], k: k}}\n"
            f"  B: {{type: damper, nodes: [{a}, {b}], b: c}}\n"
            f"  F: {{type: force_source, nodes: [{b}, {a}], waveform: {waveform}}}\n" + extra
            + "analyses:\n  transient: {stop: 0.05 s, step: 1 ms}\n")


RAD = "  m: 2 kg\n  wn: 20 rad/s\n  k: m*wn**2\n  c: 2*0.05*m*wn\n"
PLAIN = "  m: 2 kg\n  k: 800 N/m\n  c: 4 N*s/m\n"
PLAIN_WN = PLAIN + "  wn: 20 rad/s\n"      # sqrt(k/m) is a plain 1/s here (with RAD, rad/s)


def error_of(text: str, **kw) -> InputError:
    with pytest.raises(InputError) as info:
        netsim.loads(text, file="f.yaml", **kw)
    return info.value


# ---------------------------------------------------------------- item 4: radians


def test_radian_is_dimensionless_in_element_values():
    """k = m·ωn² and c = 2ζ·m·ωn with ωn in rad/s are N/m and N·s/m (textbook values)."""
    net = netsim.loads(sdof(RAD), file="f.yaml")
    assert net.elements["K"].value == 2.0 * 20.0 ** 2            # 800 N/m
    assert net.elements["B"].value == pytest.approx(2 * 0.05 * 2.0 * 20.0, rel=1e-15)   # 4 N·s/m


def test_radian_dimensionless_in_times_and_initial_values():
    """τ = 1/ωn is seconds; an initial velocity X·ωn (m·rad/s) is m/s."""
    text = sdof(RAD + "  X: 1 mm\n").replace(
        "transient: {stop: 0.05 s, step: 1 ms}",
        "transient: {stop: 1/wn, step: 0.1/wn, initial: {v(x): X*wn}}")
    tr = netsim.loads(text, file="f.yaml").analyses["transient"]
    assert tr.stop == pytest.approx(1 / 20, rel=1e-15) and tr.step == pytest.approx(0.1 / 20, rel=1e-15)
    assert tr.initial[0][1] == pytest.approx(0.001 * 20, rel=1e-15)


def test_rad_per_second_is_not_hertz():
    """The contract's rule stays: 20 rad/s is 20/2π Hz for a sine, and rad/s never passes for Hz."""
    net = netsim.loads(sdof(RAD, "{shape: sine, amplitude: 1 N, frequency: wn}"), file="f.yaml")
    assert net.elements["F"].waveform.frequency == pytest.approx(20 / TWO_PI, rel=1e-15)
    assert net.warnings == []
    with pytest.raises(DimensionError):
        to_si(Quantity(20.0, "rad/s"), "Hz")
    with pytest.raises(DimensionError):        # was 5 rad/s, silently
        to_si(Quantity(5.0, "Hz"), "rad/s")
    with pytest.raises(DimensionError):
        to_si(Quantity(60.0, "rpm"), "Hz")
    assert to_si(Quantity(60.0, "rpm"), "rad/s") == pytest.approx(TWO_PI, rel=1e-15)


def test_crank_speed_units():
    """θ̇ in rpm, rad/s or Hz (revolutions per second)."""
    for speed, want in (("60 rpm", TWO_PI), ("20 rad/s", 20.0), ("2 Hz", 2 * TWO_PI), ("wn", 20.0)):
        wave = (f"{{shape: crank_slider, crank: 25 mm, rod: 84 mm, speed: {speed}}}")
        text = sdof(RAD).replace("F: {type: force_source", "F: {type: displacement_source") \
            .replace("waveform: 1 N", f"waveform: {wave}")
        net = netsim.loads(text, file="f.yaml")
        assert net.elements["F"].waveform.speed == pytest.approx(want, rel=1e-15), speed
        assert net.warnings == []


def test_plain_per_second_frequency_warns():
    """sqrt(k/m) of k in N/m is a plain 1/s: taken as cycles per second, with a warning at the
    value (with k = m*wn**2 of wn in rad/s it is rad/s, and converted)."""
    text = sdof(PLAIN_WN, "{shape: sine, amplitude: 1 N, frequency: sqrt(k/m)}")
    net = netsim.loads(text, file="f.yaml")
    assert net.elements["F"].waveform.frequency == pytest.approx(20.0, rel=1e-15)
    assert len(net.warnings) == 1
    line = net.warnings[0].line()
    assert line.startswith("f.yaml:13:") and ": warning: " in line
    col = int(line.split(":")[2])
    assert text.splitlines()[12][col - 1:].startswith("sqrt(k/m)")
    assert "cycles per second" in line and "rad/s" in line and "Hz" in line
    # said in rad/s or Hz, or divided by 2π by hand: no warning
    for f in ("sqrt(k/m) * 1 rad", "3 Hz", "sqrt(k/m)/(2*pi)", "wn/(2*pi)", "3"):
        net = netsim.loads(sdof(PLAIN_WN, f"{{shape: sine, amplitude: 1 N, frequency: {f}}}"), file="f.yaml")
        assert net.warnings == [], f
    for params in (PLAIN_WN, RAD):
        f = "sqrt(k/m) * 1 rad" if params is PLAIN_WN else "sqrt(k/m)"
        net = netsim.loads(sdof(params, f"{{shape: sine, amplitude: 1 N, frequency: {f}}}"),
                           file="f.yaml")
        assert net.elements["F"].waveform.frequency == pytest.approx(20.0 / TWO_PI, rel=1e-15)
        assert net.warnings == []


def test_plain_per_second_crank_speed_warns():
    text = sdof(PLAIN_WN).replace("F: {type: force_source", "F: {type: displacement_source").replace(
        "waveform: 1 N", "waveform: {shape: crank_slider, crank: 25 mm, rod: 84 mm, speed: sqrt(k/m)}")
    net = netsim.loads(text, file="f.yaml")
    assert net.elements["F"].waveform.speed == pytest.approx(20.0 * TWO_PI, rel=1e-15)
    assert len(net.warnings) == 1 and "revolutions per second" in net.warnings[0].line()


# ---------------------------------------------------------------- item 6: --vary and --set


SWEEP_PARAMS = "  m: 2 kg\n  k: 0.8 kN/m\n  zeta: 0.1\n  c: 2*zeta*sqrt(k*m)\n"


@pytest.fixture
def sweep_netlist(tmp_path):
    path = tmp_path / "sdof.yaml"
    path.write_text(sdof(SWEEP_PARAMS))
    return path


def test_bare_numbers_are_si_for_set_and_vary(sweep_netlist):
    """With k: 0.8 kN/m, `--set k=800` and `--vary k=800` are both 800 N/m."""
    from netsim.studies.sweep import parse_vary

    net = netsim.load(str(sweep_netlist))
    v = parse_vary(net, "k=800:1200:3")
    assert v.unit == "N/m" and v.values == [800.0, 1000.0, 1200.0]
    assert parse_vary(net, "k=0.8 kN/m,1.2 kN/m").values == pytest.approx([800, 1200], rel=1e-15)
    for x in v.values:
        by_set = netsim.load(str(sweep_netlist), overrides={"k": repr(x)})
        by_vary = netsim.load(str(sweep_netlist), overrides={"k": v.override(x)})
        assert by_set.elements["K"].value == by_vary.elements["K"].value == x


def test_expression_parameter_varies_in_its_si_unit(sweep_netlist):
    """c = 2ζ·sqrt(k·m) is N·s/m (not kg**0.5*kN**0.5/m**0.5): `c=2:20:10` steps by 2 N·s/m."""
    from netsim.studies.sweep import parse_vary

    net = netsim.load(str(sweep_netlist))
    assert net.elements["B"].value == pytest.approx(2 * 0.1 * math.sqrt(800 * 2), rel=1e-15)
    v = parse_vary(net, "c=2:20:10")
    assert v.unit == "N*s/m" and v.values == pytest.approx([2.0 * i for i in range(1, 11)], rel=1e-15)
    for x in (v.values[0], v.values[-1]):
        b = netsim.load(str(sweep_netlist), overrides={"c": v.override(x)}).elements["B"].value
        assert b == pytest.approx(x, rel=1e-15)


def test_set_bare_number_keeps_the_parameters_unit():
    """`--set m=3` is 3 kg, so k = m·ωn² is still N/m: 3·20² (was a dimension error)."""
    net = netsim.loads(sdof("  m: 2 kg\n  k: m * 400 N/m/kg\n  c: 4 N*s/m\n"), file="f.yaml",
                       overrides={"m": "3"})
    assert net.elements["K"].value == pytest.approx(1200.0, rel=1e-15)
    net = netsim.loads(sdof(RAD), file="f.yaml", overrides={"m": "3"})
    assert net.elements["K"].value == pytest.approx(3 * 400.0, rel=1e-15)
    assert net.elements["M"].value == 3.0
    net = netsim.loads(sdof(RAD), file="f.yaml", overrides={"wn": "10"})     # 10 rad/s
    assert net.elements["K"].value == pytest.approx(2 * 100.0, rel=1e-15)


def test_angular_parameter_varies_in_rad_per_second(tmp_path):
    from netsim.studies.sweep import parse_vary

    path = tmp_path / "crank.yaml"
    path.write_text(sdof("  m: 2 kg\n  k: 800 N/m\n  c: 4 N*s/m\n  speed: 74 rpm\n").replace(
        "F: {type: force_source", "F: {type: displacement_source").replace(
        "waveform: 1 N", "waveform: {shape: crank_slider, crank: 25 mm, rod: 84 mm, speed: speed}"))
    net = netsim.load(str(path))
    v = parse_vary(net, "speed=60 rpm,7")
    assert v.unit == "rad/s" and v.values == pytest.approx([TWO_PI, 7.0], rel=1e-15)
    w = netsim.load(str(path), overrides={"speed": v.override(7.0)}).elements["F"].waveform
    assert w.speed == 7.0
    with pytest.raises(InputError, match="does not fit"):
        parse_vary(net, "speed=1 Hz,2")        # Hz is no angular speed for a rad/s parameter


def test_sweep_prints_the_resolved_unit(sweep_netlist, tmp_path, capsys):
    code = main(["sweep", str(sweep_netlist), "--vary", "k=800:1200:3", "--vary", "zeta=0.1,0.2",
                 "--metric", "rms v(x)", "--jobs", "1", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert code == 0, err
    assert "k in N/m: 800 … 1200 (3 values)" in err
    assert "zeta (no unit): 0.1, 0.2" in err


# ---------------------------------------------------------------- item 8: ground in any case


@pytest.mark.parametrize("gnd", ["GND", "Ground", "GROUND", "gNd", " Gnd "])
def test_ground_in_any_case(gnd):
    text = sdof(PLAIN, nodes=("x", gnd.strip())).replace("nodes: [x]", f"nodes: [x, '{gnd}']")
    net = netsim.loads(text, file="f.yaml")
    assert net.nodes == ["x"]
    assert all(e.nodes == ("x", "ground") or e.nodes == ("ground", "x") for e in net.elements.values())


def test_ground_probe_in_any_case():
    """v(GND) is v(ground): the reference node, zero; a difference to GND is the node itself."""
    text = sdof(PLAIN, waveform="{shape: step, value: 1 N}") + "probes: [v(x), v(GND), 'v(x,Ground)']\n"
    net = netsim.loads(text, file="f.yaml")
    assert [p.ref.targets for p in net.probes] == [("x",), ("ground",), ("x", "ground")]
    res = netsim.simulate(net)
    assert max(abs(res["v(GND)"])) == 0.0
    assert list(res["v(x,Ground)"]) == list(res["v(x)"])


def test_part_port_to_ground_in_any_case():
    text = sdof(PLAIN).replace(
        "  F: {", "  S: {type: part, part: suspension, ports: {top: x, bottom: GND}, k: k, b: c}\n  F: {")
    net = netsim.loads(text, file="f.yaml")
    assert net.nodes == ["x"]


# ---------------------------------------------------------------- item 17: hints


def test_mass_with_ground_first_suggests_the_other_node():
    for nodes in ("[ground, x1]", "[GND, x1]", "[0, x1]"):
        text = sdof(PLAIN).replace("nodes: [x]", f"nodes: {nodes}")
        err = error_of(text)
        assert "write nodes: [x1]" in err.lines()[0], err.lines()
        line = text.splitlines()[8]
        assert (err.pos.line, err.pos.col) == (9, line.index("x1") + 1)     # at x1, as before


def test_tab_in_yaml_says_tab():
    cases = [("netsim: 1\nname: t\nelements:\n\tM: {type: mass, nodes: [x], m: 1}\n", (4, 1)),
             ("netsim: 1\nname: t\nelements:\n  M:\n    type: mass\n\tnodes: [x]\n", (6, 1)),
             ("netsim: 1\nname: t\nelements:\n  M: {type: mass, nodes: [x], m: 1}\n \t K: 1\n", (5, 2))]
    for text, (line, col) in cases:
        err = error_of(text)
        assert (err.pos.line, err.pos.col) == (line, col), (text, err.lines())
        assert "a tab character" in err.message and "YAML indents with spaces" in err.message


@pytest.mark.parametrize("value, hint", [
    ("4.7 kOhm", "did you mean 'kohm'?"),
    ("2 MOhm", "did you mean 'Mohm'?"),
    ("10 nf", "did you mean 'nF'?"),
    ("1k", "write 1000 (or 1e3), or 1 kohm"),
    ("74 RPM", "did you mean 'rpm'?"),
    ("74 rev/min", "write rpm (74 rpm) or revolution/min"),
    ("50 hz", "did you mean 'Hz'?"),
    ("3 KG", "did you mean 'kg'?"),
])
def test_unit_spelling_hints(value, hint):
    err = error_of(sdof(f"  m: 2 kg\n  k: 800 N/m\n  c: 4 N*s/m\n  p: {value}\n"))
    assert err.pos.line == 8 and "unknown unit" in err.message
    assert err.hint == hint, err.lines()


def test_wrong_case_unit_of_another_dimension_hints():
    """`mh` is pint's millihour: for an inductance, the hint says mH."""
    text = ("netsim: 1\nname: t\nelements:\n  L: {type: inductor, nodes: [a, ground], L: 3 mh}\n"
            "  V: {type: voltage_source, nodes: [a, ground], waveform: 1}\n")
    err = error_of(text)
    assert "expected a value in H" in err.message and err.hint == "did you mean 'mH'?"


# ---------------------------------------------------------------- hardening 9: huge integers


BIG = "1" * 5000


def test_huge_integer_title_is_text_in_both_readers():
    text = sdof(PLAIN).replace("name: sdof\n", f"name: sdof\ntitle: {BIG}\n")
    fast = yamlpos._fast(text, "f.yaml")
    assert fast is not yamlpos._GIVE_UP
    assert fast["title"] == yamlpos._stream(text, "f.yaml")["title"] == BIG
    assert netsim.loads(text, file="f.yaml").title == BIG


def test_huge_integer_value_is_an_input_error(tmp_path, capsys):
    path = tmp_path / "big.yaml"
    path.write_text(sdof(PLAIN).replace("m: m}", f"m: {BIG}}}"))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{path}:9:") and "out of range" in err and len(err) < 300, err


def test_huge_hex_integer_title():
    big = "0x" + "f" * 4000              # an int whose decimal text Python refuses to make
    net = netsim.loads(sdof(PLAIN).replace("name: sdof\n", f"name: sdof\ntitle: {big}\n"), file="f.yaml")
    assert net.title == big


# ---------------------------------------------------------------- hardening 10: huge units


@pytest.mark.parametrize("value", ["1 km^103", "1 Mm^60", "(1 km)^999", "2 * 1 km**200 / 1 s",
                                   "1 kg^103/s"])
def test_unit_beyond_float_range_is_an_input_error(value):
    err = error_of(sdof(f"  m: 2 kg\n  k: 800 N/m\n  c: 4 N*s/m\n  p: {value}\n"))
    assert (err.pos.line, err.pos.col) == (8, 6) and "beyond the float range" in err.message
    err = error_of(sdof(PLAIN, f"{{shape: sine, amplitude: '{value}', frequency: 1 Hz}}"))
    assert err.pos.line == 12 and "beyond the float range" in err.message


# ---------------------------------------------------------------- hardening 11: subnormals


@pytest.mark.parametrize("value", ["1e-310", "1e-310 N/m", "'1e-300 pN/m'", "k0*1e-160"])
def test_subnormal_value_is_an_input_error(value, tmp_path, capsys):
    text = sdof("  m: 2 kg\n  k0: 1e-150 N/m\n  k: 800 N/m\n  c: 4 N*s/m\n") \
        .replace("k: k}", f"k: {value}}}")
    err = error_of(text)
    assert err.pos.line == 11 and "below the smallest normal float" in err.message, err.lines()
    path = tmp_path / "sub.yaml"
    path.write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    cap = capsys.readouterr()
    assert "RuntimeWarning" not in cap.err and "below the smallest normal float" in cap.err


def test_subnormal_parameter_is_an_input_error_at_the_parameter():
    err = error_of(sdof("  m: 2 kg\n  k: 1e-310\n  c: 4 N*s/m\n"))
    assert (err.pos.line, err.pos.col) == (6, 6) and "below the smallest normal float" in err.message


# ---------------------------------------------------------------- hardening 8: deep flow lists


@pytest.mark.parametrize("depth", [150, 500, 5000])
def test_deeply_nested_flow_list_is_an_input_error(depth, tmp_path, capsys):
    text = sdof(PLAIN).replace("m: m}", "m: " + "[" * depth + "1" + "]" * depth + "}")
    err = error_of(text)
    assert err.pos.line == 9 and "nesting depth" in err.message
    path = tmp_path / "deep.yaml"
    path.write_text(text)
    assert main(["check", str(path)]) == 2
    assert "nesting depth" in capsys.readouterr().err


def test_nesting_just_inside_the_limit_reads_alike():
    """Up to the limit both readers give the same document (the fast one may give up)."""
    inner = "[" * 90 + "1" + "]" * 90
    text = f"netsim: 1\nname: t\nx: {inner}\n"
    doc = yamlpos.load_text(text, "f.yaml")
    assert doc == yamlpos._stream(text, "f.yaml")
    assert sys.getrecursionlimit() >= 1000
