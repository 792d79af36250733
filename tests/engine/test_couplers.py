"""Couplers, controlled sources and mutual inductance in the engine (contract extension A2).

References, each written here and not computed by netsim:
- the MNA stamps of E·ẋ + G·x = B·u written out by hand (as tests/engine/test_stamps.py);
- two inertias on a gear: w(a) = n·w(b) and the reflected inertia, w(a) = tau·t/(J1 + J2/n²);
- losslessness: across(a)·through(a) + across(b)·through(b) = 0 (to 1e-12 of the port power);
- mutual inductance: k = 1 gives v2 = v1·sqrt(L2/L1) (closed form); k = 0.5 against scipy's
  solve_ivp (rtol 1e-12) on the coupled ODE written by hand;
- singular networks made by couplers or controlled sources: exit 3, naming them.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import netsim
from netsim.engine.assemble import assemble
from netsim.engine.signals import prepare
from netsim.errors import SimulationError
from netsim.model.netlist import loads

HEAD = "netsim: 1\nname: c\ndomain: electrical\nelements:\n"


def _system(body: str):
    """The assembled system (no probes) of a netlist with these element lines."""
    return assemble(loads(HEAD + body + "probes: []\n"), probes=[])


def _dense(s):
    return s.E.toarray(), s.G.toarray(), s.B.toarray()


# ------------------------------------------------------------------- stamps by hand

def test_transformer_stamp():
    """v(a)-v(b) = n·(v(c)-v(d)); own unknown j = through(a) leaves a, enters b;
    through(b) = -n·j leaves c, enters d."""
    s = _system("  T: {type: transformer, nodes: [a, b, c, d], n: 3}\n")
    assert s.names == ["v(a)", "v(b)", "v(c)", "v(d)", "f(T)"]
    n = 3.0
    G = [[0, 0, 0, 0, 1], [0, 0, 0, 0, -1], [0, 0, 0, 0, -n], [0, 0, 0, 0, n],
         [1, -1, -n, n, 0]]
    E, Gs, B = _dense(s)
    assert E.tolist() == np.zeros((5, 5)).tolist()
    assert Gs.tolist() == np.asarray(G, float).tolist()
    assert B.shape == (5, 0)


def test_gyrator_stamp():
    """g = 1/r: through(a) = g·(v(c)-v(d)) leaves a; through(b) = -g·(v(a)-v(b)) leaves c."""
    s = _system("  Y: {type: gyrator, nodes: [a, b, c, d], r: 4}\n")
    assert s.names == ["v(a)", "v(b)", "v(c)", "v(d)"]
    g = 0.25
    G = [[0, 0, g, -g], [0, 0, -g, g], [-g, g, 0, 0], [g, -g, 0, 0]]
    E, Gs, _ = _dense(s)
    assert not E.any()
    assert Gs.tolist() == np.asarray(G, float).tolist()


R = "  R: {type: resistor, nodes: [c, d], R: 2}\n"
RG = [[0.5, -0.5], [-0.5, 0.5]]           # the resistor's block on (c, d)


def _with_resistor(block, size):
    """A G matrix of `size` with the resistor's stamp on v(c), v(d) (indices 2, 3)."""
    G = np.zeros((size, size))
    G[2:4, 2:4] = RG
    for (i, j), v in block.items():
        G[i, j] += v
    return G


@pytest.mark.parametrize("typ, control, gain", [("vcvs", "'v(c,d)'", "4"),
                                                ("ccvs", "i(R)", "4 ohm")])
def test_controlled_across_stamp(typ, control, gain):
    """v(a) - v(b) = 4·control: v(c,d), or i(R) = (v(c)-v(d))/2 (so 2·(v(c)-v(d)))."""
    s = _system(f"  X: {{type: {typ}, nodes: [a, b], control: {control}, gain: {gain}}}\n" + R)
    assert s.names == ["v(a)", "v(b)", "v(c)", "v(d)", "f(X)"]
    c = 4.0 if typ == "vcvs" else 4.0 / 2.0
    G = _with_resistor({(0, 4): 1, (1, 4): -1, (4, 0): 1, (4, 1): -1, (4, 2): -c, (4, 3): c}, 5)
    E, Gs, B = _dense(s)
    assert not E.any() and B.shape == (5, 0)
    assert Gs.tolist() == G.tolist()


@pytest.mark.parametrize("typ, control, gain", [("vccs", "'v(c,d)'", "3 S"),
                                                ("cccs", "i(R)", "3")])
