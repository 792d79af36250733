"""`tf`, `ac` and `modes` across domains (contract extension A2): couplers, a gyrator,
coupled inductors.

References, each written here by hand and not with netsim code:

- a DC motor driving an inertia through a gear: with the load's inertia and damping
  reflected to the rotor (J = J1 + J2/n², b = b1 + b2/n²), w_rotor/V = K / ((L s + R)(J s +
  b) + K²) and w_load = w_rotor / n;
- a moving-coil loudspeaker: Z(f) = R_e + jωL_e + (Bl)²/Z_m, Z_m = jωm + c + k/(jω);
- a torque on the a side of a gear: w(a)/tau = 1/(J_eq s + b_eq), one real pole −b_eq/J_eq;
- a piston on a fluid capacitance C with a spring-mass on its rod: the chamber is a spring
  A²/C of the rod, ω_n = √((k + A²/C)/m), ζ = b/(2√((k + A²/C)·m));
- two LC tanks coupled by M = k·√(L1·L2): (L1L2 − M²)ω⁴ − (L1/C2 + L2/C1)ω² + 1/(C1C2) = 0.

Tolerances: 1e-9 relative (coefficients, poles, |Z|); the numerics reach ~1e-14.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import netsim
from netsim.analysis.modes import modes, stages
from netsim.analysis.responses import frequency_response
from netsim.analysis.transfer import transfer_function

TOL = 1e-9

R, L, K, J1, J2, n, b1, b2 = 1.0, 0.5e-3, 0.05, 1e-4, 4e-3, 5.0, 2e-5, 1e-3

DCM = f"""
netsim: 1
name: dcm
parameters: {{R: {R} ohm, L: {L} H, K: {K} V*s/rad, J1: {J1} kg*m^2, J2: {J2} kg*m^2,
              n: {n}, b1: {b1} N*m*s/rad, b2: {b2} N*m*s/rad}}
elements:
  V1: {{type: voltage_source, nodes: [in, ground], waveform: {{shape: step, value: 12 V}}}}
  R1: {{type: resistor, nodes: [in, m1], R: R}}
  L1: {{type: inductor, nodes: [m1, m2], L: L}}
  M:  {{type: dc_motor, nodes: [m2, ground, rotor, ground], K: K}}
  J1: {{type: inertia, nodes: [rotor], J: J1}}
  B1: {{type: rotary_damper, nodes: [rotor, ground], b: b1}}
  G:  {{type: gear, nodes: [rotor, ground, load, ground], n: n}}
  J2: {{type: inertia, nodes: [load], J: J2}}
  B2: {{type: rotary_damper, nodes: [load, ground], b: b2}}
probes: [w(load), w(rotor)]
analyses:
  transfer_function: {{output: w(load)}}
"""


def dcm_reference():
    """w_load/V by hand: the load reflected to the rotor, then w_load = w_rotor/n."""
    J, b = J1 + J2 / n**2, b1 + b2 / n**2
    den = np.array([L * J, L * b + R * J, R * b + K**2])     # (L s + R)(J s + b) + K²
    num = np.array([K / n])
    disc = (L * b + R * J) ** 2 - 4 * L * J * (R * b + K**2)
    poles = sorted(((-(L * b + R * J) + sg * math.sqrt(disc)) / (2 * L * J) for sg in (-1, 1)))
    return num / den[0], den / den[0], poles


def rel(got, ref):
    got, ref = np.asarray(got, complex), np.asarray(ref, complex)
    return float(np.max(np.abs(got - ref) / np.abs(ref)))


def test_dc_motor_gear_inertia_tf_by_hand():
    net = netsim.loads(DCM)
    tf = transfer_function(net)
    num, den, poles = dcm_reference()
    assert tf.num.shape == num.shape and tf.den.shape == den.shape
    assert rel(tf.num, num) < TOL and rel(tf.den, den) < TOL
    assert rel(tf.poles, poles) < TOL
    assert tf.zeros.size == 0
    assert tf.input_label == "v(in)" and tf.output == "w(load)"
    assert tf.unit == "(rad/s)/V"


def test_dc_motor_ac_is_the_hand_g_on_the_axis():
    net = netsim.loads(DCM)
    f = np.geomspace(0.01, 1e4, 60)
    H, probes, src = frequency_response(net, f, outputs=["w(load)", "w(rotor)"])
    num, den, _ = dcm_reference()
    s = 2j * np.pi * f
    g = np.polyval(num, s) / np.polyval(den, s)
    assert rel(H[0], g) < TOL
    assert rel(H[1], n * g) < TOL                  # w(rotor) = n·w(load)


def test_dc_motor_modes_are_the_hand_poles():
    ms = modes(netsim.loads(DCM))
    _, _, poles = dcm_reference()
    assert [m.kind for m in ms] == ["overdamped", "overdamped"]
    assert rel(sorted(m.pole.real for m in ms), poles) < TOL


Re, Le, Bl, mm, c, k = 6.0, 0.5e-3, 7.0, 0.02, 1.5, 2000.0

SPEAKER = f"""
netsim: 1
name: speaker
parameters: {{Re: {Re} ohm, Le: {Le} H, Bl: {Bl} T*m, m: {mm} kg, c: {c} N*s/m, k: {k} N/m}}
elements:
  I1: {{type: current_source, nodes: [ground, in], waveform: {{shape: step, value: 1 A}}}}
  R:  {{type: resistor, nodes: [in, a], R: Re}}
  L:  {{type: inductor, nodes: [a, b], L: Le}}
  VC: {{type: voice_coil, nodes: [b, ground, cone, ground], Bl: Bl}}
  M:  {{type: mass, nodes: [cone], m: m}}
  D:  {{type: damper, nodes: [cone, ground], b: c}}
  K:  {{type: spring, nodes: [cone, ground], k: k}}
