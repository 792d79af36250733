"""Switched elements as input (contract extension B2) and a transient's `initial:` (B2, B3).

Good netlists are read with `netsim.load`; each value is compared with its SI value worked
out by hand from the text (a unit's factor: 1 mm = 1e-3 m, 1 deg = pi/180 rad, 1 kohm =
1e3 ohm), exactly (to 1 ulp: relative 1e-15). Each mistake runs through the command line
(`netsim check`): exit 2 and `FILE:LINE:COL: error:` at the offending YAML node; the reference
for the position is the line and column of the text after `>` in the case's `at`, found in
the netlist text the test writes. The JSON Schema (`netsim schema`) must accept the good
netlists and reject the structural mistakes (jsonschema's draft 2020-12 validator).
"""
from __future__ import annotations

import json
import math

import pytest
import yaml

from conftest import run

import netsim
from netsim.model import kinds

REL = 1e-15     # SI values are one multiplication from the text: equal to rounding

BASE = """\
netsim: 1
name: sw
elements:
  M: {type: mass, nodes: [a], m: 1 kg}
  S: {type: stop, nodes: [a, ground], k: 1e5 N/m, upper: 5 mm}
  F: {type: friction, nodes: [a, ground], coulomb: 2 N, b: 0.1 N*s/m}
  V: {type: voltage_source, nodes: [e, ground], waveform: 1 V}
  R: {type: resistor, nodes: [e, f], R: 1 kohm}
  D: {type: diode, nodes: [f, g], vf: 0.7 V, r_on: 1 ohm}
  W: {type: switch, nodes: [g, ground], closed: {shape: step, at: 1 ms, value: 1}}
  RG: {type: resistor, nodes: [g, ground], R: 1 Mohm}   # (D off, W open: g would float, exit 3)
  J: {type: inertia, nodes: [r], J: 1 kg*m^2}
  Q: {type: rotary_stop, nodes: [r, ground], k: 10 N*m/rad, b: 2 N*m*s/rad, lower: -2 deg, upper: 0.1}
  FR: {type: rotary_friction, nodes: [r, ground], coulomb: 1 N*m, static: 1.5 N*m}
analyses:
  transient: {stop: 2 ms, INITIAL}
"""


def netlist(tmp_path, old: str = "", new: str = "", initial: str = "initial: {}") -> tuple:
    """The base netlist with `old` replaced by `new`, written to a file: (path, text)."""
    text = BASE.replace("INITIAL", initial)
    if old:
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / "sw.yaml"
    path.write_text(text)
    return path, text


def position(text: str, at: str, first: str) -> tuple:
    """(line, column), 1-based, of the text after '>' in `at`, on the first line that starts
    with `first` (after indentation) and holds the text before and after '>'."""
    before, _, token = at.partition(">")
    for i, line in enumerate(text.splitlines()):
        if line.strip().startswith(first) and before + token in line:
            return i + 1, line.find(before + token) + len(before) + 1
    raise AssertionError(f"{at!r} not in a line starting {first!r}")


def close(a: float, b: float) -> bool:
    return a == b or abs(a - b) <= REL * abs(b)


# --- good netlists: the values in SI ----------------------------------------------------

def test_every_new_type_loads_in_si(tmp_path):
    net = netsim.load(str(netlist(tmp_path)[0]))
    el = net.elements
    assert el["S"].kind == kinds.STOP and el["S"].value is None
    assert el["S"].values == {"k": 1e5, "b": 0.0, "lower": -math.inf, "upper": 5e-3}
    assert el["F"].kind == kinds.FRICTION
    assert el["F"].values == {"coulomb": 2.0, "static": 2.0, "b": 0.1}     # static = coulomb
    assert el["D"].kind == kinds.DIODE
    assert el["D"].values == {"vf": 0.7, "r_on": 1.0, "r_off": math.inf}
    assert el["W"].kind == kinds.SWITCH
    assert el["W"].values == {"r_on": 0.0, "r_off": math.inf}
    q = el["Q"].values
    assert el["Q"].kind == kinds.STOP and q["k"] == 10.0 and q["b"] == 2.0 and q["upper"] == 0.1
    assert close(q["lower"], -2 * math.pi / 180)
    assert el["FR"].kind == kinds.FRICTION
    assert el["FR"].values == {"coulomb": 1.0, "static": 1.5, "b": 0.0}


