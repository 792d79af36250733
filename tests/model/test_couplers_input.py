"""Couplers, controlled sources and coupled inductors as input (contract extension A2).

Every mistake below is run through the command line (`netsim check` and `netsim run`): exit 2
and `FILE:LINE:COL: error:` at the offending YAML node, a message that names the mistake and,
where one helps, a hint. Reference for each position: the line and column of the offending
value, found in the netlist text the test writes (the text after `>` in a case's `at`).
Also: controlled sources inside parts (their control names the part's own nodes, elements and
ports), the gain's unit as the source's over the probe's (checked against pint), and that the
reader resolves controls only for the elements that have them.
"""
from __future__ import annotations

import shutil
import textwrap

import numpy as np
import pytest

from conftest import run, run_netsim

import netsim
from netsim.model import controlled, library
from netsim.model.kinds import CONTROLLED

BASE = """\
netsim: 1
name: bad
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: 1 V}
  R1: {type: resistor, nodes: [in, m], R: 1 ohm}
  M: {type: dc_motor, nodes: [m, ground, rotor, ground], K: 0.05 V*s/rad}
  J1: {type: inertia, nodes: [rotor], J: 1e-4 kg*m^2}
  BODY: {type: mass, nodes: [body], m: 1 kg}
  K1: {type: spring, nodes: [body, ground], k: 100 N/m}
  L1: {type: inductor, nodes: [in, q], L: 1 mH}
  L2: {type: inductor, nodes: [q2, ground], L: 1 mH}
  R2: {type: resistor, nodes: [q, ground], R: 1 ohm}
  R3: {type: resistor, nodes: [q2, ground], R: 1 ohm}
EXTRA
probes: PROBES
analyses:
  transient: {stop: 1 ms, step: 0.1 ms}
"""
FS = "F: {type: force_source, nodes: [body, ground], "
MI = "K: {type: mutual_inductance, "