probes: [v(in), v(cone)]
"""


def speaker_z(f):
    """Z(f) = R_e + jωL_e + (Bl)²/Z_m(f), Z_m = jωm + c + k/(jω)."""
    w = 2 * np.pi * np.asarray(f)
    zm = 1j * w * mm + c + k / (1j * w)
    return Re + 1j * w * Le + Bl**2 / zm


def test_loudspeaker_impedance_by_ac_and_by_tf():
    net = netsim.loads(SPEAKER)
    f = np.geomspace(1.0, 20e3, 200)
    z = speaker_z(f)
    H, _probes, src = frequency_response(net, f, outputs=["v(in)"])
    assert src.name == "I1"
    assert rel(np.abs(H[0]), np.abs(z)) < TOL
    assert rel(H[0], z) < TOL
    tf = transfer_function(net, output="v(in)")
    assert rel(np.abs(tf.freqresp(f)), np.abs(z)) < TOL
    assert tf.input_label == "i(I1)" and tf.unit == "V/A"
    # the peak of |Z| is at the mechanical resonance, √(k/m) (the coil open: no electrical damping)
    (m1,) = modes(net)
    assert m1.natural_frequency == pytest.approx(math.sqrt(k / mm), rel=TOL)
    assert m1.damping_ratio == pytest.approx(c / (2 * math.sqrt(k * mm)), rel=TOL)


def test_no_stage_estimate_for_a_mass_on_a_coupler_port():
    """The cone's mass is on the voice coil's port: a "rest held rigid" stage would ignore
    the coil; the modes' own damping ratios stand instead."""
    assert stages(netsim.loads(SPEAKER)) == []


Ja, Jb, ng, ba, bb = 2e-4, 3e-2, 4.0, 1e-4, 5e-3

GEAR = f"""
netsim: 1
name: gear
elements:
  T1: {{type: torque_source, nodes: [ground, a], waveform: {{shape: step, value: 1 N*m}}}}
  Ja: {{type: inertia, nodes: [a], J: {Ja} kg*m^2}}
  Ba: {{type: rotary_damper, nodes: [a, ground], b: {ba} N*m*s/rad}}
  G:  {{type: gear, nodes: [a, ground, b, ground], n: {ng}}}
  Jb: {{type: inertia, nodes: [b], J: {Jb} kg*m^2}}
  Bb: {{type: rotary_damper, nodes: [b, ground], b: {bb} N*m*s/rad}}
probes: [w(a), w(b)]
"""


def test_gear_reflects_inertia_and_damping_as_one_over_n_squared():
    """w(a) = n·w(b): the b side is seen from a as J_b/n², b_b/n² (exactly)."""
    net = netsim.loads(GEAR)
    j_eq, b_eq = Ja + Jb / ng**2, ba + bb / ng**2
    tf = transfer_function(net, output="w(a)")
    assert rel(tf.num, [1 / j_eq]) < TOL and rel(tf.den, [1.0, b_eq / j_eq]) < TOL
    assert tf.poles[0] == pytest.approx(-b_eq / j_eq, rel=TOL)
    assert tf.input_label == "tau(T1)" and tf.unit == "(rad/s)/(N*m)"
    tb = transfer_function(net, output="w(b)")
    assert rel(tb.num, [1 / (ng * j_eq)]) < TOL
    (m1,) = modes(net)
    assert m1.kind == "overdamped" and m1.pole.real == pytest.approx(-b_eq / j_eq, rel=TOL)
    assert m1.time_constant == pytest.approx(j_eq / b_eq, rel=TOL)


