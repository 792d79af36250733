"""Symbolic G(s) (`tf --symbolic`) with couplers, controlled sources and coupled inductors
(contract extension A2): the coupler's constant is a symbol (the netlist's parameter, or the
type's parameter name when the netlist gave a number).

Each reference is a sympy expression derived by hand here (reflected impedances, loop and
node equations solved with sympy), compared exactly: simplify(netsim − hand) == 0.
"""
from __future__ import annotations

import pytest

sp = pytest.importorskip("sympy")

import netsim  # noqa: E402
from netsim.analysis.symbolic import symbolic_transfer_function  # noqa: E402
from netsim.analysis.transfer import transfer_function  # noqa: E402


def g_of(sym):
    """The symbolic G(s) as one expression, and its symbols by name."""
    return sym.num / sym.den, {str(x): x for x in (sym.num / sym.den).free_symbols}


def same(got, ref):
    assert sp.simplify(sp.together(got - ref)) == 0, (sp.factor(got), sp.factor(ref))


DCM = """
netsim: 1
name: dcm
parameters: {R: 1 ohm, L: 0.5 mH, K: 0.05 V*s/rad, J1: 1e-4 kg*m^2, J2: 4e-3 kg*m^2, n: 5,
             b1: 2e-5 N*m*s/rad, b2: 1e-3 N*m*s/rad}
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: step, value: 12 V}}
  R1: {type: resistor, nodes: [in, m1], R: R}
  L1: {type: inductor, nodes: [m1, m2], L: L}
  M:  {type: dc_motor, nodes: [m2, ground, rotor, ground], K: K}
  J1: {type: inertia, nodes: [rotor], J: J1}
  B1: {type: rotary_damper, nodes: [rotor, ground], b: b1}
  G:  {type: gear, nodes: [rotor, ground, load, ground], n: n}
  J2: {type: inertia, nodes: [load], J: J2}
  B2: {type: rotary_damper, nodes: [load, ground], b: b2}
probes: [w(load), "tau(M.b)"]
"""


def test_dc_motor_gear_symbolic_by_hand():
    net = netsim.loads(DCM)
    sym = symbolic_transfer_function(net, output="w(load)")
    g, x = g_of(sym)
    assert set(x) == {"R", "L", "K", "J1", "J2", "n", "b1", "b2", "s"}
    s, R, L, K, J1, J2, n, b1, b2 = (x[k] for k in ("s", "R", "L", "K", "J1", "J2", "n", "b1", "b2"))
    J, b = J1 + J2 / n**2, b1 + b2 / n**2                   # the load seen at the rotor
    w_rotor = K / ((L * s + R) * (J * s + b) + K**2)
    same(g, w_rotor / n)
    assert sym.check(transfer_function(net, output="w(load)")) < 1e-12


def test_dc_motor_port_probe_symbolic():
    """tau(M.b), the motor's port-b through variable: −K·i (the torque the shaft takes from
    the motor flows into it): −K·V/((L s + R) + K²/(J s + b))."""
    net = netsim.loads(DCM)
    g, x = g_of(symbolic_transfer_function(net, output="tau(M.b)"))
    s, R, L, K, J1, J2, n, b1, b2 = (x[k] for k in ("s", "R", "L", "K", "J1", "J2", "n", "b1", "b2"))
    zm = (J1 + J2 / n**2) * s + b1 + b2 / n**2
    same(g, -K / ((L * s + R) + K**2 / zm))