def test_switch_waveform_is_dimensionless_and_closed_above_half(tmp_path):
    w = netsim.load(str(netlist(tmp_path)[0])).elements["W"].waveform
    assert w(0.0) == 0.0 and w(0.999e-3) == 0.0 and w(1.001e-3) == 1.0


@pytest.mark.parametrize("old, new, name, key, want", [
    ("upper: 5 mm}", "lower: -3 cm}", "S", "lower", -0.03),           # a lower stop alone
    ("upper: 5 mm}", "upper: 5 mm, lower: -5 mm, b: 20 kN*s/m}", "S", "b", 2e4),
    ("coulomb: 2 N, b", "coulomb: 2 kN, static: 2.5 kN, b", "F", "static", 2500.0),
    ("vf: 0.7 V, r_on: 1 ohm", "vf: 600 mV, r_off: 10 Mohm", "D", "r_off", 1e7),
    ("vf: 0.7 V, r_on: 1 ohm", "vf: 600 mV, r_off: 10 Mohm", "D", "r_on", 0.0),
    ("value: 1}}", "value: 1}, r_on: 10 mohm, r_off: 1 Gohm}", "W", "r_on", 0.01),
    ("value: 1}}", "value: 1}, r_on: 10 mohm, r_off: 1 Gohm}", "W", "r_off", 1e9),
])
def test_given_values_in_si(tmp_path, old, new, name, key, want):
    net = netsim.load(str(netlist(tmp_path, old, new)[0]))
    assert close(net.elements[name].values[key], want)


def test_parameters_of_the_netlist_in_values(tmp_path):
    path, _ = netlist(tmp_path, "name: sw\n", "name: sw\nparameters: {gap: 4 mm, kc: 2e5 N/m}\n")
    text = path.read_text().replace("k: 1e5 N/m, upper: 5 mm", "k: kc/2, upper: gap + 1 mm")
    path.write_text(text)
    s = netsim.load(str(path)).elements["S"].values
    assert s["k"] == 1e5 and close(s["upper"], 5e-3)


@pytest.mark.parametrize("given, n, vt", [("", 1.0, 25.85e-3), (", n: 1.8", 1.8, 25.85e-3),
                                           (", n: 2, vt: 30 mV", 2.0, 30e-3)])
def test_shockley_diode_is_a_law(tmp_path, given, n, vt):
    """Reference: i = is·(exp(v/(n·vt)) − 1) and di/dv = is/(n·vt)·exp(v/(n·vt)), written
    here with math.exp; the law's value and exact derivative agree to 4e-15 of is·(exp + 1) (a few ulp)."""
    old = "D: {type: diode, nodes: [f, g], vf: 0.7 V, r_on: 1 ohm}"
    path, _ = netlist(tmp_path, old, "D: {type: diode, nodes: [f, g], model: shockley,"
                                     f" is: 10 fA{given}}}")
    d = netsim.load(str(path)).elements["D"]
    assert d.kind == kinds.LAW_D and d.value is None and d.etype.name == "diode"
    assert d.values == {"is": pytest.approx(1e-14, rel=REL), "n": n, "vt": vt}
    for v in (-1.0, 0.0, 0.3, 0.65):
        g, dg = d.law(v)
        e = math.exp(v / (n * vt))
        assert abs(g - 1e-14 * (e - 1)) <= 4e-15 * 1e-14 * (e + 1)
        assert abs(dg - 1e-14 / (n * vt) * e) <= 4e-15 * 1e-14 / (n * vt) * e


def test_good_netlist_checks(tmp_path):
    status, out, err = run(["check", netlist(tmp_path)[0]])
    assert status == 0, err


# --- mistakes: exit 2 at the offending node -----------------------------------------------

