"""Linearisation at a point (extension B3): `netsim.analysis.linearise`.

References, each computed here independently of the engine: the Duffing spring's static
deflection d0 from scipy's brentq on k·d + k3·d³ = F0 and its slope k + 3·k3·d0² by hand,
so f_n = √((k + 3·k3·d0²)/m); a quadratic damper c2·v·|v| at a belt speed v0: b_eff =
2·c2·|v0| and the poles of m·s² + b_eff·s + k by numpy; a Shockley diode's small-signal
resistance n·vt/(I_D + is) (I_D from brentq on the divider's KCL) and the divider's DC
gain r_d/(R + r_d); at rest each slope at 0 (k; is/(n·vt); 0: open); a stop in contact as
its k beside the spring; the 2-DOF rail model's matrices written out by hand. Points are
built here (`RestPoint` with the laws' arguments only: the slope is the module's exact
derivative), so the tests do not depend on the operating-point solver. Tolerances are
relative, 1e-12 (rounding of a few operations), unless said.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import netsim
from netsim.analysis.linearise import (RestPoint, linearise, linearised, needs_linearising,
                                       rest_point)
from netsim.analysis.modes import modes
from netsim.analysis.transfer import transfer_function
from netsim.errors import InputError
from netsim.model import kinds

K, K3, M, F0 = 400.0, 2e6, 1.5, 30.0

DUFFING = f"""
netsim: 1
name: duffing
domain: translational
parameters: {{k: {K} N/m, k3: {K3} N/m^3, m: {M} kg, F0: {F0} N}}
elements:
  M: {{type: mass, nodes: [body], m: m}}
  K1: {{type: spring, nodes: [body, ground], force: k*x + k3*x^3}}
  F: {{type: force_source, nodes: [ground, body], waveform: F0}}
probes: [x(body), f(K1)]
"""


def d0_duffing(k=K, k3=K3, f0=F0):
    """The static deflection of the Duffing spring under a load f0 (k·d + k3·d³ = f0)."""
    return brentq(lambda d: k * d + k3 * d ** 3 - f0, -1.0, 1.0, xtol=1e-16, rtol=1e-15)


def test_duffing_modes_at_static_load():
    net = netsim.loads(DUFFING)
    d0 = d0_duffing()
    # the spring's nodes [body, ground]: x = x(body) − 0; the force source pushes body up
    lin = linearised(net, RestPoint(law_args={"K1": d0}))
    (mode,) = modes(lin)
    want = math.sqrt((K + 3 * K3 * d0 ** 2) / M)
    assert mode.kind == "undamped"
    assert mode.natural_frequency == pytest.approx(want, rel=1e-12)
    assert lin.elements["K1"].kind == kinds.T and lin.elements["K1"].law is None
    # the original network is untouched
    assert net.elements["K1"].kind == kinds.LAW_T and net.elements["K1"].value is None


def test_duffing_at_rest_is_the_linear_spring():
    net = netsim.loads(DUFFING)
    point = rest_point(net)
    assert point.law_slopes == {"K1": K} and point.law_args == {"K1": 0.0}
    (mode,) = modes(linearised(net, point))
    assert mode.natural_frequency == pytest.approx(math.sqrt(K / M), rel=1e-12)


def test_slope_given_by_the_point_is_used_as_given():
    net = netsim.loads(DUFFING)
    lin = linearise(net, RestPoint(law_slopes={"K1": 900.0}, law_args={"K1": 0.01}))
    assert lin.net.elements["K1"].value == 900.0
    assert lin.slopes["K1"][:2] == ("dF_K1/dx", 900.0) and lin.slopes["K1"][2] == "N/m"
    assert lin.line() == "linearised at the operating point: K1 x = 0.01 m, dF_K1/dx = 900 N/m"


C2, V0, KB, MB = 30.0, 0.4, 250.0, 2.0

BELT = f"""
netsim: 1
name: belt
domain: translational
parameters: {{c2: {C2} N*s^2/m^2, v0: {V0} m/s}}
elements:
  V: {{type: velocity_source, nodes: [belt, ground], waveform: v0}}
  B1: {{type: damper, nodes: [belt, body], force: c2*v*abs(v)}}
  M: {{type: mass, nodes: [body], m: {MB} kg}}
  K: {{type: spring, nodes: [body, ground], k: {KB} N/m}}