A_, Cf, mp, kp = 1e-3, 1e-11, 10.0, 1e5


def piston(b: float) -> str:
    """The piston network; no damper for b = 0 (a damper's b must be positive)."""
    damper = f"  B:  {{type: damper, nodes: [rod, ground], b: {b} N*s/m}}\n" if b else ""
    return f"""
netsim: 1
name: piston
elements:
  Q:  {{type: flow_source, nodes: [ground, ch], waveform: {{shape: step, value: 1e-5 m^3/s}}}}
  Cf: {{type: fluid_capacitance, nodes: [ch], C: {Cf} m^3/Pa}}
  P:  {{type: piston, nodes: [ch, ground, rod, ground], A: {A_} m^2}}
  M:  {{type: mass, nodes: [rod], m: {mp} kg}}
  K:  {{type: spring, nodes: [rod, ground], k: {kp} N/m}}
{damper}probes: [v(rod), p(ch)]
"""


@pytest.mark.parametrize("b", [0.0, 50.0])
def test_piston_natural_frequency_includes_the_fluid_spring(b):
    """The chamber is a spring A²/C of the rod; the pressure held between it and the rod's
    spring is a pre-stress (a static state), not a rigid-body mode."""
    net = netsim.loads(piston(b))
    k_tot = kp + A_**2 / Cf
    ms = modes(net)
    assert len(ms) == 1, ms
    assert ms[0].natural_frequency == pytest.approx(math.sqrt(k_tot / mp), rel=TOL)
    assert ms[0].damping_ratio == pytest.approx(b / (2 * math.sqrt(k_tot * mp)), abs=1e-15, rel=TOL)
    assert ms[0].kind == ("undamped" if b == 0 else "oscillating")
    tf = transfer_function(net, output="v(rod)")
    assert tf.input_label == "q(Q)" and tf.unit == "(m/s)/(m^3/s)"
    # v/q = A·s/(C·(m s² + b s + k) s + A² s): after the cancelled pole at 0, A/(C m) over
    assert rel(tf.num, [A_ / (Cf * mp)]) < TOL
    assert tf.den[1] == pytest.approx(b / mp, abs=1e-12)
    assert tf.den[2] == pytest.approx(k_tot / mp, rel=TOL)


def test_free_rod_on_a_fluid_inertance_keeps_its_rigid_mode():
    """A mass on a piston whose chamber drains through an inertance: the flow and the rod
    move together at constant speed (one pole at 0, a free body), not a static state."""
    net = netsim.loads("""
netsim: 1
name: free_rod
elements:
  Q:  {type: flow_source, nodes: [ground, ch], waveform: {shape: step, value: 1e-5 m^3/s}}
  I:  {type: fluid_inertance, nodes: [ch, ground], I: 1e6 Pa*s^2/m^3}
  P:  {type: piston, nodes: [ch, ground, rod, ground], A: 1e-3 m^2}
  M:  {type: mass, nodes: [rod], m: 10 kg}
probes: [v(rod)]
""")
    assert [m.kind for m in modes(net)] == ["rigid"]


L1_, L2_, C1_, C2_, kc = 1e-3, 4e-3, 1e-6, 2e-6, 0.3


def test_coupled_tanks_modes_by_hand():
    net = netsim.loads(f"""
netsim: 1
name: tanks
elements:
  I1: {{type: current_source, nodes: [ground, a], waveform: {{shape: step, value: 1 A}}}}
  L1: {{type: inductor, nodes: [a, ground], L: {L1_} H}}
  C1: {{type: capacitor, nodes: [a, ground], C: {C1_} F}}
  L2: {{type: inductor, nodes: [b, ground], L: {L2_} H}}
  C2: {{type: capacitor, nodes: [b, ground], C: {C2_} F}}
  K1: {{type: mutual_inductance, inductors: [L1, L2], k: {kc}}}
probes: [v(b)]
""")
    m_ = kc * math.sqrt(L1_ * L2_)
    a, b, c_ = L1_ * L2_ - m_**2, -(L1_ / C2_ + L2_ / C1_), 1 / (C1_ * C2_)
    w2 = sorted(((-b + sg * math.sqrt(b * b - 4 * a * c_)) / (2 * a) for sg in (-1, 1)))
    ms = modes(net)
    assert [m.kind for m in ms] == ["undamped", "undamped"]
    assert rel([m.natural_frequency for m in ms], np.sqrt(w2)) < TOL
    # the transfer impedance v(b)/i(I1) on the axis against the loop equations solved here
    f = np.array([50.0, 700.0, 3e3, 2e4])
    H, _p, _s = frequency_response(net, f, outputs=["v(b)"])
    ref = []
    for fi in f:
        s = 2j * np.pi * fi
        # unknowns v_a, v_b, i1, i2: KCL a, KCL b, the two coupled inductor laws
        M = np.array([[s * C1_, 0, 1, 0], [0, s * C2_, 0, 1],
                      [-1, 0, s * L1_, s * m_], [0, -1, s * m_, s * L2_]], complex)
        ref.append(np.linalg.solve(M, [1, 0, 0, 0])[1])
    assert rel(H[0], ref) < TOL