STOP = "S: {type: stop, nodes: [a, ground], "
FRI = "F: {type: friction, nodes: [a, ground], "
DIO = "D: {type: diode, nodes: [f, g], "
SWI = "W: {type: switch, nodes: [g, ground], "
CLOSED = "closed: {shape: step, at: 1 ms, value: 1}"

# name -> (the element line that replaces the base one, where: "BEFORE>TOKEN", message words)
CASES = {
    "lower >= upper": (STOP + "k: 1e5 N/m, lower: 5 mm, upper: 1 mm}", "upper: >1 mm",
                       ["element S", "lower ≥ upper", "lower < upper"]),
    "lower = upper": (STOP + "k: 1e5 N/m, lower: 1 mm, upper: 1 mm}", "upper: >1 mm",
                      ["lower ≥ upper"]),
    "a stop with neither bound": (STOP + "k: 1e5 N/m}", "S: >{type",
                                  ["a stop needs 'lower', 'upper' or both"]),
    "k = 0": (STOP + "k: 0 N/m, upper: 1 mm}", "k: >0 N/m", ["element S k", "must be positive"]),
    "k < 0": (STOP + "k: -1 N/m, upper: 1 mm}", "k: >-1 N/m", ["must be positive"]),
    "k missing": (STOP + "upper: 1 mm}", "S: >{type", ["missing parameter 'k' (N/m)"]),
    "b < 0": (STOP + "k: 1 N/m, b: -1 N*s/m, upper: 1 mm}", "b: >-1", ["element S b",
                                                                      "must not be negative"]),
    "a bound in the wrong unit": (STOP + "k: 1 N/m, upper: 1 s}", "upper: >1 s",
                                  ["element S upper", "expected a value in m"]),
    "a rotary bound in m": ("Q: {type: rotary_stop, nodes: [r, ground], k: 1 N*m/rad,"
                            " lower: 1 mm}", "lower: >1 mm", ["element Q lower", "rad"]),
    "an unknown key": (STOP + "k: 1 N/m, uper: 1 mm}", ">uper", ["no key 'uper'", "upper"]),
    "static < coulomb": (FRI + "coulomb: 2 N, static: 1 N}", "static: >1 N",
                         ["element F", "static < coulomb", "breakaway"]),
    "coulomb = 0": (FRI + "coulomb: 0 N}", "coulomb: >0 N", ["element F coulomb",
                                                             "must be positive"]),
    "coulomb missing": (FRI + "b: 1 N*s/m}", "F: >{type", ["missing parameter 'coulomb'"]),
    "a switch without closed": (SWI + "r_on: 1 ohm}", "W: >{type", ["missing 'closed'"]),
    "closed with a unit": (SWI + "closed: 1 V}", "closed: >1 V", ["element W closed"]),
    "a switch's r_off <= r_on": (SWI + CLOSED + ", r_on: 10 ohm, r_off: 5 ohm}", "r_off: >5 ohm",
                                 ["element W", "r_off ≤ r_on"]),
    "r_on < 0": (DIO + "r_on: -1 ohm}", "r_on: >-1 ohm", ["element D r_on",
                                                         "must not be negative"]),
    "a diode's r_off = r_on": (DIO + "r_on: 1 ohm, r_off: 1 ohm}", "r_off: >1 ohm",
                               ["r_off ≤ r_on"]),
    "r_off = 0": (DIO + "r_off: 0 ohm}", "r_off: >0 ohm", ["must be positive"]),
    "vf in A": (DIO + "vf: 1 A}", "vf: >1 A", ["element D vf", "expected a value in V"]),
    "shockley without is": (DIO + "model: shockley}", "D: >{type", ["missing parameter 'is'"]),
    "an ideal key with shockley": (DIO + "model: shockley, is: 1e-14 A, vf: 0.7 V}", ">vf:",
                                   ["'vf' belongs to model ideal", "this one is shockley",
                                    "is, n, vt"]),
    "a shockley key with ideal": (DIO + "vf: 0.7 V, n: 2}", ">n: 2",
                                  ["'n' belongs to model shockley", "this one is ideal",
                                   "vf, r_on, r_off"]),
    "a shockley key, model ideal given": (DIO + "model: ideal, is: 1 nA}", ">is:",
                                          ["'is' belongs to model shockley"]),
    "an unknown model": (DIO + "model: shockly, is: 1 nA}", "model: >shockly",
                         ["unknown model 'shockly'", "did you mean 'shockley'"]),
    "a model that is not a word": (DIO + "model: 1}", "model: >1", ["unknown model '1'",
                                                                   "ideal, shockley"]),
}