# name -> (the element line added, where the error is: "BEFORE>TOKEN", words of message and hint)
CASES = {
    "coupler with two nodes": ("X: {type: transformer, nodes: [in, ground], n: 2}",
                               "nodes: >[in, ground]",
                               ["transformer takes four nodes [a_p, a_n, b_p, b_n]", "got 2"]),
    "port in the wrong domain": ("X: {type: dc_motor, nodes: [m, ground, body, ground], K: 1}",
                                 "ground, >body",
                                 ["port b of a dc_motor is rotational", "'body' is translational",
                                  "(element BODY)", "rotational nodes"]),
    "through of a coupler without a port": (FS + "control: f(M), gain: 1 N/A}", "control: >f(M)",
                                            ["F control f(M)", "name the port",
                                             "write f(M.a) or f(M.b)"]),
    "a port that does not exist": (FS + "control: f(M.c), gain: 1 N/A}", "control: >f(M.c)",
                                   ["no port 'c'", "ports: a, b"]),
    "a port misspelt": (FS + "control: f(M.B), gain: 1 N/m}", "control: >f(M.B)",
                        ["no port 'B'", "did you mean 'b'?"]),
    "a zero ratio": ("G: {type: gear, nodes: [rotor, ground, load, ground], n: 0}", "n: >0",
                     ["element G n: must not be 0", "negative value reverses"]),
    "a ratio of the wrong unit": ("X: {type: dc_motor, nodes: [m2, ground, r2, ground], K: 3 kg}",
                                  "K: >3 kg", ["element X K", "V*s/rad", "got kg"]),
    "an alias of another domain on a port": (FS + "control: w(M.a), gain: 1 N*s/rad}",
                                             "control: >w(M.a)",
                                             ["'w' is a rotational symbol",
                                              "port a of M (a dc_motor) is electrical",
                                              "write v(M.a)"]),
    "a through alias on a node": (FS + "control: tau(body), gain: 1}", "control: >tau(body)",
                                  ["'body' is a translational node", "'tau' is a rotational symbol",
                                   "f(BODY)", "v(body)"]),
    "a control node that does not exist": (FS + "control: v(nope), gain: 1 N*s/m}",
                                           "control: >v(nope)",
                                           ["element F control v(nope): no node 'nope'"]),
    "a control element that does not exist": (FS + "control: i(Rx), gain: 1 N/A}",
                                              "control: >i(Rx)",
                                              ["element F control i(Rx): no element 'Rx'"]),
    "a control that is an integral": (FS + "control: x(body), gain: 1 N/m}", "control: >x(body)",
                                      ["'x(body)' is not an across or through probe"]),
    "control without gain": (FS + "control: v(body)}", "control: >v(body)",
                             ["'control' without 'gain'", "gain: VALUE"]),
    "gain without control": (FS + "gain: 3 N*s/m}", "gain: >3 N*s/m",
                             ["'gain' without 'control'", "control: v(node)"]),
    "waveform with control": (FS + "waveform: 1 N, control: v(body), gain: 3 N*s/m}",
                              "control: >v(body)", ["both 'waveform' and 'control'"]),
    "a gain of the wrong unit": (FS + "control: v(body), gain: 3 kg}", "gain: >3 kg",
                                 ["element F gain: expected a value in N*s/m, got kg",
                                  "v(body) (m/s)"]),
    "a controlled displacement source": ("F: {type: displacement_source, nodes: [body, ground],"
                                         " control: v(body), gain: 3}", "control: >v(body)",
                                         ["displacement_source", "cannot be controlled",
                                          "control a velocity_source instead"]),
    "a controlled angle source": ("F: {type: angle_source, nodes: [rotor, ground],"
                                  " gain: 3, control: w(rotor)}", "gain: >3",
                                  ["cannot be controlled", "angular_velocity_source"]),
    "a vcvs with a waveform": ("E: {type: vcvs, nodes: [e, ground], waveform: 2}", ">waveform",
                               ["a vcvs is a controlled source and takes no waveform",
                                "control: v(cp, cn)"]),
    "a vcvs gain with a unit": ("E: {type: vcvs, nodes: [e, ground], control: v(in), gain: 2 A}",
                                "gain: >2 A", ["got A", "a plain number"]),
    "a cccs without control": ("E: {type: cccs, nodes: [e, ground]}", ">{type: cccs",
                               ["a cccs needs 'control' and 'gain'", "control: v(cp, cn) or i(Vsense)"]),
    "k above 1": (MI + "inductors: [L1, L2], k: 1.1}", "k: >1.1", ["0 < |k| <= 1", "got 1.1"]),
    "k of 0": (MI + "inductors: [L1, L2], k: 0}", "k: >0", ["got 0", "couples nothing"]),
    "an inductor that does not exist": (MI + "inductors: [L1, L9], k: 0.5}", "L1, >L9",
                                        ["no element 'L9' to couple", "inductors: L1, L2"]),
    "coupling a resistor": (MI + "inductors: [L1, R2], k: 0.5}", "L1, >R2",
                            ["'R2' is a resistor", "couples two inductors"]),
    "an inductor coupled with itself": (MI + "inductors: [L1, L1], k: 0.5}", "L1, >L1",
                                        ["couples 'L1' with itself"]),
    "inductors not a list": (MI + "inductors: L1, k: 0.5}", "inductors: >L1",
                             ["'inductors' must name two elements"]),
    "inductors a list of three": (MI + "inductors: [L1, L2, R2], k: 0.5}", "inductors: >[L1",
                                  ["'inductors' must name two elements"]),
}


def bad_netlist(tmp_path, extra: str, probes: str = "[v(body)]"):
    """The netlist with `extra` as its last element: its path and its lines."""
    text = BASE.replace("EXTRA", "  " + extra).replace("PROBES", probes)
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    return f, text.splitlines()