def test_controlled_through_stamp(typ, control, gain):
    """through = 3·control from a to b: KCL rows a (+) and b (-) gain the control's terms."""
    s = _system(f"  X: {{type: {typ}, nodes: [a, b], control: {control}, gain: {gain}}}\n" + R)
    assert s.names == ["v(a)", "v(b)", "v(c)", "v(d)"]
    c = 3.0 if typ == "vccs" else 3.0 / 2.0
    G = _with_resistor({(0, 2): c, (0, 3): -c, (1, 2): -c, (1, 3): c}, 4)
    E, Gs, _ = _dense(s)
    assert not E.any()
    assert Gs.tolist() == G.tolist()


def test_mutual_inductance_stamp():
    """L1 = 1 H, L2 = 4 H, k = 0.5: M = k·sqrt(L1·L2) = 1 at E[j1, j2] and E[j2, j1]."""
    s = _system("  L1: {type: inductor, nodes: [a, ground], L: 1}\n"
                "  L2: {type: inductor, nodes: [b, ground], L: 4}\n"
                "  K: {type: mutual_inductance, inductors: [L1, L2], k: 0.5}\n")
    assert s.names == ["v(a)", "v(b)", "f(L1)", "f(L2)"]
    E = [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 1, 1], [0, 0, 1, 4]]
    G = [[0, 0, 1, 0], [0, 0, 0, 1], [-1, 0, 0, 0], [0, -1, 0, 0]]
    Es, Gs, _ = _dense(s)
    assert Es.tolist() == np.asarray(E, float).tolist()
    assert Gs.tolist() == np.asarray(G, float).tolist()


# ------------------------------------------------------------------- a gear, reflected inertia

GEAR = """netsim: 1
name: gear
parameters: {J1: 2e-3 kg*m^2, J2: 0.18 kg*m^2, n: 3}
elements:
  T1: {type: torque_source, nodes: [ground, a], waveform: 0.5 N*m}   # drives torque into a
  J1: {type: inertia, nodes: [a], J: J1}
  G:  {type: gear, nodes: [a, ground, b, ground], n: n}
  J2: {type: inertia, nodes: [b], J: J2}
probes: [w(a), w(b)]
analyses:
  transient: {stop: 1 s, step: 10 ms}
"""


def test_two_inertias_on_a_gear_are_one_state():
    """w(a) = n·w(b) exactly, and w(a) = tau·t / (J1 + J2/n²) (reflected inertia), 1e-12."""
    net = netsim.loads(GEAR, file="gear.yaml")
    assert prepare(net, None, ()).reduced().red.A.shape == (1, 1)
    res = netsim.simulate(net)
    wa, wb = res.values
    t = res.time if hasattr(res, "time") else res.t
    J_eff = 2e-3 + 0.18 / 9
    expect = 0.5 * np.asarray(t) / J_eff
    peak = np.abs(expect).max()
    assert np.abs(wa - expect).max() <= 1e-12 * peak
    assert np.abs(wa - 3 * wb).max() <= 1e-12 * peak


# ------------------------------------------------------------------- lossless ports

POWER = {
    "transformer": """
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: sine, amplitude: 5 V, frequency: 50 Hz}}
  R1: {type: resistor, nodes: [in, p], R: 2 ohm}
  X:  {type: transformer, nodes: [p, ground, s, ground], n: 4}
  R2: {type: resistor, nodes: [s, ground], R: 0.5 ohm}
  C2: {type: capacitor, nodes: [s, ground], C: 2 mF}
""",
    "gear": """
  T1: {type: torque_source, nodes: [a, ground], waveform: {shape: sine, amplitude: 2 N*m, frequency: 3 Hz}}
  J1: {type: inertia, nodes: [a], J: 0.01 kg*m^2}
  X:  {type: gear, nodes: [a, ground, b, ground], n: -2.5}
  K:  {type: torsion_spring, nodes: [b, ground], k: 40 N*m/rad}
  B:  {type: rotary_damper, nodes: [b, ground], b: 0.3 N*m*s/rad}
""",
    "dc_motor": """
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: step, value: 12 V}}
  R1: {type: resistor, nodes: [in, m1], R: 1 ohm}
  L1: {type: inductor, nodes: [m1, m2], L: 0.5 mH}
  X:  {type: dc_motor, nodes: [m2, ground, rotor, ground], K: 0.05 V*s/rad}
  J:  {type: inertia, nodes: [rotor], J: 1e-4 kg*m^2}
  B:  {type: rotary_damper, nodes: [rotor, ground], b: 1e-3 N*m*s/rad}
""",
    "piston": """
  P1: {type: pressure_source, nodes: [h, ground], waveform: {shape: sine, amplitude: 2e5 Pa, frequency: 3 Hz}}
  O1: {type: fluid_resistance, nodes: [h, c], R: 1e9 Pa*s/m^3}
  X:  {type: piston, nodes: [c, ground, rod, ground], A: 2e-3 m^2}
  M:  {type: mass, nodes: [rod], m: 5 kg}
  K:  {type: spring, nodes: [rod, ground], k: 2e4 N/m}
  B:  {type: damper, nodes: [rod, ground], b: 100 N*s/m}
""",
}


