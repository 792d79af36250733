"""The spec's sign conventions (§2, §5) and probe definitions (§3) on small networks: which way
a through source pushes, f(Y) = −f(K) for a velocity source on a spring, a spring's preload from
initial displacements, f(K) = f0 + k·stretch under drive, a = dv/dt and x = x0 + ∫v dt.

References and tolerances as in test_closed_forms.py: written here from the equations, TOL = 1e-7
of each reference's peak for netlists at rtol 1e-9; section numbers refer to the spec.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import EXAMPLES, NETLISTS, TOL, check_probe, damped_free, rel_err, simulate


def test_spring_force_equals_stiffness_times_stretch_under_drive():
    """Spec §5: f(K) = f0 + k(x(p) − x(n)) at every instant, f0 = 0 for unset initial displacements.
    Checked on sdof_base.yaml (K: [base, mass], k = 400 N/m, driven by a displacement source whose
    velocity Yω is non-zero at t = 0) and on rail2dof_mech.yaml's K2. Reference: the identity itself
    on the simulated x probes. Tolerance 1e-7 of the force's peak."""
    res = simulate(EXAMPLES / "sdof_base.yaml")
    assert rel_err(res["f(K)"], 400.0 * (res["x(base)"] - res["x(mass)"])) < TOL
    rail = simulate(NETLISTS / "rail2dof_mech.yaml")
    assert rel_err(rail["f(K2)"], 400.0 * (rail["x(rail)"] - rail["x(bogie)"])) < TOL
    assert rel_err(rail["f(Y)"], -(rail["f(K2)"] + 57.53 * (rail["v(rail)"] - rail["v(bogie)"]))) < TOL


FORCE_ON_MASS = """
netsim: 1
name: force_on_mass
domain: translational
elements:
  M: {type: mass, nodes: [m], m: 2 kg}
  F: {type: force_source, nodes: [{p}, {n}], waveform: {shape: step, value: 3 N, at: 0.1 s}}
analyses:
  transient: {stop: 1 s, step: 10 ms, rtol: 1e-9}
probes: [v(m), x(m), a(m), f(F), f(M)]
"""


@pytest.mark.parametrize("p,n,sign", [("ground", "m", +1), ("m", "ground", -1)])
def test_force_source_pushes_into_n(p, n, sign):
    """Spec §2/§5: a through source drives its through variable from p to n through itself, so it
    pushes into n; its probe equals its waveform whatever its orientation. Reference: a free mass,
    a = ±F/m after the step at 0.1 s, v = a·(t − 0.1), x = a(t − 0.1)²/2, f(M) = m·a. Tolerance 1e-7."""
    res = simulate(FORCE_ON_MASS.replace("{p}", p).replace("{n}", n))
    t = res.t
    on = t >= 0.1
    acc = sign * 3.0 / 2.0
    check_probe(res, "f(F)", np.where(on, 3.0, 0.0))
    check_probe(res, "a(m)", np.where(on, acc, 0.0))
    check_probe(res, "v(m)", np.where(on, acc * (t - 0.1), 0.0))
    check_probe(res, "x(m)", np.where(on, acc * (t - 0.1) ** 2 / 2, 0.0))
    check_probe(res, "f(M)", np.where(on, 2.0 * acc, 0.0))


VEL_SPRING = """
netsim: 1
name: vel_spring
domain: translational
elements:
  Y: {type: velocity_source, nodes: [rail, ground],
      waveform: {shape: sine, amplitude: 0.2 m/s, frequency: 2 Hz}}
  K: {type: spring, nodes: [rail, bogie], k: 500 N/m}
  M: {type: mass, nodes: [bogie], m: 0.5 kg}
analyses:
  transient: {stop: 2 s, step: 1 ms, rtol: 1e-9}
probes: [f(Y), f(K), x(rail), x(bogie), v(rail), f(M)]
"""


def test_velocity_source_through_is_minus_spring_force():
    """Spec §5: for Y: velocity_source [rail, ground] pushing on K: spring [rail, bogie], f(Y) = −f(K),
    and f(K) = k(x(rail) − x(bogie)) = f(M) (the spring's force goes into the mass). Reference for the
    motion: m x'' = k(xr − x), xr = (V/Ω)(1 − cos Ωt), closed form of the undamped oscillator from rest.
    Tolerance 1e-7 of peak."""
    res = simulate(VEL_SPRING)
    V, W, k, m = 0.2, 2 * math.pi * 2, 500.0, 0.5
    wn = math.sqrt(k / m)
    t = res.t
    xr = V / W * (1 - np.cos(W * t))
    # x'' + wn² x = wn² (V/W)(1 − cos Wt), x(0) = x'(0) = 0
    c = wn ** 2 / (wn ** 2 - W ** 2)
    x = V / W * ((1 - np.cos(wn * t)) - c * (np.cos(W * t) - np.cos(wn * t)))
    fk = k * (xr - x)
    check_probe(res, "v(rail)", V * np.sin(W * t))
    check_probe(res, "x(rail)", xr)
    check_probe(res, "x(bogie)", x)
    check_probe(res, "f(K)", fk)
    check_probe(res, "f(Y)", -fk)
    check_probe(res, "f(M)", fk)
    assert np.abs(res["f(Y)"] + res["f(K)"]).max() < 1e-12 * np.abs(fk).max()


