"""`netsim check` of networks with laws (B1) and switched elements (B2): the text and JSON.

References:
* each element's line: the law as the netlist writes it (the test's own text), a linear law
  with the value it stands for (k = its slope, 400 N/m), a switched element's values as the
  netlist writes them (``1e5 N/m`` = 1e5 N/m, ``5 mm`` = 0.005 m: exact in JSON);
* the order, counted by hand from the network's structure (the rules of the contract: each
  mass and capacitor whose across no source fixes is a state; each spring whose force no
  cut-set of springs fixes; a stop adds its deflection; a friction stuck to a velocity
  source fixes its mass's velocity), in the modes the run starts in, which `netsim run
  --json`'s `initial_modes` reports (the engine's own start, compared here).
"""
from __future__ import annotations

import json
import shutil

import pytest

from conftest import run

LAW = """\
netsim: 1
name: lawnet
domain: translational
parameters: {m: 1 kg, k1: 400 N/m, k3: 2e6 N/m^3, c2: 30 N*s^2/m^2, x: 3 m, b: 10 N*s/m}
elements:
  M1: {type: mass, nodes: [body], m: m}
  K1: {type: spring, nodes: [body, ground], force: k1*x + k3*x^3}
  K2: {type: spring, nodes: [body, ground], force: k1*x}
  B1: {type: damper, nodes: [body, ground], force: c2*v*abs(v)}
  B2: {type: damper, nodes: [body, ground], b: b}
  F: {type: force_source, nodes: [body, ground], waveform: {shape: step, at: 0, value: 1 N}}
analyses:
  transient: {stop: 1 s, step: 1 ms}
probes: [x(body)]
"""

SW = """\
netsim: 1
name: swnet
parameters: {m: 1 kg}
elements:
  M1: {type: mass, nodes: [m], m: m, domain: translational}
  S1: {type: stop, nodes: [m, ground], k: 1e5 N/m, upper: 5 mm}
  F1: {type: friction, nodes: [m, belt], coulomb: 2 N, static: 3 N}
  V: {type: velocity_source, nodes: [belt, ground], waveform: BELT}
  K: {type: spring, nodes: [m, ground], k: 100 N/m}
  Vs: {type: voltage_source, nodes: [a, ground], waveform: {shape: sine, amplitude: 10 V, frequency: 50 Hz}}
  D1: {type: diode, nodes: [a, o], vf: 0.7 V}
  SW: {type: switch, nodes: [o, c], closed: {shape: step, at: 5 ms, value: 1}}
  R: {type: resistor, nodes: [c, ground], R: 1 kohm}
  R2: {type: resistor, nodes: [o, ground], R: 1 Mohm}
  C: {type: capacitor, nodes: [c, ground], C: 1 uF}
analyses:
  transient: {stop: 10 ms, step: 0.1 ms, INITIAL}
probes: [x(m), v(c)]
"""