@pytest.mark.parametrize("kind", list(POWER))
def test_couplers_are_lossless(kind):
    """across(a)·through(a) + across(b)·through(b) below 1e-12 of the ports' peak power."""
    text = ("netsim: 1\nname: p\nelements:" + POWER[kind]
            + 'probes: ["v(X.a)", "f(X.a)", "v(X.b)", "f(X.b)"]\n'
            + "analyses:\n  transient: {stop: 0.4 s, step: 1 ms}\n")
    res = netsim.simulate(netsim.loads(text, file=f"{kind}.yaml"))
    va, fa, vb, fb = res.values
    pa, pb = va * fa, vb * fb
    peak = max(np.abs(pa).max(), np.abs(pb).max())
    assert peak > 0
    assert np.abs(pa + pb).max() <= 1e-12 * peak


# ------------------------------------------------------------------- mutual inductance

def _coupled(k, L1=1e-3, L2=4e-3, R1=0.5, R2=8.0, stop=5e-3):
    text = f"""netsim: 1
name: m
domain: electrical
elements:
  V1: {{type: voltage_source, nodes: [in, ground], waveform: {{shape: sine, amplitude: 1 V, frequency: 400 Hz}}}}
  R1: {{type: resistor, nodes: [in, p], R: {R1}}}
  L1: {{type: inductor, nodes: [p, ground], L: {L1}}}
  L2: {{type: inductor, nodes: [s, ground], L: {L2}}}
  R2: {{type: resistor, nodes: [s, ground], R: {R2}}}
  K:  {{type: mutual_inductance, inductors: [L1, L2], k: {k}}}
probes: [v(p), v(s), i(L1), i(L2)]
analyses:
  transient: {{stop: {stop}, step: 1e-5, rtol: 1e-10}}
"""
    return netsim.simulate(netsim.loads(text, file="m.yaml"))


def test_ideal_coupling_k1_closed_form():
    """k = 1: v(s) = v(p)·sqrt(L2/L1) (the same flux links both windings), at every time."""
    res = _coupled(1)
    vp, vs = res.values[0], res.values[1]
    assert np.abs(vs - 2.0 * vp).max() <= 1e-10 * np.abs(vs).max()


def test_mutual_k_half_against_scipy():
    """k = 0.5 against solve_ivp (rtol 1e-12) on [L1 M; M L2]·di/dt = [u - R1·i1; -R2·i2]."""
    from scipy.integrate import solve_ivp

    L1, L2, R1, R2, k = 1e-3, 4e-3, 0.5, 8.0, 0.5
    Lm = np.array([[L1, k * math.sqrt(L1 * L2)], [k * math.sqrt(L1 * L2), L2]])
    Li = np.linalg.inv(Lm)

    def rhs(t, i):
        u = math.sin(2 * math.pi * 400 * t)
        return Li @ np.array([u - R1 * i[0], -R2 * i[1]])

    res = _coupled(k)
    t = np.asarray(res.time if hasattr(res, "time") else res.t)
    sol = solve_ivp(rhs, (0, t[-1]), [0.0, 0.0], method="DOP853", t_eval=t, rtol=1e-12,
                    atol=1e-15)
    i1, i2 = sol.y
    vs_ref = -R2 * i2                                # i(L2) flows s -> ground, so v(s) = -R2·i2
    for got, ref in ((res.values[2], i1), (res.values[3], i2), (res.values[1], vs_ref)):
        assert np.abs(got - ref).max() <= 1e-8 * np.abs(ref).max()


# ------------------------------------------------------------------- singular networks

