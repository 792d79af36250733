"""netsim against closed-form solutions: the teaching examples and the sign conventions of the spec.

Every test names its reference (a textbook closed form) and its tolerance in its docstring. The
netlists ask for ``rtol: 1e-9``; the spec promises each probe's error of the order of rtol × the
probe's peak, so the assertions allow TOL = 1e-7 of the reference's peak magnitude (100× margin).
The spec is /work/shared/spec/netlist-format.md; section numbers below refer to it.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import netsim

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "netlists" / "examples"
TOL = 1e-7          # relative to the peak of the reference


def run(text_or_path, **kw):
    """Load (a path or YAML text) and run the transient analysis."""
    if isinstance(text_or_path, Path):
        net = netsim.load(str(text_or_path), **kw)
    else:
        net = netsim.loads(text_or_path, file="inline.yaml", **kw)
    return netsim.simulate(net)


def rel_err(got, ref):
    """max |got − ref| / max |ref| (the spec's accuracy measure)."""
    got, ref = np.asarray(got, float), np.asarray(ref, float)
    assert got.shape == ref.shape
    peak = np.abs(ref).max()
    assert peak > 0
    return float(np.abs(got - ref).max() / peak)


def check(res, probe, ref, tol=TOL):
    err = rel_err(res[probe], ref)
    assert err < tol, f"{probe}: error {err:.3g} of peak (tolerance {tol:g})"
    return err


# ------------------------------------------------------------------ 1. the teaching examples

def test_rc_step_example():
    """netlists/examples/rc_step.yaml. Reference: v_C = V(1 − e^{−(t−t0)/RC}) for t ≥ t0 (0 before),
    i = (V/R)·e^{−(t−t0)/RC}, a(out) = dv_C/dt = i/C; the step is right-continuous (at t0 the source
    already gives V). Tolerance 1e-7 of each probe's peak."""
    res = run(EXAMPLES / "rc_step.yaml")
    R, C, V, t0 = 1e3, 1e-6, 5.0, 1e-3
    t = res.t
    on = t >= t0
    e = np.where(on, np.exp(-(t - t0) / (R * C)), 0.0)
    assert res.unit("v(out)") == "V" and res.unit("i(R1)") == "A" and res.unit("a(out)") == "V/s"
    check(res, "v(in)", np.where(on, V, 0.0))
    check(res, "v(out)", np.where(on, V * (1 - e), 0.0))
    check(res, "i(R1)", V / R * e)
    check(res, "a(out)", V / (R * C) * e)
    assert t[0] == 0 and t[-1] == pytest.approx(8e-3, abs=1e-15) and len(t) == 801
    j = int(np.argmin(np.abs(t - t0)))
    assert t[j] == t0, "the 10 µs grid contains t0 = 1 ms"
    # spec §5: a sample exactly on a jump holds the value just after it
    assert res["v(in)"][j] == pytest.approx(V, rel=1e-12) and res["v(in)"][j - 1] == 0.0
    assert res["i(R1)"][j] == pytest.approx(V / R, rel=1e-7)


def rlc_closed_form(t, V, R, L, C, t0=0.0):
    """Series RLC (V step at t0, from rest): capacitor voltage and loop current, underdamped."""
    w0 = 1 / math.sqrt(L * C)
    z = R / 2 * math.sqrt(C / L)
    wd = w0 * math.sqrt(1 - z * z)
    s = np.clip(t - t0, 0, None)
    env = np.exp(-z * w0 * s)
    vc = V * (1 - env * (np.cos(wd * s) + z / math.sqrt(1 - z * z) * np.sin(wd * s)))
    i = V / (L * wd) * env * np.sin(wd * s)
    return np.where(t >= t0, vc, 0.0), np.where(t >= t0, i, 0.0)


def test_rlc_series_example():
    """netlists/examples/rlc_series.yaml (1 V step at t0 = 1 ms, R 20 Ω, L 10 mH, C 1 µF, ζ = 0.1).
    Reference: with s = t − t0, v_C = V[1 − e^{−ζω0 s}(cos ωd s + ζ/√(1−ζ²) sin ωd s)],
    i = V/(L ωd)·e^{−ζω0 s} sin ωd s, v(a) = V − R i. Tolerance 1e-7 of peak."""
    res = run(EXAMPLES / "rlc_series.yaml")
    t0 = 1e-3
    vc, i = rlc_closed_form(res.t, 1.0, 20.0, 10e-3, 1e-6, t0=t0)
    check(res, "v(out)", vc)
    check(res, "i(L1)", i)
    check(res, "v(a)", np.where(res.t >= t0, 1.0, 0.0) - 20.0 * i)


def test_rlc_series_step_at_zero():
    """The example with its step moved to t = 0 (`at: 0 s`): the source is 1 V at t = 0, the inductor
    and capacitor still start relaxed (spec §5: unset states at rest; the source only fixes v(in)).
    Reference: the same closed form with t0 = 0, i(L1)(0) = 0. Tolerance 1e-7 of peak."""
    text = (EXAMPLES / "rlc_series.yaml").read_text().replace("at: t0}", "at: 0 s}")
    assert "at: 0 s}" in text
    res = run(text)
    vc, i = rlc_closed_form(res.t, 1.0, 20.0, 10e-3, 1e-6)
    assert res["i(L1)"][0] == pytest.approx(0.0, abs=1e-12), "the inductor must start relaxed"
    assert res["v(out)"][0] == pytest.approx(0.0, abs=1e-12), "the capacitor must start relaxed"
    check(res, "v(out)", vc)
    check(res, "i(L1)", i)
    check(res, "v(a)", 1.0 - 20.0 * i)


def sdof_free_closed_form(t, m, k, b, v0, x0=0.0):
    """m x'' + b x' + k x = 0, x(0) = x0, x'(0) = v0 (underdamped): x, v, a."""
    wn = math.sqrt(k / m)
    z = b / (2 * math.sqrt(k * m))
    s = z * wn
    wd = wn * math.sqrt(1 - z * z)
    A, B = x0, (v0 + s * x0) / wd
    env = np.exp(-s * t)
    x = env * (A * np.cos(wd * t) + B * np.sin(wd * t))
    v = env * ((B * wd - s * A) * np.cos(wd * t) - (A * wd + s * B) * np.sin(wd * t))
    a = -(k * x + b * v) / m
    return x, v, a


def test_sdof_free_example():
    """netlists/examples/sdof_free.yaml: m 1 kg, k 400 N/m, b 2 N·s/m, initial v(mass) = 0.1 m/s.
    Reference: x = v0/ωd·e^{−ζωn t} sin ωd t and its exact derivatives; f(K) = k·x, f(B) = b·v
    (spec §5 signs, nodes [mass, ground]). Tolerance 1e-7 of peak."""
    res = run(EXAMPLES / "sdof_free.yaml")
    x, v, a = sdof_free_closed_form(res.t, 1.0, 400.0, 2.0, 0.1)
    check(res, "x(mass)", x)
    check(res, "v(mass)", v)
    check(res, "a(mass)", a)
    check(res, "f(K)", 400.0 * x)
    check(res, "f(B)", 2.0 * v)
    assert res.unit("x(mass)") == "m" and res.unit("a(mass)") == "m/s^2" and res.unit("f(K)") == "N"


def fit_sine(t, y, w):
    """Least-squares y ≈ A sin ωt + B cos ωt + C; returns (amplitude, phase of A sin + B cos, C)."""
    M = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)])
    (A, B, C), *_ = np.linalg.lstsq(M, y, rcond=None)
    return math.hypot(A, B), math.atan2(B, A), C