@pytest.mark.parametrize("case", CASES, ids=list(CASES))
def test_bad_element_at_its_node(tmp_path, case):
    line, at, words = CASES[case]
    name = line.split(":", 1)[0]
    start = next(ln for ln in BASE.splitlines() if ln.strip().startswith(name + ": {"))
    path, text = netlist(tmp_path, start.strip(), line)
    status, out, err = run(["check", path])
    assert status == 2, (out, err)
    ln, col = position(text, at, name + ": {")
    assert err.startswith(f"{path}:{ln}:{col}: error: "), err
    for w in words:
        assert w in err, (w, err)
    assert "Traceback" not in err


INITIAL = {
    "an unknown element": ("initial: {state(SS): free}", ">state(SS)",
                           ["initial state(SS)", "no element 'SS'", "did you mean 'S'"]),
    "not a switched element": ("initial: {state(M): free}", ">state(M)",
                               ["M is a mass, not a switched element"]),
    "a switch": ("initial: {state(W): open}", ">state(W)",
                 ["a switch's state is fixed by its waveform 'closed'"]),
    "a mode of another kind": ("initial: {state(S): stuck}", "state(S): >stuck",
                               ["a stop has no mode 'stuck'", "modes: free, contact"]),
    "a misspelt mode": ("initial: {state(FR): stuk}", "state(FR): >stuk",
                        ["a rotary_friction has no mode 'stuk'", "did you mean 'stuck'"]),
    "a mode that is a number": ("initial: {state(D): 1}", "state(D): >1",
                                ["a diode has no mode '1'", "off, on"]),
    "equilibrium not a bool": ("initial: {equilibrium: 1}", "equilibrium: >1",
                               ["initial equilibrium: expected true or false"]),
    "a misspelt word": ("initial: equilibrum", "initial: >equilibrum",
                        ["or the word equilibrium", "did you mean 'equilibrium'"]),
}


@pytest.mark.parametrize("case", INITIAL, ids=list(INITIAL))
def test_bad_initial_at_its_node(tmp_path, case):
    initial, at, words = INITIAL[case]
    path, text = netlist(tmp_path, initial=initial)
    status, out, err = run(["check", path])
    assert status == 2, (out, err)
    ln, col = position(text, at, "transient:")
    assert err.startswith(f"{path}:{ln}:{col}: error: "), err
    for w in words:
        assert w in err, (w, err)


# --- initial: modes and equilibrium ------------------------------------------------------

@pytest.mark.parametrize("initial, modes, equilibrium, values", [
    ("initial: {}", {}, False, 0),
    ("initial: equilibrium", {}, True, 0),
    ("initial: {equilibrium: true, v(a): 0.1 m/s}", {}, True, 1),
    ("initial: {equilibrium: false, v(a): 0.1 m/s}", {}, False, 1),
    ("initial: {state(S): contact, state( FR ): sliding, state(D): on, v(a): 2 cm/s}",
     {"S": "contact", "FR": "sliding", "D": "on"}, False, 1),
    ("initial: {equilibrium: true, state(F): stuck, state(Q): free}",
     {"F": "stuck", "Q": "free"}, True, 0),
])
def test_initial_modes_and_equilibrium(tmp_path, initial, modes, equilibrium, values):
    tr = netsim.load(str(netlist(tmp_path, initial=initial)[0])).analyses["transient"]
    assert tr.modes == modes
    assert tr.equilibrium is equilibrium
    assert len(tr.initial) == values
    if values:
        assert tr.initial[0][1] in (0.1, 0.02)


# --- the JSON Schema ------------------------------------------------------------------------

@pytest.fixture(scope="module")
def validator():
    jsonschema = pytest.importorskip("jsonschema")
    from netsim.model.schema import schema

    s = schema()
    jsonschema.Draft202012Validator.check_schema(s)
    return jsonschema.Draft202012Validator(s)


