"""The operating point (B3) against closed forms and independent root finds (scipy brentq).

Each test writes its reference separately from the engine: sags m·g/k summed down a chain,
load sharing by stiffness, a hardening spring's deflection and a Shockley diode's voltage by
brentq, a stop's contact balance, a DC divider with the inductor shorted and the capacitor
open. Tolerances: 1e-12 relative for linear statics (one least-squares solve and one
refinement), 1e-10 for the laws (Newton converged to 1e-13 of the row scale).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from netsim.analysis.operating_point import operating_point
from netsim.errors import SimulationError
from netsim.model.netlist import loads

G = 9.81
RAIL = Path(__file__).resolve().parents[2] / "netlists" / "rail2dof_mech.yaml"


def net_of(elements: str, params: str = "{}", domain: str = "translational", extra: str = ""):
    text = (f"netsim: 1\nname: op\ndomain: {domain}\nparameters: {params}\nelements:\n"
            f"{elements}\nanalyses:\n  operating_point: {{}}\n{extra}")
    return loads(text)


def test_chain_of_masses_sags_summed_down_the_springs():
    ms, ks = (2.0, 3.0, 0.5), (1000.0, 500.0, 250.0)
    lines, prev = [], "ground"
    for i, (m, k) in enumerate(zip(ms, ks), 1):
        lines += [f"  M{i}: {{type: mass, nodes: [n{i}], m: {m} kg}}",
                  f"  K{i}: {{type: spring, nodes: [n{i}, {prev}], k: {k} N/m}}",
                  f"  F{i}: {{type: force_source, nodes: [ground, n{i}],"
                  f" waveform: {{shape: constant, value: {-m * G} N}}}}"]
        prev = f"n{i}"
    op = operating_point(net_of("\n".join(lines)))
    sag = 0.0
    for i in range(3):
        below = sum(ms[i:]) * G                  # the weight spring i carries
        sag -= below / ks[i]
        assert op.integral[f"x(n{i + 1})"] == pytest.approx(sag, rel=1e-12, abs=0)
        assert op.through[f"f(K{i + 1})"] == pytest.approx(-below, rel=1e-12)
        assert op.across[f"v(n{i + 1})"] == 0.0


def _rail_with(extra_elements: str, source: str | None = None) -> str:
    text = RAIL.read_text()
    text = text.replace("elements:\n", "elements:\n" + extra_elements, 1)
    if source is not None:
        start = text.index("  Y:  {type: displacement_source")
        end = text.index("analyses:")
        text = text[:start] + source + text[end:]
    return text


GRAVITY = ("  W1: {type: force_source, nodes: [ground, body], waveform: {shape: constant, value: -m1*9.81 m/s^2}}\n"
           "  W2: {type: force_source, nodes: [ground, bogie], waveform: {shape: constant, value: -m2*9.81 m/s^2}}\n")


def test_rail_model_under_gravity_body_and_bogie_sags():
    net = loads(_rail_with(GRAVITY).replace("analyses:\n", "analyses:\n  operating_point: {}\n"))
    op = operating_point(net)
    m1, m2, k = 0.794, 0.748, 400.0
    rail = 0.0       # the crank-slider held at its t = 0 place: its node's rest (x = x0 + ∫v)
    bogie = rail - (m1 + m2) * G / k
    body = bogie - m1 * G / k
    assert op.integral["x(rail)"] == pytest.approx(rail, rel=1e-12)
    assert op.integral["x(bogie)"] == pytest.approx(bogie, rel=1e-12)
    assert op.integral["x(body)"] == pytest.approx(body, rel=1e-12)
    assert op.through["f(K2)"] == pytest.approx((m1 + m2) * G, rel=1e-12)   # rail -> bogie
    assert op.through["f(B1)"] == 0.0 and op.through["f(M1)"] == 0.0


def test_parallel_springs_share_the_load_by_stiffness():
    op = operating_point(net_of(
        "  K1: {type: spring, nodes: [a, ground], k: 300 N/m}\n"
        "  K2: {type: spring, nodes: [a, ground], k: 700 N/m}\n"
        "  K3: {type: spring, nodes: [a, b], k: 50 N/m}\n"
        "  K4: {type: spring, nodes: [b, ground], k: 150 N/m}\n"
        "  F: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: 20 N}}"))
    # node a: 300 + 700 to ground, in parallel with 50 and 150 in series (37.5 N/m)
    k_a = 1000.0 + 1.0 / (1 / 50 + 1 / 150)
    xa = 20.0 / k_a
    xb = xa * 50 / (50 + 150)
    assert op.integral["x(a)"] == pytest.approx(xa, rel=1e-12)
    assert op.integral["x(b)"] == pytest.approx(xb, rel=1e-12)
    assert op.through["f(K1)"] == pytest.approx(300 * xa, rel=1e-12)
    assert op.through["f(K2)"] == pytest.approx(700 * xa, rel=1e-12)
    assert op.through["f(K3)"] == pytest.approx(50 * (xa - xb), rel=1e-12)


def test_hardening_spring_law_deflection_solves_g_of_d_equal_load():
    k1, k3, F = 400.0, 2e6, 30.0
    op = operating_point(net_of(
        "  M: {type: mass, nodes: [a], m: 1 kg}\n"
        "  K: {type: spring, nodes: [a, ground], force: k1*x + k3*x^3}\n"
        "  B: {type: damper, nodes: [a, ground], b: 5 N*s/m}\n"
        "  F: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: 30 N}}",
        "{k1: 400 N/m, k3: 2e6 N/m^3}"))
    d = brentq(lambda x: k1 * x + k3 * x ** 3 - F, 0.0, 1.0, xtol=1e-15, rtol=1e-15)
    assert op.integral["x(a)"] == pytest.approx(d, rel=1e-10)
    assert op.through["f(K)"] == pytest.approx(F, rel=1e-12)
    assert op.law_args["K"] == pytest.approx(d, rel=1e-10)
    assert op.law_slopes["K"] == pytest.approx(k1 + 3 * k3 * d * d, rel=1e-10)


def test_shockley_diode_and_resistor_against_brentq():
    V, R, Is, vt = 1.0, 1000.0, 1e-14, 0.02585
    op = operating_point(net_of(
        "  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: constant, value: 1 V}}\n"
        "  R1: {type: resistor, nodes: [in, a], R: 1 kohm}\n"
        "  D1: {type: diode, nodes: [a, ground], model: shockley, is: 1e-14 A}",
        domain="electrical"))
    vd = brentq(lambda v: (V - v) / R - Is * math.expm1(v / vt), 0.0, V, xtol=1e-15, rtol=1e-15)
    assert op.across["v(a)"] == pytest.approx(vd, rel=1e-10)
    assert op.through["i(D1)"] == pytest.approx((V - vd) / R, rel=1e-9)
    assert op.law_slopes["D1"] == pytest.approx(Is / vt * math.exp(vd / vt), rel=1e-9)


def test_stop_pushed_into_contact_by_the_load():
    m, k, ks, gap = 2.0, 1000.0, 1e5, 0.01          # m·g/k = 19.6 mm sag: past the 10 mm gap
    op = operating_point(net_of(
        "  M: {type: mass, nodes: [a], m: 2 kg}\n"
        "  K: {type: spring, nodes: [a, ground], k: 1000 N/m}\n"
        "  S: {type: stop, nodes: [a, ground], k: 1e5 N/m, lower: -10 mm}\n"
        "  W: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: -19.62 N}}"))
    d = (-m * G - ks * gap) / (k + ks)            # −m·g = k·d + ks·(d + gap)
    assert op.modes == {"S": "contact"}
    assert op.integral["x(a)"] == pytest.approx(d, rel=1e-12)
    assert op.through["f(S)"] == pytest.approx(ks * (d + gap), rel=1e-10)


def test_stop_the_load_does_not_reach_stays_free():
    op = operating_point(net_of(
        "  K: {type: spring, nodes: [a, ground], k: 1000 N/m}\n"
        "  S: {type: stop, nodes: [a, ground], k: 1e5 N/m, lower: -10 mm}\n"
        "  W: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: -5 N}}"))
    assert op.modes == {"S": "free"}
    assert op.integral["x(a)"] == pytest.approx(-5e-3, rel=1e-12)
    assert op.through["f(S)"] == 0.0


def test_free_mass_under_a_net_force_has_no_equilibrium():
    net = net_of("  M1: {type: mass, nodes: [a], m: 2 kg}\n"
                 "  F: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: -19.62 N}}")
    with pytest.raises(SimulationError, match=r"no unique equilibrium: M1 is free under a net"
                                              r" force of -19\.62 N"):
        operating_point(net)
    net = net_of("  M1: {type: mass, nodes: [a], m: 2 kg}\n"
                 "  B1: {type: damper, nodes: [a, b], b: 1 N*s/m}\n"
                 "  M2: {type: mass, nodes: [b], m: 1 kg}\n"
                 "  F: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: 5 N}}\n"
                 "  F2: {type: force_source, nodes: [ground, b], waveform: {shape: constant, value: 2 N}}")
    with pytest.raises(SimulationError, match=r"M1, M2 are free under a net force of 7 N"):
        operating_point(net)


def test_free_body_under_zero_net_force_stays_at_its_rest_place():
    op = operating_point(net_of(
        "  M1: {type: mass, nodes: [a], m: 2 kg}\n"
        "  M2: {type: mass, nodes: [b], m: 2 kg}\n"
        "  K: {type: spring, nodes: [a, b], k: 100 N/m}\n"
        "  F1: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: 3 N}}\n"
        "  F2: {type: force_source, nodes: [ground, b], waveform: {shape: constant, value: -3 N}}"))
    assert op.through["f(K)"] == pytest.approx(3.0, rel=1e-12)      # k·(x(a) − x(b)), a pushed up
    assert op.integral["x(a)"] - op.integral["x(b)"] == pytest.approx(0.03, rel=1e-12)
    assert op.integral["x(a)"] + op.integral["x(b)"] == pytest.approx(0.0, abs=1e-15)
    assert set(op.free) == {"v(a)", "v(b)", "x(a)", "x(b)"}


def test_dc_divider_with_inductor_shorted_and_capacitor_open():
    op = operating_point(net_of(
        "  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: constant, value: 10 V}}\n"
        "  R1: {type: resistor, nodes: [in, a], R: 1 kohm}\n"
        "  R2: {type: resistor, nodes: [a, ground], R: 1 kohm}\n"
        "  L1: {type: inductor, nodes: [a, b], L: 10 mH}\n"
        "  R3: {type: resistor, nodes: [b, ground], R: 1 kohm}\n"
        "  C1: {type: capacitor, nodes: [a, ground], C: 1 uF}", domain="electrical"))
    va = 10.0 * 500.0 / 1500.0                     # R2 || R3 under R1, L1 a short
    assert op.across["v(a)"] == pytest.approx(va, rel=1e-12)
    assert op.across["v(b)"] == pytest.approx(va, rel=1e-12)
    assert op.through["i(L1)"] == pytest.approx(va / 1000.0, rel=1e-12)
    assert op.through["i(C1)"] == 0.0
    assert op.through["i(V1)"] == pytest.approx(-(10.0 - va) / 1000.0, rel=1e-12)
    assert op.integral == {}                       # every node at a DC voltage: no static flux


def test_parallel_inductors_split_by_flux_linkage():
    op = operating_point(net_of(
        "  I1: {type: current_source, nodes: [ground, a], waveform: {shape: constant, value: 3 A}}\n"
        "  L1: {type: inductor, nodes: [a, ground], L: 1 mH}\n"
        "  L2: {type: inductor, nodes: [a, ground], L: 2 mH}", domain="electrical"))
    assert op.through["i(L1)"] == pytest.approx(2.0, rel=1e-12)
    assert op.through["i(L2)"] == pytest.approx(1.0, rel=1e-12)
    assert op.integral["x(a)"] == pytest.approx(2e-3, rel=1e-12)


def test_velocity_source_across_a_spring_has_no_equilibrium():
    net = net_of("  V: {type: velocity_source, nodes: [a, ground], waveform: {shape: constant, value: 1 m/s}}\n"
                 "  K: {type: spring, nodes: [a, ground], k: 100 N/m}")
    with pytest.raises(SimulationError, match="constant nonzero across difference"):
        operating_point(net)


def test_equilibrium_start_stays_put_and_takes_values_on_top():
    from netsim.engine.transient import simulate_transient

    held = "  Y:  {type: displacement_source, nodes: [rail, ground], waveform: {shape: constant, value: 0.01 m}}\n"
    text = _rail_with(GRAVITY, held).replace(
        "transient: {stop: 6 s, step: 1 ms, rtol: 1e-9}",
        "transient: {stop: 2 s, step: 1 ms, rtol: 1e-9, initial: equilibrium}")
    net = loads(text)
    res = simulate_transient(net, net.analyses["transient"])
    m1, m2, k = 0.794, 0.748, 400.0
    body = -(m1 + m2) * G / k - m1 * G / k     # (the source's constant 0.01 m is its rest)
    col = res.probes.index("x(body)")
    assert np.max(np.abs(res.values[col] - body)) <= 1e-12 * abs(body)
    assert np.max(np.abs(res.values[res.probes.index("v(body)")])) <= 1e-12

    net = loads(text.replace("initial: equilibrium}", "initial: {equilibrium: true, v(body): 0.1 m/s}}"))
    res = simulate_transient(net, net.analyses["transient"])
    assert res.values[res.probes.index("v(body)"), 0] == pytest.approx(0.1, rel=1e-12)
    assert res.values[col, 0] == pytest.approx(body, rel=1e-12)
    assert abs(res.values[col, -1] - body) < 1e-3  # it swings about the sag and settles


def test_equilibrium_start_of_a_switched_network_stays_in_contact():
    from netsim.engine.transient import simulate_transient

    net = net_of("  M: {type: mass, nodes: [a], m: 2 kg}\n"
                 "  K: {type: spring, nodes: [a, ground], k: 1000 N/m}\n"
                 "  B: {type: damper, nodes: [a, ground], b: 5 N*s/m}\n"
                 "  S: {type: stop, nodes: [a, ground], k: 1e5 N/m, lower: -10 mm}\n"
                 "  W: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: -19.62 N}}",
                 extra="  transient: {stop: 1 s, step: 1 ms, initial: equilibrium}\nprobes: [x(a), f(S)]\n")
    res = simulate_transient(net, net.analyses["transient"])
    d = (-19.62 - 1e5 * 0.01) / (1000 + 1e5)       # the contact balance of the stop test
    assert res.initial_modes == {"S": "contact"} and res.events == []
    assert res.values[0, 0] == pytest.approx(d, rel=1e-14)         # the start: exact
    # then the exact per-mode integration's rounding only (the stiff stop: 1.6e-12 in 1 s)
    assert np.max(np.abs(res.values[0] - d)) <= 1e-11 * abs(d)
    assert np.max(np.abs(res.values[1] - 1e5 * (d + 0.01))) <= 1e-10 * 1e5 * abs(d + 0.01)


def test_friction_that_cannot_hold_the_load_slides_forever():
    net = net_of("  M: {type: mass, nodes: [a], m: 1 kg}\n"
                 "  Fr: {type: friction, nodes: [a, ground], coulomb: 2 N}\n"
                 "  W: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: 5 N}}")
    with pytest.raises(SimulationError, match="Fr would slide forever"):
        operating_point(net)
    net = net_of("  M: {type: mass, nodes: [a], m: 1 kg}\n"
                 "  Fr: {type: friction, nodes: [a, ground], coulomb: 2 N, static: 6 N}\n"
                 "  W: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: 5 N}}")
    op = operating_point(net)
    assert op.modes == {"Fr": "stuck"} and op.through["f(Fr)"] == pytest.approx(5.0, rel=1e-12)


def test_rotational_keys_are_the_domain_symbols():
    op = operating_point(net_of(
        "  J: {type: inertia, nodes: [s], J: 0.1 kg*m^2}\n"
        "  K: {type: torsion_spring, nodes: [s, ground], k: 50 N*m/rad}\n"
        "  T: {type: torque_source, nodes: [ground, s], waveform: {shape: constant, value: 2 N*m}}",
        domain="rotational"))
    assert op.across == {"w(s)": 0.0}
    assert op.integral["phi(s)"] == pytest.approx(2.0 / 50.0, rel=1e-12)
    assert op.through["tau(K)"] == pytest.approx(2.0, rel=1e-12)
    assert op.units["phi(s)"] == "rad" and op.units["tau(K)"] == "N*m"


@pytest.mark.parametrize("volts, mode", [(5.0, "on"), (-5.0, "off")])
def test_ideal_diode_conducts_or_blocks(volts, mode):
    op = operating_point(net_of(
        f"  V1: {{type: voltage_source, nodes: [in, ground], waveform: {{shape: constant, value: {volts} V}}}}\n"
        "  D1: {type: diode, nodes: [in, a], vf: 0.7 V}\n"
        "  R1: {type: resistor, nodes: [a, ground], R: 1 kohm}", domain="electrical"))
    i = max(volts - 0.7, 0.0) / 1000.0            # on: v(a) = V − vf; off: no current
    assert op.modes == {"D1": mode}
    assert op.through["i(D1)"] == pytest.approx(i, rel=1e-12, abs=0)
    assert op.across["v(a)"] == pytest.approx(1000.0 * i, rel=1e-12, abs=0)


def test_switch_by_its_waveform_at_zero():
    op = operating_point(net_of(
        "  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: constant, value: 5 V}}\n"
        "  SW: {type: switch, nodes: [in, a], closed: {shape: step, at: 1 s, value: 1}}\n"
        "  R1: {type: resistor, nodes: [a, ground], R: 1 kohm}", domain="electrical"))
    assert op.modes == {"SW": "open"} and op.through["i(SW)"] == 0.0


def test_hardening_law_against_a_stop_against_brentq():
    op = operating_point(net_of(
        "  M: {type: mass, nodes: [a], m: 2 kg}\n"
        "  K: {type: spring, nodes: [a, ground], force: k1*x + k3*x^3}\n"
        "  S: {type: stop, nodes: [a, ground], k: 1e5 N/m, lower: -5 mm}\n"
        "  W: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: -19.62 N}}",
        "{k1: 400 N/m, k3: 2e6 N/m^3}"))
    d = brentq(lambda x: 400 * x + 2e6 * x ** 3 + 1e5 * (x + 5e-3) + 19.62, -1.0, -5e-3,
               xtol=1e-16, rtol=1e-15)
    assert op.modes == {"S": "contact"}
    assert op.integral["x(a)"] == pytest.approx(d, rel=1e-10)
    assert op.law_slopes["K"] == pytest.approx(400 + 6e6 * d * d, rel=1e-9)


def test_mass_on_a_moving_belt_held_by_a_spring_slides_steadily():
    op = operating_point(net_of(
        "  Vb: {type: velocity_source, nodes: [belt, ground], waveform: {shape: constant, value: 0.5 m/s}}\n"
        "  M: {type: mass, nodes: [a], m: 1 kg}\n"
        "  Fr: {type: friction, nodes: [a, belt], coulomb: 2 N, b: 4 N*s/m}\n"
        "  K: {type: spring, nodes: [a, ground], k: 100 N/m}"))
    # v_rel = v(a) − v(belt) = −0.5 m/s: f = −F_c + b·v_rel = −4 N; the spring holds it
    assert op.modes == {"Fr": "sliding"}
    assert op.through["f(Fr)"] == pytest.approx(-4.0, rel=1e-12)
    assert op.integral["x(a)"] == pytest.approx(0.04, rel=1e-12)
    assert op.across["v(belt)"] == 0.5 and "x(belt)" not in op.integral


def test_a_law_that_cannot_carry_the_load_is_named():
    net = net_of("  M: {type: mass, nodes: [a], m: 1 kg}\n"
                 "  K: {type: spring, nodes: [a, ground], force: f0*tanh(x/x0)}\n"
                 "  W: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: 5 N}}",
                 "{f0: 1 N, x0: 1 mm}")                 # the spring gives at most 1 N
    with pytest.raises(SimulationError, match=r"Newton did not converge .* the laws of K kept it"):
        operating_point(net)
    op = operating_point(net_of(
        "  M: {type: mass, nodes: [a], m: 1 kg}\n"
        "  K: {type: spring, nodes: [a, ground], force: f0*tanh(x/x0)}\n"
        "  W: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: 0.999 N}}",
        "{f0: 1 N, x0: 1 mm}"))                         # near saturation: source stepping's case
    assert op.integral["x(a)"] == pytest.approx(1e-3 * math.atanh(0.999), rel=1e-10)


def test_free_body_beside_a_law_is_said_as_such():
    net = net_of("  M1: {type: mass, nodes: [a], m: 1 kg}\n"
                 "  F: {type: force_source, nodes: [ground, a], waveform: {shape: constant, value: 5 N}}\n"
                 "  K: {type: spring, nodes: [b, ground], force: k1*x + k3*x^3}\n"
                 "  G: {type: force_source, nodes: [ground, b], waveform: {shape: constant, value: 1 N}}",
                 "{k1: 400 N/m, k3: 2e6 N/m^3}")
    with pytest.raises(SimulationError, match=r"M1 is free under a net force of 5 N"):
        operating_point(net)