probes: [v(body)]
"""


def test_quadratic_damper_at_belt_speed():
    net = netsim.loads(BELT)
    # the mass is held by its spring: at equilibrium v(body) = 0, so the damper's v = v0
    lin = linearised(net, RestPoint(law_args={"B1": V0}))
    b_eff = 2 * C2 * abs(V0)
    assert lin.elements["B1"].value == pytest.approx(b_eff, rel=1e-14)
    tf = transfer_function(lin, "V", "v(body)")
    ref = np.sort_complex(np.roots([MB, b_eff, KB]))
    np.testing.assert_allclose(np.sort_complex(tf.poles), ref, rtol=1e-12)
    # G = b·s/(m·s² + b·s + k): at s = j·1 rad/s
    s = 1j
    assert complex(tf(s)) == pytest.approx(b_eff * s / (MB * s * s + b_eff * s + KB), rel=1e-12)


def test_quadratic_damper_at_rest_is_open():
    """Slope 0 at v = 0: the damper carries no small signal, the mass is undamped."""
    net = netsim.loads(BELT)
    lin = linearise(net, rest_point(net), "rest")
    assert lin.slopes["B1"][1] == 0.0
    assert lin.net.elements["B1"].kind == kinds.THROUGH_SOURCE
    (mode,) = modes(lin.net)
    assert mode.kind == "undamped"
    assert mode.natural_frequency == pytest.approx(math.sqrt(KB / MB), rel=1e-12)
    assert transfer_function(lin.net, "V", "v(body)").is_zero


IS, N, VT, R, VS = 1e-14, 1.7, 25.85e-3, 1e3, 2.0

DIODE = f"""
netsim: 1
name: diode_divider
domain: electrical
elements:
  Vs: {{type: voltage_source, nodes: [in, ground], waveform: {VS} V}}
  R1: {{type: resistor, nodes: [in, a], R: {R} ohm}}
  D1: {{type: diode, nodes: [a, ground], model: shockley, is: {IS} A, n: {N}}}
probes: [v(a)]
"""


def test_shockley_small_signal_resistance_in_a_divider():
    net = netsim.loads(DIODE)
    v0 = brentq(lambda v: (VS - v) / R - IS * (math.exp(v / (N * VT)) - 1), 0.0, VS,
                xtol=1e-15, rtol=1e-15)
    i_d = IS * (math.exp(v0 / (N * VT)) - 1)
    r_d = N * VT / (i_d + IS)
    lin = linearised(net, RestPoint(law_args={"D1": v0}))
    assert lin.elements["D1"].p == pytest.approx(r_d, rel=1e-12)
    tf = transfer_function(lin, "Vs", "v(a)")
    assert tf.dc_gain == pytest.approx(r_d / (R + r_d), rel=1e-12)


def test_shockley_at_rest():
    net = netsim.loads(DIODE)
    lin = linearise(net, rest_point(net), "rest")
    g0 = IS / (N * VT)
    assert lin.slopes["D1"][0] == "dI_D1/dv"
    assert lin.slopes["D1"][1] == pytest.approx(g0, rel=1e-14)
    r0 = 1 / g0
    assert transfer_function(lin.net, "Vs", "v(a)").dc_gain == pytest.approx(r0 / (R + r0),
                                                                             rel=1e-12)


SOFT = DUFFING.replace("k*x + k3*x^3", "k*x - k3*x^3")


def test_negative_slope_is_an_unstable_mode():
    """A softening spring past its peak force has negative stiffness: legal, unstable."""
    net = netsim.loads(SOFT)
    d = 0.02                                # k − 3·k3·d² = 400 − 2400 < 0
    lin = linearised(net, RestPoint(law_args={"K1": d}))
    slope = K - 3 * K3 * d * d
    assert lin.elements["K1"].value == pytest.approx(slope, rel=1e-14)
    lam = sorted(m.pole.real for m in modes(lin))
    r = math.sqrt(-slope / M)
    assert lam == pytest.approx([-r, r], rel=1e-12)
    assert "unstable" in [m.kind for m in modes(lin)]


# the paper's 2-DOF rail model (Table II) with bump stops and gravity on both masses
RAIL = """
netsim: 1
name: rail_stops
domain: translational
parameters: {{m1: 0.794 kg, m2: 0.748 kg, b1: 57.53 N*s/m, b2: 57.53 N*s/m, k1: 400 N/m,
             k2: 400 N/m, g: 9.81 m/s^2}}