def plain(text: str):
    """The netlist as an editor's language server reads it (PyYAML, then JSON)."""
    return json.loads(json.dumps(yaml.safe_load(text), default=str))


def errors(validator, text: str) -> list:
    return [e.message for e in validator.iter_errors(plain(text))]


GOOD_SCHEMA = [
    "",
    "D: {type: diode, nodes: [f, g], model: shockley, is: 1e-14 A, n: 1.8}",
    "D: {type: diode, nodes: [f, g], model: ideal, r_off: 1 Mohm}",
    "D: {type: diode, nodes: [f, g]}",
    "W: {type: switch, nodes: [g, ground], closed: 1}",
    "S: {type: stop, nodes: [a, ground], k: 1e5 N/m, lower: -1 mm, upper: 1 mm, b: 3}",
    "K: {type: spring, nodes: [a, ground], force: k1*x + k3*x^3}",
    "R: {type: resistor, nodes: [e, f], current: 1e-14 A*(exp(v/25.85 mV) - 1)}",
]


@pytest.mark.parametrize("line", GOOD_SCHEMA)
def test_schema_accepts(validator, tmp_path, line):
    name = line.split(":", 1)[0]
    olds = [ln.strip() for ln in BASE.splitlines() if ln.strip().startswith(name + ": {")]
    if olds:
        text = netlist(tmp_path, olds[0], line)[1]
    elif line:                  # a new element
        text = netlist(tmp_path, "analyses:", f"  {line}\nanalyses:")[1]
    else:
        text = netlist(tmp_path)[1]
    assert errors(validator, text) == []


@pytest.mark.parametrize("initial", [
    "initial: equilibrium", "initial: {equilibrium: true, v(a): 0.1 m/s}",
    "initial: {state(S): contact, state(FR): sliding, state(D): off}",
    "initial: {state(D): on}"])        # (on, off: booleans to PyYAML, YAML 1.1, as editors)
def test_schema_accepts_initial(validator, tmp_path, initial):
    assert errors(validator, netlist(tmp_path, initial=initial)[1]) == []


BAD_SCHEMA = [
    ("S: {type: stop, nodes: [a, ground], k: 1e5 N/m, upper: 5 mm}",
     "S: {type: stop, nodes: [a, ground], upper: 5 mm}"),                       # k missing
    ("upper: 5 mm}", "upper: 5 mm, kk: 1}"),                                     # unknown key
    ("W: {type: switch, nodes: [g, ground], closed: {shape: step, at: 1 ms, value: 1}}",
     "W: {type: switch, nodes: [g, ground]}"),                                    # no closed
    ("closed: {shape: step, at: 1 ms, value: 1}", "closed: {shape: stp, value: 1}"),
    ("vf: 0.7 V, r_on: 1 ohm}", "model: shockley}"),                              # no is
    ("vf: 0.7 V, r_on: 1 ohm}", "model: shockley, is: 1 nA, vf: 1}"),             # ideal key
    ("vf: 0.7 V, r_on: 1 ohm}", "vf: 0.7 V, n: 2}"),                              # shockley key
    ("vf: 0.7 V, r_on: 1 ohm}", "model: shockly, is: 1 nA}"),                     # unknown word
    ("R: 1 kohm}", "R: 1 kohm, current: v/R0}"),                                 # both
    ("R: 1 kohm}", "}"),                                                          # neither
    ("R: 1 kohm}", "current: 3}"),                                                # not a text
    ("initial: {}", "initial: equilibrum"),
    ("initial: {}", "initial: {state(S): stuk}"),
    ("initial: {}", "initial: {state(W): open}"),                                 # a switch's
    ("initial: {}", "initial: {equilibrium: 1}"),
]


@pytest.mark.parametrize("old, new", BAD_SCHEMA)
def test_schema_rejects(validator, tmp_path, old, new):
    text = netlist(tmp_path)[1]
    assert errors(validator, text) == []
    assert old in text
    assert errors(validator, text.replace(old, new, 1)), new