def test_a_numeric_coupler_constant_becomes_its_parameters_symbol():
    """`n: 4` with no parameter n: the symbol n (value 4); a second gear with a number, and a
    netlist parameter of the same name, take the element's name after it."""
    net = netsim.loads("""
netsim: 1
name: g2
parameters: {Ja: 2e-4 kg*m^2, Jb: 3e-2 kg*m^2, Jc: 1e-3 kg*m^2, bb: 5e-3 N*m*s/rad}
elements:
  T1: {type: torque_source, nodes: [ground, a], waveform: {shape: step, value: 1 N*m}}
  Ja: {type: inertia, nodes: [a], J: Ja}
  G:  {type: gear, nodes: [a, ground, b, ground], n: 4}
  Jb: {type: inertia, nodes: [b], J: Jb}
  Bb: {type: rotary_damper, nodes: [b, ground], b: bb}
  G2: {type: gear, nodes: [b, ground, c, ground], n: 3}
  Jc: {type: inertia, nodes: [c], J: Jc}
probes: [w(a)]
""")
    sym = symbolic_transfer_function(net, output="w(a)")
    g, x = g_of(sym)
    assert {"n", "n_G2"} <= set(x)
    assert sym.values[x["n"]] == 4.0 and sym.values[x["n_G2"]] == 3.0
    s, n, n2, Ja, Jb, Jc, bb = (x[k] for k in ("s", "n", "n_G2", "Ja", "Jb", "Jc", "bb"))
    j_eq = Ja + (Jb + Jc / n2**2) / n**2
    same(g, 1 / (j_eq * s + bb / n**2))
    assert sym.check(transfer_function(net, output="w(a)")) < 1e-12


def test_loudspeaker_impedance_symbolic():
    net = netsim.loads("""
netsim: 1
name: speaker
parameters: {Re: 6 ohm, Le: 0.5 mH, Bl: 7 T*m, m: 20 g, c: 1.5 N*s/m, k: 2000 N/m}
elements:
  I1: {type: current_source, nodes: [ground, in], waveform: {shape: step, value: 1 A}}
  R:  {type: resistor, nodes: [in, a], R: Re}
  L:  {type: inductor, nodes: [a, b], L: Le}
  VC: {type: voice_coil, nodes: [b, ground, cone, ground], Bl: Bl}
  M:  {type: mass, nodes: [cone], m: m}
  D:  {type: damper, nodes: [cone, ground], b: c}
  K:  {type: spring, nodes: [cone, ground], k: k}
probes: [v(in)]
""")
    sym = symbolic_transfer_function(net, output="v(in)")
    assert sym.input_label == "i(I1)"
    g, x = g_of(sym)
    s, Re, Le, Bl, m, c, k = (x[k] for k in ("s", "Re", "Le", "Bl", "m", "c", "k"))
    same(g, Re + Le * s + Bl**2 / (m * s + c + k / s))


def test_piston_symbolic():
    """Flow into the chamber: q = C·s·p + A·v, A·p = (m s + b + k/s)·v, so
    v/q = A / (C·(m s² + b s + k) + A²)."""
    net = netsim.loads("""
netsim: 1
name: piston
parameters: {A: 1e-3 m^2, C: 1e-11 m^3/Pa, m: 10 kg, k: 1e5 N/m, b: 50 N*s/m}
elements:
  Q:  {type: flow_source, nodes: [ground, ch], waveform: {shape: step, value: 1e-5 m^3/s}}
  Cf: {type: fluid_capacitance, nodes: [ch], C: C}
  P:  {type: piston, nodes: [ch, ground, rod, ground], A: A}
  M:  {type: mass, nodes: [rod], m: m}
  K:  {type: spring, nodes: [rod, ground], k: k}
  B:  {type: damper, nodes: [rod, ground], b: b}
probes: [v(rod)]
""")
    g, x = g_of(symbolic_transfer_function(net, output="v(rod)"))
    s, A, C, m, k, b = (x[k] for k in ("s", "A", "C", "m", "k", "b"))
    same(g, A / (C * (m * s**2 + b * s + k) + A**2))


def test_electrical_gyrator_symbolic():
    """A gyrator (i(a) = v(b)/r) loaded by R ∥ C: Z_in = r²/Z_load = r²·(1 + s R C)/R; its
    r is the literal's symbol, p = 1/r."""
    net = netsim.loads("""
netsim: 1
name: gy
parameters: {R: 1 kohm, C: 1 uF}
elements:
  I1: {type: current_source, nodes: [ground, a], waveform: {shape: step, value: 1 mA}}
  X:  {type: gyrator, nodes: [a, ground, b, ground], r: 50 ohm}
  RL: {type: resistor, nodes: [b, ground], R: R}
  CL: {type: capacitor, nodes: [b, ground], C: C}
probes: [v(a)]
""")
    sym = symbolic_transfer_function(net, output="v(a)")
    g, x = g_of(sym)
    s, r, R, C = (x[k] for k in ("s", "r", "R", "C"))
    same(g, r**2 * (1 + s * R * C) / R)
    assert sym.values[r] == 50.0
    assert sym.check(transfer_function(net, output="v(a)")) < 1e-12