def position(lines, at: str, first: str) -> tuple:
    """(line, column) of the text after '>' in `at`, found after the text before it, on the
    line that starts with `first`."""
    before, _, token = at.partition(">")
    i = next(i for i, line in enumerate(lines) if line.startswith(first))
    k = lines[i].find(before + token)
    assert k >= 0, f"{at!r} not in {lines[i]!r}"
    return i + 1, k + len(before) + 1


def assert_error(status, err, f, line, col, words):
    assert status == 2, err
    assert "Traceback" not in err
    first = err.strip().splitlines()[0]
    assert first.startswith(f"{f}:{line}:{col}: error: "), err
    for w in words:
        assert w in err, f"{w!r} not in {err!r}"


@pytest.mark.parametrize("command", ["check", "run"])
@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_input_at_its_value(tmp_path, case, command):
    extra, at, words = CASES[case]
    f, lines = bad_netlist(tmp_path, extra)
    args = [command, f] + (["--out", tmp_path / "out"] if command == "run" else [])
    status, _, err = run(args)
    assert_error(status, err, f, *position(lines, at, "  " + extra), words)


@pytest.mark.parametrize("case", ["port in the wrong domain", "a gain of the wrong unit",
                                  "an inductor that does not exist"])
def test_bad_input_in_a_subprocess(tmp_path, case):
    """The same through `python -m netsim`: exit 2, no traceback, whatever the process state."""
    extra, at, words = CASES[case]
    f, lines = bad_netlist(tmp_path, extra)
    r = run_netsim(["run", f, "--out", tmp_path / "out"])
    assert_error(r.returncode, r.stderr, f, *position(lines, at, "  " + extra), words)


def test_probe_of_a_coupler_without_port_in_probes(tmp_path):
    """`f(M)` in `probes:` (not a control): at the probe, naming the ports."""
    f, lines = bad_netlist(tmp_path, "X: {type: resistor, nodes: [z, ground], R: 1}",
                           "[v(body), f(M)]")
    status, _, err = run(["check", f])
    assert_error(status, err, f, *position(lines, "v(body), >f(M)", "probes:"),
                 ["probe f(M): M is a dc_motor with ports a, b; name the port", "f(M.a) or f(M.b)"])


def test_the_sound_netlist_is_accepted(tmp_path):
    """The base netlist with a sky-hook force and a coupling: every case above is one mistake."""
    f, _ = bad_netlist(tmp_path, FS + "control: v(body), gain: 3 N*s/m}\n  "
                       + MI + "inductors: [L1, L2], k: 0.5}")
    status, out, err = run(["check", f])
    assert status == 0, err
    net = netsim.load(str(f))
    F = net.elements["F"]
    assert F.kind == CONTROLLED["through_source"] and F.value == 3.0 and F.control.text == "v(body)"
    assert F.control.unit == "m/s" and F.control.domain == "translational"
    assert net.elements["K"].coupled == ("L1", "L2")


@pytest.mark.parametrize("source, probe, expected", [
    ("N", "m/s", "N*s/m"), ("V", "V", ""), ("A", "V", "A/V"), ("V", "A", "V/A"),
    ("N*m", "rad/s", "N*m*s/rad"), ("m^3/s", "Pa", "m^3/(s*Pa)"), ("V", "N*m", "V/(N*m)"),
    ("W", "K", "W/K"), ("m/s", "m/s", ""), ("Pa", "m^3/s", "Pa*s/m^3"),
])
def test_gain_unit(source, probe, expected):
    """The gain's unit written simply; reference: pint, gain × probe = source exactly."""
    import pint

    assert controlled.gain_unit(source, probe) == expected
    ureg = pint.UnitRegistry()
    q = ureg.Quantity(1.0, expected or "dimensionless") * ureg.Quantity(1.0, probe)
    assert q.to(source).magnitude == pytest.approx(1.0, rel=1e-15)


# --- controlled sources inside parts ---------------------------------------------------------