@pytest.mark.parametrize("src, label, unit, g_unit", [
    ("{type: torque_source, nodes: [ground, x], waveform: {shape: step, value: 1 N*m}}",
     "tau(S)", "N*m", "(rad/s)/(N*m)"),
    ("{type: angular_velocity_source, nodes: [x, ground], waveform: {shape: step, value: 1 rad/s}}",
     "w(x)", "rad/s", "1"),
    ("{type: voltage_source, nodes: [x, ground], waveform: {shape: step, value: 1 V}}",
     "v(x)", "V", "(rad/s)/V"),
])
def test_input_named_in_its_domains_symbol(src, label, unit, g_unit):
    """The motor side driven by each kind of source: the header's input in its domain's
    symbol (tau for a torque source, w for an angular velocity source)."""
    if "voltage" in src:
        body = """  R:  {type: resistor, nodes: [x, m], R: 1 ohm}
  M:  {type: dc_motor, nodes: [m, ground, y, ground], K: 0.1 V*s/rad}
  J:  {type: inertia, nodes: [y], J: 1e-3 kg*m^2}"""
        out = "w(y)"
    else:
        body = """  J:  {type: inertia, nodes: [x], J: 1e-3 kg*m^2}
  B:  {type: rotary_damper, nodes: [x, y], b: 1e-2 N*m*s/rad}
  J2: {type: inertia, nodes: [y], J: 1e-3 kg*m^2}"""
        out = "w(y)"
    net = netsim.loads(f"netsim: 1\nname: t\nelements:\n  S:  {src}\n{body}\nprobes: [{out}]\n")
    tf = transfer_function(net, output=out)
    assert tf.input_label == label and tf.input_unit == unit and tf.unit == g_unit


def ideal_tanks(k: str) -> str:
    return f"""
netsim: 1
name: tanks1
elements:
  I1: {{type: current_source, nodes: [ground, a], waveform: {{shape: step, value: 1 A}}}}
  L1: {{type: inductor, nodes: [a, ground], L: {L1_} H}}
  C1: {{type: capacitor, nodes: [a, ground], C: {C1_} F}}
  R1: {{type: resistor, nodes: [a, ground], R: 100 ohm}}
  L2: {{type: inductor, nodes: [b, ground], L: {L2_} H}}
  C2: {{type: capacitor, nodes: [b, ground], C: {C2_} F}}
""" + (f"  K1: {{type: mutual_inductance, inductors: [L1, L2], k: {k}}}\n" if k else "")


def test_ideal_coupling_reflects_the_secondary_capacitor():
    """k = 1: an ideal transformer of ratio √(L1/L2) with L1 magnetizing; C2 is seen on the
    primary as C2·L2/L1, so one mode: ω² = 1/(L1·C), 2ζω = 1/(R1·C), C = C1 + C2·L2/L1."""
    net = netsim.loads(ideal_tanks("1") + "probes: [v(b)]\n")
    c_tot = C1_ + C2_ * L2_ / L1_
    (m1,) = modes(net)
    assert m1.natural_frequency == pytest.approx(1 / math.sqrt(L1_ * c_tot), rel=TOL)
    assert -2 * m1.pole.real == pytest.approx(1 / (100 * c_tot), rel=TOL)


def test_no_stage_estimate_for_a_coupled_inductor():
    """C1 on L1 ∥ R1 is a stage when L1 is alone; coupled to L2 it is not (L2's tank loads it)."""
    alone = netsim.loads(ideal_tanks("") + "probes: [v(a)]\n")
    assert [st["mass"] for st in stages(alone)] == ["C1"]
    assert stages(netsim.loads(ideal_tanks("0.5") + "probes: [v(b)]\n")) == []