elements:
  M1: {{type: mass, nodes: [body], m: m1}}
  M2: {{type: mass, nodes: [bogie], m: m2}}
  K1: {{type: spring, nodes: [bogie, body], {k1}}}
  B1: {{type: damper, nodes: [bogie, body], b: b1}}
  K2: {{type: spring, nodes: [rail, bogie], k: k2}}
  B2: {{type: damper, nodes: [rail, bogie], b: b2}}
  S1: {{type: stop, nodes: [bogie, body], k: 5e4 N/m, b: {sb} N*s/m, lower: -0.05 m, upper: 0.05 m}}
  G1: {{type: force_source, nodes: [body, ground], waveform: m1*g}}
  G2: {{type: force_source, nodes: [bogie, ground], waveform: m2*g}}
  Y:  {{type: velocity_source, nodes: [rail, ground], waveform: 0}}
probes: [v(body)]
"""


def rail_modes_by_hand(k1=400.0, stop_k=0.0, stop_b=0.0):
    """Eigenvalues of the 2-DOF rail model with the rail held: M ẍ + B ẋ + K x = 0."""
    m1, m2, b1, b2, k2 = 0.794, 0.748, 57.53, 57.53, 400.0
    kk, bb = k1 + stop_k, b1 + stop_b
    Mm = np.diag([m1, m2])
    Bm = np.array([[bb, -bb], [-bb, bb + b2]])
    Km = np.array([[kk, -kk], [-kk, kk + k2]])
    Ai = np.block([[np.zeros((2, 2)), np.eye(2)],
                   [-np.linalg.solve(Mm, Km), -np.linalg.solve(Mm, Bm)]])
    return np.sort_complex(np.linalg.eigvals(Ai))


def poles(net):
    return np.sort_complex(np.array([p for m in modes(net) for p in
                                     ([m.pole] if m.pole.imag == 0 else [m.pole, m.pole.conjugate()])]))


def test_rail_stops_free_at_the_gravity_point_give_the_linear_modes():
    net = netsim.loads(RAIL.format(k1="force: k1*x", sb=0))
    assert net.elements["K1"].law is None          # a linear law: stamped as the spring
    # the secondary deflection under m1·g is m1·g/k1 = 19.5 mm: inside the stop's range
    lin = linearise(net, RestPoint(modes={"S1": "free"}))
    assert lin.net.elements["S1"].kind == kinds.THROUGH_SOURCE
    np.testing.assert_allclose(poles(lin.net), rail_modes_by_hand(), rtol=1e-12)


def test_rail_hardening_spring_at_the_gravity_point():
    """k1·x + k3·x³ carrying m1·g: the modes of the linear model with k1 + 3·k3·d0²."""
    k3, m1g = 3e5, 0.794 * 9.81
    net = netsim.loads(RAIL.format(k1=f"force: k1*x + {k3} N/m^3*x^3", sb=0))
    # the spring's x = x(bogie) − x(body) is positive when the body sags onto it
    d0 = d0_duffing(400.0, k3, m1g)
    lin = linearised(net, RestPoint(modes={"S1": "free"}, law_args={"K1": d0}))
    np.testing.assert_allclose(poles(lin), rail_modes_by_hand(400.0 + 3 * k3 * d0 ** 2),
                               rtol=1e-12)


def test_stop_in_contact_shows_its_k():
    net = netsim.loads(RAIL.format(k1="k: k1", sb=0))
    lin = linearise(net, RestPoint(modes={"S1": "contact"}))
    assert lin.net.elements["S1"].kind == kinds.T and lin.net.elements["S1"].value == 5e4
    np.testing.assert_allclose(poles(lin.net), rail_modes_by_hand(stop_k=5e4), rtol=1e-12)
    assert lin.line() == "linearised at the operating point: S1 contact"


def test_damped_stop_in_contact_is_a_spring_and_a_damper():
    net = netsim.loads(RAIL.format(k1="k: k1", sb=20))
    lin = linearise(net, RestPoint(modes={"S1": "contact"}))
    assert lin.split == {"S1": "S1[b]"}
    assert lin.net.elements["S1[b]"].kind == kinds.D and lin.net.elements["S1[b]"].value == 20.0
    np.testing.assert_allclose(poles(lin.net), rail_modes_by_hand(stop_k=5e4, stop_b=20.0),
                               rtol=1e-12)
    from netsim.model.analyses import resolve_probe

    with pytest.raises(InputError, match=r"S1 is linearised as a spring S1 ∥ a damper S1\[b\]"):
        lin.check_probe(resolve_probe(net, "f(S1)", net.where()))


STICK = """
netsim: 1
name: stick
domain: translational
elements:
  V: {type: velocity_source, nodes: [belt, ground], waveform: 0.1}
  F1: {type: friction, nodes: [belt, body], coulomb: 5 N, b: 3 N*s/m}
  M: {type: mass, nodes: [body], m: 1 kg}
  K: {type: spring, nodes: [body, ground], k: 100 N/m}
  B: {type: damper, nodes: [body, ground], b: 1 N*s/m}