def test_sdof_base_transmissibility():
    """netlists/examples/sdof_base.yaml: base y = Y sin ωt (Y 10 mm, ω 30 rad/s, given as `30 rad/s`
    so the sine's frequency is 30/(2π) Hz), m 1 kg, k 400 N/m, b 4 N·s/m. Reference: the steady-state
    transmissibility |X/Y| = √((k² + (bω)²)/((k − mω²)² + (bω)²)) and phase
    arg((k + jbω)/(k − mω² + jbω)), fitted (least squares, with an offset term) on the last 6 periods (t ≥ 12 s − 6·2π/ω; the
    transient e^{−2t} is below 1e-9 there), for x(mass) and for v(mass) (amplitude T·Yω, phase + π/2).
    Tolerance 1e-7 relative on the amplitudes, 1e-7 rad on the phases."""
    res = run(EXAMPLES / "sdof_base.yaml")
    m, k, b, Y, w = 1.0, 400.0, 4.0, 0.01, 30.0
    T = math.sqrt((k ** 2 + (b * w) ** 2) / ((k - m * w * w) ** 2 + (b * w) ** 2))
    phase = np.angle((k + 1j * b * w) / (k - m * w * w + 1j * b * w))
    t = res.t
    sel = t >= t[-1] - 6 * 2 * math.pi / w
    ampl_y, ph_y, _ = fit_sine(t[sel], res["x(base)"][sel], w)
    assert ampl_y == pytest.approx(Y, rel=TOL) and abs(ph_y) < TOL, "the base must move Y sin(ωt)"
    ampl, ph, _ = fit_sine(t[sel], res["x(mass)"][sel], w)
    assert ampl / Y == pytest.approx(T, rel=TOL)
    assert abs(ph - phase) < TOL
    ampl_v, ph_v, _ = fit_sine(t[sel], res["v(mass)"][sel], w)
    assert ampl_v / (Y * w) == pytest.approx(T, rel=TOL)
    assert abs(ph_v - (phase + math.pi / 2)) < TOL