PARTS = {
    "skyhook.yaml": """\
        # a sky-hook damper as a part: a force on its port controlled by the port's velocity
        part: skyhook
        domain: translational
        ports: [body]
        parameters: {c: null}
        elements:
          F: {type: force_source, nodes: [body, ground], control: v(body), gain: c}
        """,
    "follower.yaml": """\
        # a mass on a spring, and a force on the port controlled by the inner spring's force
        part: follower
        domain: translational
        ports: [top]
        parameters: {g: null}
        elements:
          MI: {type: mass, nodes: [inner], m: 0.5 kg}
          KI: {type: spring, nodes: [top, inner], k: 300 N/m}
          F: {type: force_source, nodes: [top, ground], control: f(KI), gain: g}
          FV: {type: force_source, nodes: [inner, ground], control: "v(inner, top)", gain: 2 N*s/m}
        """,
    "pair.yaml": """\
        part: pair
        domain: electrical
        ports: [p, s]
        parameters: {kc: 0.9}
        elements:
          LP: {type: inductor, nodes: [p, ground], L: 1 mH}
          LS: {type: inductor, nodes: [s, ground], L: 4 mH}
          KK: {type: mutual_inductance, inductors: [LP, LS], k: kc}
        """,
    "badpair.yaml": """\
        part: badpair
        domain: electrical
        ports: [p]
        elements:
          LP: {type: inductor, nodes: [p, ground], L: 1 mH}
          KK: {type: mutual_inductance, inductors: [LP, LX], k: 0.5}
        """,
    "badctl.yaml": """\
        part: badctl
        domain: translational
        ports: [top]
        elements:
          F: {type: force_source, nodes: [top, ground], control: v(nope), gain: 1 N*s/m}
        """,
}

PLANT = """\
netsim: 1
name: plant
elements:
  M: {type: mass, nodes: [body], m: 2 kg}
  K: {type: spring, nodes: [body, base], k: 800 N/m}
  Y: {type: velocity_source, nodes: [base, ground], waveform: {shape: step, value: 0.1 m/s}}
EXTRA
probes: [v(body), x(body), f(K)]
analyses:
  transient: {stop: 0.5 s, step: 1 ms, rtol: 1e-9}
"""


@pytest.fixture
def part_library(tmp_path, monkeypatch):
    """components/ copied with the parts above added, NETSIM_COMPONENTS pointed at the copy."""
    folder = tmp_path / "components"
    shutil.copytree(library.components_dir(), folder)
    for name, text in PARTS.items():
        (folder / "parts" / name).write_text(textwrap.dedent(text))
    monkeypatch.setenv("NETSIM_COMPONENTS", str(folder))
    library.clear_caches()
    yield folder
    monkeypatch.delenv("NETSIM_COMPONENTS")
    library.clear_caches()


def plant(extra: str) -> str:
    return PLANT.replace("EXTRA", textwrap.indent(textwrap.dedent(extra), "  "))


def test_control_of_a_part_port(part_library):
    """The part's `v(body)` is its port, mapped to the netlist's node; reference: the same
    network with a damper to ground (a force c·v(body) into ground is that damper): equal
    to the last bit."""
    net = netsim.loads(plant("S: {type: part, part: skyhook, ports: {body: body}, c: 30 N*s/m}"))
    F = net.elements["S.F"]
    assert F.control.ref.targets == ("body",) and F.control.text == "v(body)" and F.value == 30
    a = netsim.simulate(net)
    b = netsim.simulate(netsim.loads(plant("D: {type: damper, nodes: [body, ground], b: 30}")))
    for p in ("v(body)", "x(body)", "f(K)"):
        assert np.abs(a[p] - b[p]).max() <= 1e-12 * np.abs(b[p]).max(), p