probes: [v(body), f(F1)]
"""


@pytest.mark.parametrize("mode, poly", [("sliding", [1.0, 4.0, 100.0]), ("stuck", None)])
def test_friction_modes(mode, poly):
    net = netsim.loads(STICK)
    lin = linearise(net, RestPoint(modes={"F1": mode}))
    if poly is None:     # stuck: the body moves with the belt (an across source of 0)
        assert lin.net.elements["F1"].kind == kinds.ACROSS_SOURCE
        assert transfer_function(lin.net, "V", "v(body)").dc_gain == pytest.approx(1.0, rel=1e-12)
        assert modes(lin.net) == []      # the spring's force is a static state, not a mode
        # its f is the holding force: m·s + b + k/s per m/s of belt speed
        tf = transfer_function(lin.net, "V", "f(F1)")
        np.testing.assert_allclose(tf.num, [1.0, 1.0, 100.0], rtol=1e-12)
        np.testing.assert_allclose(tf.den, [1.0, 0.0], rtol=0, atol=0)
    else:                # sliding: its viscous b beside the damper
        np.testing.assert_allclose(poles(lin.net), np.sort_complex(np.roots(poly)), rtol=1e-12)


IDEAL = """
netsim: 1
name: ideal
domain: electrical
elements:
  Vs: {type: voltage_source, nodes: [in, ground], waveform: 1 V}
  R1: {type: resistor, nodes: [in, a], R: 1 kohm}
  D1: {type: diode, nodes: [a, ground], vf: 0.6 V, r_on: RONROFF}
  S1: {type: switch, nodes: [a, b], closed: CLOSED, r_on: 10 ohm}
  R2: {type: resistor, nodes: [b, ground], R: 90 ohm}