def test_sdof_base_full_solution():
    """sdof_base.yaml from t = 0, including the transient. Reference: the closed form of
    m x'' + b x' + k x = k y + b y', y = Y sin ωt, from rest (x(0) = 0, v(0) = 0; the base starts
    at y(0) = 0 with velocity Yω, which the source imposes on the massless base node only):
    steady-state sine plus the homogeneous solution that cancels it at t = 0. Tolerance 1e-7 of peak."""
    res = run(EXAMPLES / "sdof_base.yaml")
    m, k, b, Y, w = 1.0, 400.0, 4.0, 0.01, 30.0
    t = res.t
    H = (k + 1j * b * w) / (k - m * w * w + 1j * b * w)
    # steady state xp = Im(Y H e^{jωt})
    xp0, vp0 = (Y * H).imag, (Y * H * 1j * w).imag
    xh, vh, ah = sdof_free_closed_form(t, m, k, b, -vp0, -xp0)
    xp = (Y * H * np.exp(1j * w * t)).imag
    vp = (Y * H * 1j * w * np.exp(1j * w * t)).imag
    assert res["v(mass)"][0] == pytest.approx(0.0, abs=1e-12), "the mass must start at rest"
    assert res["f(K)"][0] == pytest.approx(0.0, abs=1e-12), "the spring must start relaxed"
    check(res, "x(mass)", xp + xh)
    check(res, "v(mass)", vp + vh)
    check(res, "f(K)", k * (Y * np.sin(w * t) - (xp + xh)))


def test_spring_force_equals_stiffness_times_stretch_under_drive():
    """Spec §5: f(K) = f0 + k(x(p) − x(n)) at every instant, f0 = 0 for unset initial displacements.
    Checked on sdof_base.yaml (K: [base, mass], k = 400 N/m, driven by a displacement source whose
    velocity Yω is non-zero at t = 0) and on rail2dof_mech.yaml's K2. Reference: the identity itself
    on the simulated x probes. Tolerance 1e-7 of the force's peak."""
    res = run(EXAMPLES / "sdof_base.yaml")
    assert rel_err(res["f(K)"], 400.0 * (res["x(base)"] - res["x(mass)"])) < TOL
    rail = run(ROOT / "netlists" / "rail2dof_mech.yaml")
    assert rel_err(rail["f(K2)"], 400.0 * (rail["x(rail)"] - rail["x(bogie)"])) < TOL
    assert rel_err(rail["f(Y)"], -(rail["f(K2)"] + 57.53 * (rail["v(rail)"] - rail["v(bogie)"]))) < TOL