def test_control_of_a_part_inner_element_and_node(part_library):
    """`f(KI)` and `v(inner, top)` inside the part name its own element and node and its
    port; reference: the same network written flat (the part's elements by hand), equal to
    1e-12 of each probe's peak."""
    net = netsim.loads(plant("P: {type: part, part: follower, ports: {top: body}, g: 0.5}"))
    assert net.elements["P.F"].control.ref.targets == ("P.KI",)
    assert net.elements["P.FV"].control.ref.targets == ("P.inner", "body")
    flat = plant("""\
        MI: {type: mass, nodes: [inner], m: 0.5 kg}
        KI: {type: spring, nodes: [body, inner], k: 300 N/m}
        F: {type: force_source, nodes: [body, ground], control: f(KI), gain: 0.5}
        FV: {type: force_source, nodes: [inner, ground], control: "v(inner, body)", gain: 2}
        """)
    a, b = netsim.simulate(net), netsim.simulate(netsim.loads(flat))
    for p in ("v(body)", "x(body)", "f(K)"):
        assert np.abs(a[p] - b[p]).max() <= 1e-12 * np.abs(b[p]).max(), p


def test_control_errors_in_a_part_at_the_instance(part_library, tmp_path):
    """A control naming a node the part lacks, and a gain of the wrong unit passed by the
    instance: exit 2 at the part instance in the netlist (not in the library's file)."""
    for extra, words in [
        ("B: {type: part, part: badctl, ports: {top: body}}",
         ["element B.F control v(nope): no node 'B.nope'"]),
        ("S: {type: part, part: skyhook, ports: {body: body}, c: 3 kg}",
         ["element S.F gain: expected a value in N*s/m, got kg"]),
        ("T: {type: part, part: badpair, ports: {p: pn}}",
         ["element T.KK: no element 'T.LX' to couple"]),
    ]:
        text = plant(extra)
        f = tmp_path / "inpart.yaml"
        f.write_text(text)
        line = text.splitlines().index("  " + extra) + 1
        for command in ("check", "run"):
            status, _, err = run([command, f, "--out", tmp_path / "out"] if command == "run"
                                 else [command, f])
            assert_error(status, err, f, line, 3, words)


def test_coupling_in_a_part(part_library):
    """A mutual inductance inside a part couples the part's own inductors."""
    net = netsim.loads(plant("""\
        V1: {type: voltage_source, nodes: [vin, ground], waveform: 1 V}
        T: {type: part, part: pair, ports: {p: vin, s: sec}, kc: 0.5}
        RS: {type: resistor, nodes: [sec, ground], R: 1 ohm}
        """))
    kk = net.elements["T.KK"]
    assert kk.coupled == ("T.LP", "T.LS") and kk.value == 0.5


# --- the reader resolves only what needs it ---------------------------------------------------

def test_resolve_gets_only_the_controlled_and_coupling_elements(monkeypatch):
    """A plain netlist never calls `controlled.resolve`; one with a controlled source and a
    coupling passes it exactly those two elements (no scan of the others)."""
    calls = []
    real = controlled.resolve
    monkeypatch.setattr(controlled, "resolve", lambda net, els: (calls.append(list(els)),
                                                                 real(net, els)))
    many = "\n".join(f"  R{i}: {{type: resistor, nodes: [n{i}, n{i + 1}], R: 1}}"
                     for i in range(200))
    head = "netsim: 1\nname: many\nelements:\n  V: {type: voltage_source, nodes: [n0, 0], waveform: 1}\n"
    tail = "  RL: {type: resistor, nodes: [n200, 0], R: 1}\n"
    netsim.loads(head + many + "\n" + tail)
    assert calls == []
    extra = ("  L1: {type: inductor, nodes: [n200, a], L: 1 mH}\n"
             "  L2: {type: inductor, nodes: [b, 0], L: 1 mH}\n"
             "  RB: {type: resistor, nodes: [b, 0], R: 1}\n"
             "  RA: {type: resistor, nodes: [a, 0], R: 1}\n"
             "  K: {type: mutual_inductance, inductors: [L1, L2], k: 0.5}\n"
             "  E: {type: vcvs, nodes: [e, 0], control: v(n3), gain: 2}\n"
             "  RE: {type: resistor, nodes: [e, 0], R: 1}\n")
    net = netsim.loads(head + many + "\n" + tail + extra)
    assert [[el.name for el in els] for els in calls] == [["K", "E"]]
    assert net.elements["E"].control.text == "v(n3)" and net.elements["E"].value == 2.0