probes: [v(a)]
"""


@pytest.mark.parametrize("ron, roff, closed, mode, gain", [
    ("5 ohm", ", r_off: 1 Mohm", 0, "on", 5 / 1005),
    ("5 ohm", ", r_off: 1 Mohm", 0, "off", 1e6 / (1e3 + 1e6)),
    ("0 ohm", "", 0, "on", 0.0),
    ("5 ohm", "", 0, "off", 1.0),                                # r_off = ∞: open
    ("5 ohm", "", 1, "off", 100 / 1100),                         # the switch closed at t = 0
    ("5 ohm", "", "{shape: step, at: 1 ms, value: 1}", "off", 1.0),   # open at t = 0
])
def test_ideal_diode_and_switch(ron, roff, closed, mode, gain):
    net = netsim.loads(IDEAL.replace("RONROFF", ron + roff).replace("CLOSED", str(closed)))
    lin = linearise(net, RestPoint(modes={"D1": mode}))
    tf = transfer_function(lin.net, "Vs", "v(a)")
    if gain == 0.0:
        assert tf.is_zero
    else:
        assert tf.dc_gain == pytest.approx(gain, rel=1e-12)


def test_rest_modes_and_needs_linearising():
    net = netsim.loads(IDEAL.replace("RONROFF", "5 ohm").replace("CLOSED", "1"))
    assert rest_point(net).modes == {"D1": "off", "S1": "closed"}
    assert rest_point(netsim.loads(STICK)).modes == {"F1": "stuck"}
    assert rest_point(netsim.loads(RAIL.format(k1="k: k1", sb=0))).modes == {"S1": "free"}
    assert needs_linearising(netsim.loads(DUFFING))
    assert not needs_linearising(netsim.loads(RAIL.format(k1="force: k1*x", sb=0)
                                              .replace("  S1:", "  #S1:")))


def test_the_api_linearises_at_the_operating_point():
    """transfer_function, modes and frequency_response of the netlist's own network: the
    operating point's linearisation (the Duffing spring under F0), never the law's linear
    part alone. The point comes from the solver (converged to 1e-13): 1e-10."""
    from netsim.analysis.responses import frequency_response

    net = netsim.loads(DUFFING)
    slope = K + 3 * K3 * d0_duffing() ** 2
    tf = transfer_function(net, output="x(body)")
    np.testing.assert_allclose(tf.den, [1.0, 0.0, slope / M], rtol=1e-10, atol=1e-9)
    (mode,) = modes(net)
    assert mode.natural_frequency == pytest.approx(math.sqrt(slope / M), rel=1e-10)
    H, probes, src = frequency_response(net, [1.0], outputs=["x(body)"])
    w = 2 * math.pi
    assert abs(H[0, 0]) == pytest.approx(1 / abs(slope - M * w * w), rel=1e-10)
    assert src.name == "F" and probes[0].text == "x(body)"


def test_symbolic_of_the_netlists_network_uses_the_slope():
    """symbolic_transfer_function of a law network: linearised at its operating point, the
    slope a symbol dF_K1/dx whose value is the exact slope there (k + 3·k3·d0²)."""
    import sympy as sp

    from netsim.analysis.symbolic import symbolic_transfer_function

    net = netsim.loads(DUFFING)
    st = symbolic_transfer_function(net, output="x(body)")
    sym = sp.Symbol("dF_K1/dx", positive=True)
    assert sp.simplify(st.den - (sp.Symbol("m", positive=True) * st.s ** 2 + sym)) == 0
    assert st.values[sym] == pytest.approx(K + 3 * K3 * d0_duffing() ** 2, rel=1e-10)
    assert st.check(transfer_function(net, output="x(body)")) < 1e-12


RC_LAW = """
netsim: 1
name: rc_law
domain: electrical
parameters: {C0: 1 uF, c3: 2e-7 A*s/V^3, L0: 1 mH, a3: 5e3 A/Wb^3}
elements:
  Vs: {type: voltage_source, nodes: [in, ground], waveform: 2 V}
  R1: {type: resistor, nodes: [in, a], R: 1 kohm}
  C1: {type: capacitor, nodes: [a, ground], charge: C0*v + c3*v^3}
  R2: {type: resistor, nodes: [in, b], R: 10 ohm}
  L1: {type: inductor, nodes: [b, ground], current: x/L0 + a3*x^3}
probes: [v(a), v(b)]
"""


def test_charge_and_flux_laws():
    """A capacitor's charge law gives C = dQ/dv (p = C), an inductor's current law of the
    flux linkage λ gives L = 1/(di/dλ) (p = L): the poles −1/(R1·C) and −R2/L."""
    net = netsim.loads(RC_LAW)
    v0, lam0 = 0.7, 0.03                     # any point: the slopes are taken there
    lin = linearise(net, RestPoint(law_args={"C1": v0, "L1": lam0}))
    c = 1e-6 + 3 * 2e-7 * v0 ** 2
    ell = 1 / (1 / 1e-3 + 3 * 5e3 * lam0 ** 2)
    assert lin.net.elements["C1"].kind == kinds.A and lin.net.elements["L1"].kind == kinds.T
    assert lin.slopes["C1"][0] == "dQ_C1/dv" and lin.slopes["L1"][0] == "dI_L1/dx"
    got = np.sort(np.array([m.pole.real for m in modes(lin.net)]))
    np.testing.assert_allclose(got, np.sort([-1 / (1e3 * c), -10 / ell]), rtol=1e-12)


def test_charge_and_flux_laws_at_the_operating_point():
    """At DC the capacitor holds v = 2 V (no current through R1) and the inductor carries
    i0 = 2 V/10 Ω = 0.2 A, its flux λ0 from brentq on λ/L0 + a3·λ³ = i0 (solver: 1e-10)."""
    net = netsim.loads(RC_LAW)
    lam0 = brentq(lambda x: x / 1e-3 + 5e3 * x ** 3 - 0.2, 0.0, 1.0, xtol=1e-17, rtol=1e-15)
    c = 1e-6 + 3 * 2e-7 * 2.0 ** 2
    ell = 1 / (1 / 1e-3 + 3 * 5e3 * lam0 ** 2)
    got = np.sort(np.array([m.pole.real for m in modes(net)]))
    np.testing.assert_allclose(got, np.sort([-1 / (1e3 * c), -10 / ell]), rtol=1e-10)
