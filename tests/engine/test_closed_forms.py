"""The teaching examples (netlists/examples/: rc_step, rlc_series, sdof_free, sdof_base,
quarter_car) against their textbook closed forms, probe by probe, over the whole run.

The reference is written here from the equations, not from netsim: netsim only loads and runs
the netlist under test. The netlists ask for ``rtol: 1e-9``; the spec promises each probe's error of
the order of rtol × the probe's peak, so the assertions allow TOL = 1e-7 of the reference's peak
magnitude (100× margin) unless a test says otherwise. The spec is
/work/shared/spec/netlist-format.md (docs/netlist-format.md); section numbers refer to it.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import EXAMPLES, TOL, check_probe, damped_free, simulate


def test_rc_step_example():
    """netlists/examples/rc_step.yaml. Reference: v_C = V(1 − e^{−(t−t0)/RC}) for t ≥ t0 (0 before),
    i = (V/R)·e^{−(t−t0)/RC}, a(out) = dv_C/dt = i/C; the step is right-continuous (at t0 the source
    already gives V). Tolerance 1e-7 of each probe's peak."""
    res = simulate(EXAMPLES / "rc_step.yaml")
    R, C, V, t0 = 1e3, 1e-6, 5.0, 1e-3
    t = res.t
    on = t >= t0
    e = np.where(on, np.exp(-(t - t0) / (R * C)), 0.0)
    assert res.unit("v(out)") == "V" and res.unit("i(R1)") == "A" and res.unit("a(out)") == "V/s"
    check_probe(res, "v(in)", np.where(on, V, 0.0))
    check_probe(res, "v(out)", np.where(on, V * (1 - e), 0.0))
    check_probe(res, "i(R1)", V / R * e)
    check_probe(res, "a(out)", V / (R * C) * e)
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
    res = simulate(EXAMPLES / "rlc_series.yaml")
    t0 = 1e-3
    vc, i = rlc_closed_form(res.t, 1.0, 20.0, 10e-3, 1e-6, t0=t0)
    check_probe(res, "v(out)", vc)
    check_probe(res, "i(L1)", i)
    check_probe(res, "v(a)", np.where(res.t >= t0, 1.0, 0.0) - 20.0 * i)


def test_rlc_series_step_at_zero():
    """The example with its step moved to t = 0 (`at: 0 s`): the source is 1 V at t = 0, the inductor
    and capacitor still start relaxed (spec §5: unset states at rest; the source only fixes v(in)).
    Reference: the same closed form with t0 = 0, i(L1)(0) = 0. Tolerance 1e-7 of peak."""
    text = (EXAMPLES / "rlc_series.yaml").read_text().replace("at: t0}", "at: 0 s}")
    assert "at: 0 s}" in text
    res = simulate(text)
    vc, i = rlc_closed_form(res.t, 1.0, 20.0, 10e-3, 1e-6)
    assert res["i(L1)"][0] == pytest.approx(0.0, abs=1e-12), "the inductor must start relaxed"
    assert res["v(out)"][0] == pytest.approx(0.0, abs=1e-12), "the capacitor must start relaxed"
    check_probe(res, "v(out)", vc)
    check_probe(res, "i(L1)", i)
    check_probe(res, "v(a)", 1.0 - 20.0 * i)


def test_sdof_free_example():
    """netlists/examples/sdof_free.yaml: m 1 kg, k 400 N/m, b 2 N·s/m, initial v(mass) = 0.1 m/s.
    Reference: x = v0/ωd·e^{−ζωn t} sin ωd t and its exact derivatives; f(K) = k·x, f(B) = b·v
    (spec §5 signs, nodes [mass, ground]). Tolerance 1e-7 of peak."""
    res = simulate(EXAMPLES / "sdof_free.yaml")
    x, v, a = damped_free(res.t, 1.0, 400.0, 2.0, 0.0, 0.1)
    check_probe(res, "x(mass)", x)
    check_probe(res, "v(mass)", v)
    check_probe(res, "a(mass)", a)
    check_probe(res, "f(K)", 400.0 * x)
    check_probe(res, "f(B)", 2.0 * v)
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
    res = simulate(EXAMPLES / "sdof_base.yaml")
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
    res = simulate(EXAMPLES / "sdof_base.yaml")
    m, k, b, Y, w = 1.0, 400.0, 4.0, 0.01, 30.0
    t = res.t
    H = (k + 1j * b * w) / (k - m * w * w + 1j * b * w)
    # steady state xp = Im(Y H e^{jωt})
    xp0, vp0 = (Y * H).imag, (Y * H * 1j * w).imag
    xh, vh, ah = damped_free(t, m, k, b, -xp0, -vp0)
    xp = (Y * H * np.exp(1j * w * t)).imag
    vp = (Y * H * 1j * w * np.exp(1j * w * t)).imag
    assert res["v(mass)"][0] == pytest.approx(0.0, abs=1e-12), "the mass must start at rest"
    assert res["f(K)"][0] == pytest.approx(0.0, abs=1e-12), "the spring must start relaxed"
    check_probe(res, "x(mass)", xp + xh)
    check_probe(res, "v(mass)", vp + vh)
    check_probe(res, "f(K)", k * (Y * np.sin(w * t) - (xp + xh)))


def test_quarter_car_example():
    """netlists/examples/quarter_car.yaml against an independent reference: the two equations
    ms·xs'' = ks(xu − xs) + cs(xu' − xs'), mu·xu'' = kt(r − xu) − ks(xu − xs) − cs(xu' − xs'), r the
    pwl bump, solved in closed form piecewise (matrix exponential of the 4-state system with the
    ramp input, segment by segment). Tolerance 1e-7 of peak."""
    from scipy.linalg import expm

    res = simulate(EXAMPLES / "quarter_car.yaml")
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
    check_probe(res, "x(body)", xs)
    check_probe(res, "x(wheel)", xu)
    check_probe(res, "x(road)", road, 1e-9)
    check_probe(res, "x(body,wheel)", xs - xu)
    check_probe(res, "f(Kt)", kt * (road - xu))
    acc = (ks * (xu - xs) + cs * (vu - vs)) / ms
    check_probe(res, "a(body)", acc)