PRELOAD = """
netsim: 1
name: preload
domain: translational
elements:
  M: {type: mass, nodes: [a], m: 0.25 kg}
  K: {type: spring, nodes: [a, b], k: 100 N/m}
  M2: {type: mass, nodes: [b], m: 0.75 kg}
analyses:
  transient:
    stop: 1 s
    step: 1 ms
    rtol: 1e-9
    initial: {x(a): 12 mm, x(b): -4 mm}
probes: [x(a), x(b), f(K), "x(a,b)", v(a), v(b)]
"""


def test_spring_preload_from_initial_displacements():
    """Spec §5: spring f = f0 + k(x(p) − x(n)), with f0 = k(x0(p) − x0(n)) when the end nodes have
    initial displacements; x probes start at x0. Two free masses (0.25 kg at a, 0.75 kg at b) on a
    spring k = 100 N/m with x0(a) = 12 mm, x0(b) = −4 mm. Reference: the centre of mass stays at
    (0.25·12 − 0.75·4)/1 mm = 0, the stretch s = x(a) − x(b) = 16 mm·cos(ωt), ω = √(k/μ), μ the reduced
    mass; f(K) = k·s, x(a) = xc + (μ/ma)s, x(b) = xc − (μ/mb)s. Tolerance 1e-7 of peak."""
    res = simulate(PRELOAD)
    ma, mb, k = 0.25, 0.75, 100.0
    mu = ma * mb / (ma + mb)
    w = math.sqrt(k / mu)
    t = res.t
    s = 0.016 * np.cos(w * t)
    assert res["f(K)"][0] == pytest.approx(k * 0.016, rel=1e-12)
    assert res["x(a)"][0] == pytest.approx(0.012, rel=1e-12)
    assert res["x(b)"][0] == pytest.approx(-0.004, rel=1e-12)
    check_probe(res, "f(K)", k * s)
    check_probe(res, "x(a,b)", s)
    check_probe(res, "x(a)", mu / ma * s)
    check_probe(res, "x(b)", -mu / mb * s)
    check_probe(res, "v(a)", -mu / ma * 0.016 * w * np.sin(w * t))
    check_probe(res, "v(b)", mu / mb * 0.016 * w * np.sin(w * t))


def test_acceleration_is_derivative_and_displacement_is_integral():
    """Spec §3 probes: a(node) = dv/dt and x(node) = x0 + ∫v dt, checked on sdof_free.yaml
    independently of any closed form: a against the derivative of a quintic spline of v sampled at
    1 ms (tolerance 1e-6 of peak), x against the cumulative Simpson integral of v (tolerance 1e-7 of
    peak; both discretisation errors are far below that)."""
    from scipy.integrate import cumulative_simpson
    from scipy.interpolate import make_interp_spline

    res = simulate(EXAMPLES / "sdof_free.yaml")
    t, v = res.t, res["v(mass)"]
    dv = make_interp_spline(t, v, k=5).derivative()(t)
    inner = slice(5, -5)
    assert rel_err(res["a(mass)"][inner], dv[inner]) < 1e-6
    xi = cumulative_simpson(v, x=t, initial=0.0)
    assert rel_err(res["x(mass)"], xi) < 1e-7


def test_displacement_initial_offset_adds_to_integral():
    """Spec §3: x(node) = x0 + ∫v dt. The sdof_free example with initial x(mass) = 5 mm as well as
    v(mass) = 0.1 m/s: reference the damped closed form with x(0) = 5 mm, x'(0) = 0.1 m/s, and
    f(K) = k·x (the spring starts pre-loaded by k·x0). Tolerance 1e-7 of peak."""
    text = (EXAMPLES / "sdof_free.yaml").read_text().replace("initial: {v(mass): v0}",
                                                              "initial: {v(mass): v0, x(mass): 5 mm}")
    assert "x(mass): 5 mm" in text
    res = simulate(text)
    x, v, a = damped_free(res.t, 1.0, 400.0, 2.0, 0.005, 0.1)
    check_probe(res, "x(mass)", x)
    check_probe(res, "v(mass)", v)
    check_probe(res, "a(mass)", a)
    check_probe(res, "f(K)", 400.0 * x)