def test_quarter_car_example():
    """netlists/examples/quarter_car.yaml against an independent reference: the two equations
    ms·xs'' = ks(xu − xs) + cs(xu' − xs'), mu·xu'' = kt(r − xu) − ks(xu − xs) − cs(xu' − xs'), r the
    pwl bump, solved in closed form piecewise (matrix exponential of the 4-state system with the
    ramp input, segment by segment). Tolerance 1e-7 of peak."""
    from scipy.linalg import expm

    res = run(EXAMPLES / "quarter_car.yaml")
    ms, mu, ks, cs, kt, h, t1 = 250.0, 35.0, 16e3, 1e3, 160e3, 0.05, 0.5
    # state z = [xs, xu, vs, vu]; input r(t) piecewise linear -> augmented with [r, r'] (r' const per piece)
    A = np.array([[0, 0, 1, 0], [0, 0, 0, 1],
                  [-ks / ms, ks / ms, -cs / ms, cs / ms],
                  [ks / mu, -(ks + kt) / mu, cs / mu, -cs / mu]])
    Br = np.array([0, 0, 0, kt / mu])
    Aa = np.zeros((6, 6))
    Aa[:4, :4] = A
    Aa[:4, 4] = Br
    Aa[4, 5] = 1.0          # r' = s, s' = 0
    knots = [0.0, t1, t1 + 0.025, t1 + 0.05, 4.0]
    slopes = [0.0, h / 0.025, -h / 0.025, 0.0]
    t = res.t
    out = np.zeros((4, len(t)))
    z = np.zeros(6)
    for i in range(4):
        a, bnd = knots[i], knots[i + 1]
        z[5] = slopes[i]
        z[4] = [0.0, 0.0, h, 0.0][i]
        sel = (t >= a) & ((t < bnd) if i < 3 else (t <= bnd))
        for j in np.nonzero(sel)[0]:
            out[:, j] = (expm(Aa * (t[j] - a)) @ z)[:4]
        z = expm(Aa * (bnd - a)) @ z
    xs, xu, vs, vu = out
    road = np.interp(t, knots[:4] + [4.0], [0, 0, h, 0, 0])
    check(res, "x(body)", xs)
    check(res, "x(wheel)", xu)
    check(res, "x(road)", road, 1e-9)
    check(res, "x(body,wheel)", xs - xu)
    check(res, "f(Kt)", kt * (road - xu))
    acc = (ks * (xu - xs) + cs * (vu - vs)) / ms
    check(res, "a(body)", acc)


# ------------------------------------------------------------------ 2. sign conventions (spec §5)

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
    res = run(FORCE_ON_MASS.replace("{p}", p).replace("{n}", n))
    t = res.t
    on = t >= 0.1
    acc = sign * 3.0 / 2.0
    check(res, "f(F)", np.where(on, 3.0, 0.0))
    check(res, "a(m)", np.where(on, acc, 0.0))
    check(res, "v(m)", np.where(on, acc * (t - 0.1), 0.0))
    check(res, "x(m)", np.where(on, acc * (t - 0.1) ** 2 / 2, 0.0))
    check(res, "f(M)", np.where(on, 2.0 * acc, 0.0))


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
    res = run(VEL_SPRING)
    V, W, k, m = 0.2, 2 * math.pi * 2, 500.0, 0.5
    wn = math.sqrt(k / m)
    t = res.t
    xr = V / W * (1 - np.cos(W * t))
    # x'' + wn² x = wn² (V/W)(1 − cos Wt), x(0) = x'(0) = 0
    c = wn ** 2 / (wn ** 2 - W ** 2)
    x = V / W * ((1 - np.cos(wn * t)) - c * (np.cos(W * t) - np.cos(wn * t)))
    fk = k * (xr - x)
    check(res, "v(rail)", V * np.sin(W * t))
    check(res, "x(rail)", xr)
    check(res, "x(bogie)", x)
    check(res, "f(K)", fk)
    check(res, "f(Y)", -fk)
    check(res, "f(M)", fk)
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
    res = run(PRELOAD)
    ma, mb, k = 0.25, 0.75, 100.0
    mu = ma * mb / (ma + mb)
    w = math.sqrt(k / mu)
    t = res.t
    s = 0.016 * np.cos(w * t)
    assert res["f(K)"][0] == pytest.approx(k * 0.016, rel=1e-12)
    assert res["x(a)"][0] == pytest.approx(0.012, rel=1e-12)
    assert res["x(b)"][0] == pytest.approx(-0.004, rel=1e-12)
    check(res, "f(K)", k * s)
    check(res, "x(a,b)", s)
    check(res, "x(a)", mu / ma * s)
    check(res, "x(b)", -mu / mb * s)
    check(res, "v(a)", -mu / ma * 0.016 * w * np.sin(w * t))
    check(res, "v(b)", mu / mb * 0.016 * w * np.sin(w * t))