def _write(tmp_path, text, name="net.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def _check(tmp_path, text):
    """`netsim check` and `netsim check --json` of `text`: (stdout lines, the JSON)."""
    path = _write(tmp_path, text)
    status, out, err = run(["check", path])
    assert status == 0, err
    status, js, err = run(["check", "--json", path])
    assert status == 0, err
    return out.splitlines(), json.loads(js)


def _line(lines, name):
    """The element line of `name` in check's listing, its fields split on runs of spaces."""
    for ln in lines:
        f = ln.split()
        if ln.startswith("    ") and f and f[0] == name:
            return ln
    raise AssertionError(f"{name} not listed:\n" + "\n".join(lines))


def test_laws_listed_with_their_text(tmp_path):
    lines, js = _check(tmp_path, LAW)
    assert _line(lines, "K1").endswith("force: k1*x + k3*x^3 (nonlinear law)")
    assert _line(lines, "B1").endswith("force: c2*v*abs(v) (nonlinear law)")
    assert _line(lines, "K2").endswith("400 N/m, force: k1*x (linear law)")
    assert "?" not in "\n".join(lines)
    k1, k2 = js["elements"]["K1"], js["elements"]["K2"]
    assert (k1["law"], k1["law_key"], k1["linear"], k1["value"]) == \
        ("k1*x + k3*x^3", "force", False, None)
    assert (k2["law"], k2["linear"], k2["value"]) == ("k1*x", True, 400.0)
    assert "law" not in js["elements"]["B2"]


def test_law_network_states(tmp_path):
    """v(body) and the two springs' forces (a law spring is a through store; K1 and K2 in
    parallel to ground, a mass on their node: no cut-set): order 3."""
    lines, js = _check(tmp_path, LAW)
    assert js["states"]["order"] == 3
    assert js["states"]["across"] == ["v(body)"] and js["states"]["through"] == ["f(K1)", "f(K2)"]
    assert "states: order 3, plus 1 integral for x probes:" in lines
    assert js["states"]["laws"] == {"K1": "through store", "B1": "no state"}
    assert any(ln.startswith("  laws: K1: through stores") for ln in lines)
    assert any(ln.startswith("  laws: B1: no state") for ln in lines)


@pytest.mark.parametrize("damper, order", [("", 2), ("  B: {type: damper, nodes: [j, ground],"
                                                     " force: c2*v*abs(v)}\n", 3)])
def test_law_springs_in_a_cut_set(tmp_path, damper, order):
    """A mass, a law spring to a massless joint j, a spring from j to ground: the two
    springs' forces are one (a cut-set): order 2. A law damper from j to ground breaks the
    cut-set as a linear one would: order 3."""
    text = (LAW.split("elements:")[0] + "elements:\n"
            "  M1: {type: mass, nodes: [body], m: m}\n"
            "  K1: {type: spring, nodes: [body, j], force: k1*x + k3*x^3}\n"
            "  K2: {type: spring, nodes: [j, ground], k: k1}\n" + damper +
            "  F: {type: force_source, nodes: [body, ground], waveform: 1 N}\n")
    text = text.replace(", x: 3 m, b: 10 N*s/m", "")
    _, js = _check(tmp_path, text)
    assert js["states"]["order"] == order


def test_hidden_parameter_warned(tmp_path):
    """`x: 3 m` is hidden in K1's and K2's laws: check warns at each law, and, as nothing
    else reads it, that it is not used (at its definition, line 4)."""
    path = _write(tmp_path, LAW)
    _, _, err = run(["check", path])
    hidden = [ln for ln in err.splitlines() if "the parameter 'x' is hidden" in ln]
    assert [ln.split(":")[1] for ln in hidden] == ["7", "8"]
    unused = [ln for ln in err.splitlines() if "is not used" in ln]
    assert len(unused) == 1 and "parameter 'x'" in unused[0] and unused[0].split(":")[1] == "4"


def test_a_parameter_read_beside_a_law_is_used(tmp_path):
    """x hidden in the law but read by another element: no 'not used' warning."""
    text = LAW.replace(
        "  B2: {type: damper, nodes: [body, ground], b: b}",
        "  B2: {type: damper, nodes: [body, ground], b: b}\n"
        "  K9: {type: spring, nodes: [body, ground], k: x*(100 N/m^2)}")
    path = _write(tmp_path, text)
    _, _, err = run(["check", path])
    assert "parameter 'x' is not used" not in err


def _sw(belt="0.1", initial="initial: {state(F1): sliding}"):
    return SW.replace("BELT", belt).replace("INITIAL", initial)


def test_switched_values_in_units(tmp_path):
    lines, js = _check(tmp_path, _sw())
    assert "  switched elements (4):" in lines
    assert _line(lines, "S1").endswith("k 1e5 N/m, upper 5 mm")
    assert _line(lines, "F1").endswith("coulomb 2 N, static 3 N; starts sliding (initial)")
    assert _line(lines, "D1").endswith("vf 700 mV")
    assert _line(lines, "SW").endswith("closed: step waveform")
    e = js["elements"]
    assert e["S1"]["values"] == {"k": 1e5, "upper": 0.005}
    assert e["S1"]["units"] == {"k": "N/m", "upper": "m"}
    assert e["F1"]["values"] == {"coulomb": 2.0, "static": 3.0} and e["F1"]["initial_mode"] == "sliding"
    assert e["S1"]["initial_mode"] is None and e["S1"]["modes"] == ["free", "contact"]
    assert e["D1"]["values"] == {"vf": 0.7}
    assert e["SW"]["closed"] == "step waveform"


def _engine_start(tmp_path, text) -> dict:
    """The modes the run starts in, from `netsim run --json` (initial_modes)."""
    path = _write(tmp_path, text, "run.yaml")
    status, out, err = run(["run", path, "--json", "--out", tmp_path / "out"])
    assert status == 0, err
    return json.loads(out)["analyses"]["transient"]["initial_modes"]


@pytest.mark.parametrize("belt, initial, order, fixed, modes, engine", [
    # F1 given sliding; S1 free (d = 0 inside its range), D1 off (v(a) = 0 < vf at t = 0),
    # SW open (its step is at 5 ms): the states v(m), v(c), f(K) and the deflection d(S1)
    ("0.1", "initial: {state(F1): sliding}", 4, [],
     {"S1": "free", "F1": "sliding", "D1": "off", "SW": "open"}, True),
    # a belt at rest and the mass at rest: F1 starts stuck to the belt, fixing v(m): M1 is
    # no state
    ("0", "initial: {}", 3, ["M1"], {"S1": "free", "F1": "stuck", "D1": "off", "SW": "open"},
     False),
])
def test_switched_states_in_the_start_modes(tmp_path, belt, initial, order, fixed, modes,
                                            engine):
    text = _sw(belt, initial)
    lines, js = _check(tmp_path, text)
    st = js["states"]
    assert st["order"] == order and st["per_mode"] is True and st["method"] == "modes"
    assert st["deflections"] == ["d(S1)"]
    assert st["not_states"] == fixed
    assert st["modes"] == modes
    if engine:                      # the run's own start agrees
        assert _engine_start(tmp_path, text) == modes
    head = next(ln for ln in lines if ln.startswith("states:"))
    assert head.startswith(f"states: order {order} in the modes the run starts in (")
    assert "  deflections:      1  d(S1)" in lines
    assert any(ln.startswith("  per mode: a stop adds its deflection") for ln in lines)


def test_shockley_diode_listed_with_its_law(tmp_path):
    text = _sw().replace("D1: {type: diode, nodes: [a, o], vf: 0.7 V}",
                         "D1: {type: diode, nodes: [a, o], model: shockley, is: 1e-14 A, n: 2}")
    text = text.replace("  S1: {type: stop, nodes: [m, ground], k: 1e5 N/m, upper: 5 mm}\n", "")
    text = text.replace("  F1: {type: friction, nodes: [m, belt], coulomb: 2 N, static: 3 N}\n", "")
    text = text.replace("initial: {state(F1): sliding}", "initial: {}")
    text = text.replace("  V: {type: velocity_source, nodes: [belt, ground], waveform: 0.1}\n", "")
    lines, js = _check(tmp_path, text)
    assert _line(lines, "D1").endswith("shockley: is*(exp(v/(n*vt)) - 1), is 0.01 pA, n 2")
    d = js["elements"]["D1"]
    assert d["law"] == "is*(exp(v/(n*vt)) - 1)" and d["values"]["is"] == 1e-14
    # a law beside a switch: no reduction counts the states, and check says so
    head = next(ln for ln in lines if ln.startswith("states:"))
    assert head.startswith("states: per mode, not counted") and "with laws (D1)" in head
    assert js["states"]["order"] is None


def test_law_in_a_part(tmp_path, monkeypatch):
    """An element of a part lists the law its part file writes."""
    from netsim.model.library import clear_caches, components_dir

    lib = tmp_path / "lib"
    shutil.copytree(components_dir(), lib)
    (lib / "parts" / "soft_mount.yaml").write_text(
        "part: soft_mount\ndomain: translational\nports: [top]\n"
        "parameters: {ka: 100 N/m, kc: 1e6 N/m^3}\n"
        "elements:\n  K: {type: spring, nodes: [top, ground], force: ka*x + kc*x^3}\n")
    monkeypatch.setenv("NETSIM_COMPONENTS", str(lib))
    clear_caches()
    try:
        text = ("netsim: 1\nname: mount\nelements:\n"
                "  M: {type: mass, nodes: [a], m: 1 kg, domain: translational}\n"
                "  P: {type: part, part: soft_mount, ports: {top: a}}\n")
        lines, js = _check(tmp_path, text)
    finally:
        monkeypatch.delenv("NETSIM_COMPONENTS")
        clear_caches()
    assert _line(lines, "P.K").endswith("force: ka*x + kc*x^3 (nonlinear law)")
    assert js["elements"]["P.K"]["law"] == "ka*x + kc*x^3"


def test_singular_start_not_counted(tmp_path):
    """Without R2 node o hangs between a blocking diode and an open switch: the run's start
    is singular (`netsim run` exits 3 with the engine's message); check says so, exits 3 and
    gives no order (the graph rules do not see switched elements)."""
    text = _sw().replace("  R2: {type: resistor, nodes: [o, ground], R: 1 Mohm}\n", "")
    path = _write(tmp_path, text)
    status, out, err = run(["check", path])
    assert status == 3
    rstatus, _, rerr = run(["run", path, "--out", tmp_path / "out"])
    assert rstatus == 3
    message = rerr.strip().splitlines()[-1].split("error: ", 1)[1].split(" (in its modes")[0]
    assert "D1, SW" in message and message in err
    head = next(ln for ln in out.splitlines() if ln.startswith("states:"))
    assert head.startswith("states: per mode, not counted, plus 1 integral for x probes:")
    status, js, _ = run(["check", "--json", path])
    assert json.loads(js)["states"]["order"] is None