def test_controlled_sources_symbolic():
    """vcvs: v(b) = A·v(a) after an RC low pass, A/(1 + s R1 C1); cccs: β·i(R2) into
    R3 ∥ C3 (i(R2) = v(b)/R2): v(c)/v(in) = A/(1 + s R1 C1) · β R3/(R2 (1 + s R3 C3))."""
    net = netsim.loads("""
netsim: 1
name: ctl
parameters: {R1: 1 kohm, C1: 1 uF, A: 10, R2: 2 kohm, beta: 3, R3: 500 ohm, C3: 2 uF}
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: step, value: 1 V}}
  R1: {type: resistor, nodes: [in, a], R: R1}
  C1: {type: capacitor, nodes: [a, ground], C: C1}
  E1: {type: vcvs, nodes: [b, ground], control: v(a), gain: A}
  R2: {type: resistor, nodes: [b, ground], R: R2}
  F1: {type: cccs, nodes: [ground, c], control: i(R2), gain: beta}
  R3: {type: resistor, nodes: [c, ground], R: R3}
  C3: {type: capacitor, nodes: [c, ground], C: C3}
probes: [v(b), v(c)]
""")
    gb, x = g_of(symbolic_transfer_function(net, output="v(b)"))
    s, R1, C1, A = (x[k] for k in ("s", "R1", "C1", "A"))
    same(gb, A / (1 + s * R1 * C1))
    sym = symbolic_transfer_function(net, output="v(c)")
    gc, x = g_of(sym)
    R2, beta, R3, C3 = (x[k] for k in ("R2", "beta", "R3", "C3"))
    same(gc, A / (1 + s * R1 * C1) * beta * R3 / (R2 * (1 + s * R3 * C3)))
    assert sym.check(transfer_function(net, output="v(c)")) < 1e-12


@pytest.mark.parametrize("kv", ["0.9", "1"])
def test_mutual_inductance_symbolic(kv):
    """Coupled inductors, dots on the first nodes: v(a) = s L1 i1 + s M i2, v(b) = s M i1 +
    s L2 i2, M = k√(L1 L2); i1 = (V − v(a))/R1, i2 = −v(b)/R2 (solved here with sympy)."""
    net = netsim.loads(f"""
netsim: 1
name: mut
parameters: {{R1: 10 ohm, L1: 1 mH, L2: 4 mH, R2: 50 ohm, k: {kv}}}
elements:
  V1: {{type: voltage_source, nodes: [in, ground], waveform: {{shape: step, value: 1 V}}}}
  Ra: {{type: resistor, nodes: [in, a], R: R1}}
  L1: {{type: inductor, nodes: [a, ground], L: L1}}
  L2: {{type: inductor, nodes: [b, ground], L: L2}}
  K1: {{type: mutual_inductance, inductors: [L1, L2], k: k}}
  Rb: {{type: resistor, nodes: [b, ground], R: R2}}
probes: [v(b)]
""")
    sym = symbolic_transfer_function(net, output="v(b)")
    g, x = g_of(sym)
    s, R1, L1, L2, R2, k = (x[k] for k in ("s", "R1", "L1", "L2", "R2", "k"))
    va, vb, i1, i2, V = sp.symbols("va vb i1 i2 V")
    M = k * sp.sqrt(L1 * L2)
    sol = sp.solve([va - (s * L1 * i1 + s * M * i2), vb - (s * M * i1 + s * L2 * i2),
                    i1 - (V - va) / R1, i2 + vb / R2], [va, vb, i1, i2], dict=True)[0]
    same(g, sol[vb] / V)
    assert sym.check(transfer_function(net, output="v(b)")) < 1e-9