SINGULAR = {
    "a transformer's port b open (nothing on c, d but the coupler)": (
        "  V1: {type: voltage_source, nodes: [a, ground], waveform: 1}\n"
        "  R1: {type: resistor, nodes: [a, x], R: 1}\n"
        "  T1: {type: transformer, nodes: [x, ground, c, d], n: 2}\n", ["T1"]),
    "two transformers fighting (in parallel)": (
        "  V1: {type: voltage_source, nodes: [a, ground], waveform: 1}\n"
        "  R1: {type: resistor, nodes: [a, x], R: 1}\n"
        "  T1: {type: transformer, nodes: [x, ground, b, ground], n: 2}\n"
        "  T2: {type: transformer, nodes: [x, ground, b, ground], n: 2}\n"
        "  R2: {type: resistor, nodes: [b, ground], R: 1}\n", ["T1", "T2"]),
    "two transformers of different ratios across one source": (
        "  V1: {type: voltage_source, nodes: [a, ground], waveform: 1}\n"
        "  T1: {type: transformer, nodes: [a, ground, b, ground], n: 2}\n"
        "  T2: {type: transformer, nodes: [a, ground, b, ground], n: 3}\n"
        "  R2: {type: resistor, nodes: [b, ground], R: 1}\n", ["T1", "T2"]),
    "a loop of vcvs (v(a) = 2 v(b), v(b) = v(a)/2)": (
        "  E1: {type: vcvs, nodes: [a, ground], control: v(b), gain: 2}\n"
        "  E2: {type: vcvs, nodes: [b, ground], control: v(a), gain: 0.5}\n"
        "  R1: {type: resistor, nodes: [a, ground], R: 1}\n"
        "  R2: {type: resistor, nodes: [b, ground], R: 1}\n"
        "  I1: {type: current_source, nodes: [ground, a], waveform: 1}\n", ["E1", "E2"]),
    "a loop of cccs of loop gain 1": (
        "  R1: {type: resistor, nodes: [a, ground], R: 1}\n"
        "  R2: {type: resistor, nodes: [b, ground], R: 1}\n"
        "  F1: {type: cccs, nodes: [ground, a], control: i(R2), gain: 2}\n"
        "  F2: {type: cccs, nodes: [ground, b], control: i(R1), gain: 0.5}\n"
        "  I1: {type: current_source, nodes: [ground, a], waveform: 1}\n", ["F1", "F2"]),
}


@pytest.mark.parametrize("case", list(SINGULAR))
def test_singular_networks_name_the_couplers(case):
    """SimulationError (exit 3) whose message names each coupler or controlled source."""
    body, culprits = SINGULAR[case]
    net = netsim.loads(HEAD + body + "probes: [v(a)]\nanalyses:\n  transient: {stop: 1 ms, step: 0.1 ms}\n",
                       file="s.yaml")
    with pytest.raises(SimulationError) as err:
        netsim.simulate(net)
    assert err.value.exit_code == 3
    for name in culprits:
        assert name in str(err.value)


def test_cli_exit_3_names_the_coupler(tmp_path):
    """The same through the command line: exit 3, the coupler named on stderr."""
    import subprocess
    import sys

    body, _ = SINGULAR["two transformers fighting (in parallel)"]
    p = tmp_path / "s.yaml"
    p.write_text(HEAD + body + "probes: [v(a)]\nanalyses:\n  transient: {stop: 1 ms, step: 0.1 ms}\n")
    r = subprocess.run([sys.executable, "-m", "netsim", "run", str(p), "--out", str(tmp_path)],
                       capture_output=True, text=True)
    assert r.returncode == 3
    assert "T1" in r.stderr and "T2" in r.stderr


def test_reduce_names_the_laws_that_cancel():
    """reduce_system on a hand-written singular system (two equal transformer rows): the
    message names the elements whose rows cancel, from the unknown names."""
    from netsim.engine.reduce import reduce_system

    G = np.array([[1.0, 0, 1, 1], [0, 1, -2, -2], [1, -2, 0, 0], [1, -2, 0, 0]])
    with pytest.raises(SimulationError, match=r"T1, T2"):
        reduce_system(np.zeros((4, 4)), G, np.zeros((4, 1)), ["v(x)", "v(b)", "f(T1)", "f(T2)"])


def test_reduce_names_the_laws_after_a_differentiation():
    """Two across sources on one capacitor, by hand (unknowns v(a), f(V1), f(V2)): their rows
    are independent of E's until they are differentiated, then they cancel; the message still
    names them (the rows are traced back to the network's equations)."""
    from netsim.engine.reduce import reduce_system

    E = np.diag([2.0, 0, 0])
    G = np.array([[0, 1.0, 1], [1, 0, 0], [1, 0, 0]])
    B = np.array([[0, 0], [1.0, 0], [0, 1]])
    with pytest.raises(SimulationError, match=r"laws of V1, V2"):
        reduce_system(E, G, B, ["v(a)", "f(V1)", "f(V2)"])