def test_acceleration_is_derivative_and_displacement_is_integral():
    """Spec §3 probes: a(node) = dv/dt and x(node) = x0 + ∫v dt, checked on sdof_free.yaml
    independently of any closed form: a against the derivative of a quintic spline of v sampled at
    1 ms (tolerance 1e-6 of peak), x against the cumulative Simpson integral of v (tolerance 1e-7 of
    peak; both discretisation errors are far below that)."""
    from scipy.integrate import cumulative_simpson
    from scipy.interpolate import make_interp_spline

    res = run(EXAMPLES / "sdof_free.yaml")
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
    res = run(text)
    x, v, a = sdof_free_closed_form(res.t, 1.0, 400.0, 2.0, 0.1, 0.005)
    check(res, "x(mass)", x)
    check(res, "v(mass)", v)
    check(res, "a(mass)", a)
    check(res, "f(K)", 400.0 * x)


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
    res = run(VEL_ON_MASS)
    V0, W, m, k = 0.3, 15.0, 2.0, 300.0
    t = res.t
    v, a, x = V0 * np.cos(W * t), -V0 * W * np.sin(W * t), V0 / W * np.sin(W * t)
    check(res, "v(m)", v)
    check(res, "a(m)", a)
    check(res, "x(m)", x)
    check(res, "f(M)", m * a)
    check(res, "f(K)", k * x)
    check(res, "f(S)", -(m * a + k * x))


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
    res = run(FORCE_SERIES_SPRING)
    F0, W, k, m, b = 4.0, 12.0, 800.0, 1.5, 6.0
    t = res.t
    D = b * b + (m * W) ** 2
    F = F0 * np.sin(W * t)
    dF = F0 * W * np.cos(W * t)
    v = F0 / D * (b * np.sin(W * t) - m * W * np.cos(W * t) + m * W * np.exp(-b * t / m))
    x = F0 / D * (b * (1 - np.cos(W * t)) / W - m * np.sin(W * t) + m * m * W / b * (1 - np.exp(-b * t / m)))
    a = (F - b * v) / m
    check(res, "f(K)", F)
    check(res, "v(body)", v)
    check(res, "x(body)", x)
    check(res, "a(body)", a)
    check(res, "v(j)", v + dF / k)
    check(res, "x(j)", x + F / k)
    check(res, "x(j,body)", F / k)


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
    res = run(FLOATING_C)
    V, R1, C, R2, t0 = 2.0, 330.0, 470e-9, 1200.0, 0.5e-3
    tau = (R1 + R2) * C
    t = res.t
    on = t >= t0
    e = np.where(on, np.exp(-(t - t0) / tau), 0.0)
    i = V / (R1 + R2) * e
    check(res, "i(C1)", i)
    check(res, "i(R2)", i)
    check(res, "v(a)", np.where(on, V, 0.0) - R1 * i)
    check(res, "v(b)", R2 * i)
    check(res, "v(a,b)", np.where(on, V * (1 - e), 0.0))
    check(res, "x(b)", np.where(on, R2 * C * V * (1 - e), 0.0))
    assert res.unit("x(b)") == "V*s"