# --- couplings that make no physical sense ---------------------------------------------------

THREE = """\
netsim: 1
name: three
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: 1 V}
  L1: {type: inductor, nodes: [in, ground], L: 1 mH}
  L2: {type: inductor, nodes: [b, ground], L: 4 mH}
  L3: {type: inductor, nodes: [c, ground], L: 9 mH}
  R2: {type: resistor, nodes: [b, ground], R: 1 ohm}
  R3: {type: resistor, nodes: [c, ground], R: 1 ohm}
  K12: {type: mutual_inductance, inductors: [L1, L2], k: K12}
  K13: {type: mutual_inductance, inductors: [L1, L3], k: K13}
  K23: {type: mutual_inductance, inductors: [L2, L3], k: K23}
analyses:
  transient: {stop: 1 ms, step: 0.1 ms}
"""


def test_three_coupled_inductors(tmp_path):
    """Pairwise |k| <= 1 is not enough for three inductors: k12 = k13 = k23 = −0.9 makes the
    inductance matrix indefinite (reference: its eigenvalues by numpy, the least one of
    [[1, −.9·2, −.9·3], [−.9·2, 4, −.9·6], [−.9·3, −.9·6, 9]] mH negative), an input error at
    the last coupling's k; 0.5 each (positive definite) loads; k = 1 each (rank one, an ideal
    three-winding transformer) loads."""
    L = 1e-3 * np.array([[1, -1.8, -2.7], [-1.8, 4, -5.4], [-2.7, -5.4, 9]])
    assert np.linalg.eigvalsh(L).min() < 0
    bad = THREE.replace("k: K12", "k: -0.9").replace("k: K13", "k: -0.9").replace("k: K23", "k: -0.9")
    f = tmp_path / "three.yaml"
    f.write_text(bad)
    status, _, err = run(["check", f])
    line = next(i for i, t in enumerate(bad.splitlines(), 1) if t.startswith("  K23:"))
    col = bad.splitlines()[line - 1].index("-0.9") + 1
    assert_error(status, err, f, line, col, ["K12, K13, K23", "L1, L2, L3", "indefinite"])
    for k in ("0.5", "1"):
        good = THREE
        for name in ("K12", "K13", "K23"):
            good = good.replace(f"k: {name}", f"k: {k}")
        f.write_text(good)
        status, _, err = run(["check", f])
        assert status == 0, err


def test_a_pair_coupled_twice(tmp_path):
    text = THREE.replace("k: K12", "k: 0.5").replace(
        "  K13: {type: mutual_inductance, inductors: [L1, L3], k: K13}",
        "  K13: {type: mutual_inductance, inductors: [L2, L1], k: 0.3}").replace(
        "k: K23", "k: 0.2")
    f = tmp_path / "twice.yaml"
    f.write_text(text)
    status, _, err = run(["check", f])
    lines = text.splitlines()
    line = next(i for i, t in enumerate(lines, 1) if t.startswith("  K13:"))
    assert_error(status, err, f, line, lines[line - 1].index("[L2") + 1,
                 ["L2 and L1 are coupled already, by K12"])


def test_domain_clash_through_a_part_port_at_the_instance(part_library, tmp_path):
    """A part's electrical port connected to a translational node: at the instance."""
    text = plant("T: {type: part, part: pair, ports: {p: body, s: sec}}")
    f = tmp_path / "clash.yaml"
    f.write_text(text)
    line = text.splitlines().index("  T: {type: part, part: pair, ports: {p: body, s: sec}}") + 1
    status, _, err = run(["check", f])
    assert_error(status, err, f, line, 3, ["node 'body' is translational", "T.LP is electrical"])
