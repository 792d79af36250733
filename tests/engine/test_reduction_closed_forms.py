"""Networks the exact reduction to an ODE must handle, against closed forms: the two index-2
cases (an across source directly on a mass; a through source in series with a spring at a massless
node), whose algebraic rows are differentiated with the waveforms' exact derivatives, and a
capacitor between two non-ground nodes (no capacitor to ground).

References and tolerances as in test_closed_forms.py: written here from the equations, TOL = 1e-7
of each reference's peak for netlists at rtol 1e-9; section numbers refer to the spec.
"""
from __future__ import annotations

import numpy as np

from conftest import check_probe, simulate


VEL_ON_MASS = """
netsim: 1
name: vel_on_mass
domain: translational
parameters:
  V0: 0.3 m/s
  W: 15 rad/s
elements:
  S: {type: velocity_source, nodes: [m, ground],
      waveform: {shape: sine, amplitude: V0, frequency: W, phase: 90 deg}}
  M: {type: mass, nodes: [m], m: 2 kg}
  K: {type: spring, nodes: [m, ground], k: 300 N/m}
analyses:
  transient: {stop: 2 s, step: 1 ms, rtol: 1e-9}
probes: [v(m), a(m), x(m), f(S), f(M), f(K)]
"""


def test_velocity_source_directly_on_mass_index2():
    """Index-2 case: a velocity source directly across a mass (and a spring). The source wins at
    t = 0 (spec §5, v(m)(0) = V0 although the mass 'starts at rest'; no impulse). Reference:
    v = V0 cos Ωt (Ω = 15 rad/s given as rad/s), a = −V0 Ω sin Ωt (the waveform's exact derivative),
    x = (V0/Ω) sin Ωt, f(M) = m·a, f(K) = k·x and, by KCL at m, f(S) = −(f(M) + f(K)).
    Tolerance 1e-7 of peak."""
    res = simulate(VEL_ON_MASS)
    V0, W, m, k = 0.3, 15.0, 2.0, 300.0
    t = res.t
    v, a, x = V0 * np.cos(W * t), -V0 * W * np.sin(W * t), V0 / W * np.sin(W * t)
    check_probe(res, "v(m)", v)
    check_probe(res, "a(m)", a)
    check_probe(res, "x(m)", x)
    check_probe(res, "f(M)", m * a)
    check_probe(res, "f(K)", k * x)
    check_probe(res, "f(S)", -(m * a + k * x))


FORCE_SERIES_SPRING = """
netsim: 1
name: force_series_spring
domain: translational
parameters:
  F0: 4 N
  W: 12 rad/s
elements:
  F: {type: force_source, nodes: [ground, j], waveform: {shape: sine, amplitude: F0, frequency: W}}
  K: {type: spring, nodes: [j, body], k: 800 N/m}
  M: {type: mass, nodes: [body], m: 1.5 kg}
  B: {type: damper, nodes: [body, ground], b: 6 N*s/m}
analyses:
  transient: {stop: 2 s, step: 1 ms, rtol: 1e-9}
probes: [f(K), v(body), x(body), v(j), x(j), a(body), "x(j,body)"]
"""


def test_force_source_in_series_with_spring_index2():
    """Dual index-2 case: a force source in series with a spring at a massless node j. The spring's
    force is forced: f(K) = F = F0 sin Ωt; the body obeys m v' + b v = F from rest, so
    v = F0/(b² + m²Ω²)·(b sin Ωt − mΩ cos Ωt + mΩ e^{−bt/m}), x its exact integral, and the massless
    node moves with v(j) = v(body) + Ḟ/k, x(j) = x(body) + F/k (the spring's stretch F/k).
    Tolerance 1e-7 of peak."""
    res = simulate(FORCE_SERIES_SPRING)
    F0, W, k, m, b = 4.0, 12.0, 800.0, 1.5, 6.0
    t = res.t
    D = b * b + (m * W) ** 2
    F = F0 * np.sin(W * t)
    dF = F0 * W * np.cos(W * t)
    v = F0 / D * (b * np.sin(W * t) - m * W * np.cos(W * t) + m * W * np.exp(-b * t / m))
    x = F0 / D * (b * (1 - np.cos(W * t)) / W - m * np.sin(W * t) + m * m * W / b * (1 - np.exp(-b * t / m)))
    a = (F - b * v) / m
    check_probe(res, "f(K)", F)
    check_probe(res, "v(body)", v)
    check_probe(res, "x(body)", x)
    check_probe(res, "a(body)", a)
    check_probe(res, "v(j)", v + dF / k)
    check_probe(res, "x(j)", x + F / k)
    check_probe(res, "x(j,body)", F / k)


FLOATING_C = """
netsim: 1
name: floating_c
domain: electrical
elements:
  V1: {type: voltage_source, nodes: [in, 0], waveform: {shape: step, value: 2 V, at: 0.5 ms}}
  R1: {type: resistor, nodes: [in, a], R: 330 ohm}
  C1: {type: capacitor, nodes: [a, b], C: 470 nF}
  R2: {type: resistor, nodes: [b, gnd], R: 1.2 kohm}
analyses:
  transient: {stop: 5 ms, step: 5 us, rtol: 1e-9}
probes: [v(a), v(b), "v(a,b)", i(C1), i(R2), x(b)]
"""


def test_capacitor_between_two_non_ground_nodes():
    """Electrical RC with the capacitor between two non-ground nodes (no capacitor to ground):
    V step at t0 through R1, C, R2 in series. Reference: i = V/(R1+R2)·e^{−(t−t0)/τ}, τ = (R1+R2)C;
    v(a) = V − R1 i, v(b) = R2 i, v(a,b) = V(1 − e^{−(t−t0)/τ}), x(b) = ∫v(b) = R2 C V(1 − e^{..}).
    Tolerance 1e-7 of peak."""
    res = simulate(FLOATING_C)
    V, R1, C, R2, t0 = 2.0, 330.0, 470e-9, 1200.0, 0.5e-3
    tau = (R1 + R2) * C
    t = res.t
    on = t >= t0
    e = np.where(on, np.exp(-(t - t0) / tau), 0.0)
    i = V / (R1 + R2) * e
    check_probe(res, "i(C1)", i)
    check_probe(res, "i(R2)", i)
    check_probe(res, "v(a)", np.where(on, V, 0.0) - R1 * i)
    check_probe(res, "v(b)", R2 * i)
    check_probe(res, "v(a,b)", np.where(on, V * (1 - e), 0.0))
    check_probe(res, "x(b)", np.where(on, R2 * C * V * (1 - e), 0.0))
    assert res.unit("x(b)") == "V*s"
