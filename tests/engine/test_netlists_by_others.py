"""The netlists in tests/others/, written from the spec alone by someone who is not netsim's author,
each run and checked against an independent reference of its own equations of motion.

What they exercise is what such a writer does differently from the project's own netlists:
other node names and integer nodes (`1`, `"2"`); ground written `gnd`, `0` and `"0"`; units such
as `794 g`, `0.4 N/mm`, `57530 g/s`, `kΩ`; per-element domains; force and current pulses (SPICE
shape); `initial` conditions given as expressions and on a spring's force; `sine` with
`frequency: 20 rad/s` (Ω = 20 rad/s, not 20 Hz); a waveform read from a CSV table
(tests/others/base_profile.csv); textbook parameter names (m, k, c); block-list probes and quoted
`"v(a,b)"`. The references are closed forms or scipy's `solve_ivp` (DOP853, rtol 1e-12) of the
equations written here by hand, integrated piecewise between the waveforms' corners, never netsim.
The netlists ask rtol 1e-9; the tolerance is TOL = 1e-7 of each probe's peak (the brief asked 1e-4
or better).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from conftest import NETLISTS, OTHERS, TOL, check_probe, damped_free, rel_err, simulate


def integrate(rhs, t, y0, corners=()):
    """Reference solution of y' = rhs(t, y) sampled at t, integrating piecewise between `corners`
    (where the inputs have kinks or jumps); a sample on a corner gets the state there."""
    edges = [t[0]] + sorted(c for c in set(corners) if t[0] < c < t[-1]) + [t[-1]]
    out = np.empty((len(y0), len(t)))
    y = np.array(y0, float)
    for i in range(len(edges) - 1):
        a, b = edges[i], edges[i + 1]
        last = i == len(edges) - 2
        sel = (t >= a) & ((t <= b) if last else (t < b))
        te = t[sel]
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-12, atol=1e-16,
                        t_eval=np.append(te, b) if (not te.size or te[-1] != b) else te, dense_output=False)
        assert sol.success, sol.message
        out[:, sel] = sol.y[:, : te.size]
        y = sol.y[:, -1]
    return out


def spice_pulse(t, low, high, delay, rise, fall, width, period):
    """SPICE PULSE, right-continuous."""
    t = np.asarray(t, float)
    tau = np.mod(t - delay, period)
    v = np.where(tau < rise, low + (high - low) * tau / rise if rise else high,
                 np.where(tau < rise + width, high,
                          np.where(tau < rise + width + fall,
                                   high - (high - low) * (tau - rise - width) / fall if fall else low, low)))
    return np.where(t < delay, low, v)


def pulse_corners(t_stop, delay, rise, fall, width, period):
    out = []
    k = 0
    while delay + k * period < t_stop:
        s = delay + k * period
        out += [s, s + rise, s + rise + width, s + rise + width + fall]
        k += 1
    return out


# ------------------------------------------------------------------ rail_in_grams.yaml

def test_rail_in_grams():
    """others/rail_in_grams.yaml: Table II typed as 794 g, 748 g, 0.4 N/mm, 57530 g/s, 8.4 cm, per-element
    domains, ground `gnd`, mass nodes [wagon, gnd]. Reference: the paper's eqs. (1)–(2) by solve_ivp with
    the crank-slider y(t) − y(0) and its exact ẏ; and the project's netlists/rail2dof_mech.yaml (same
    model, every other 1 ms sample). Tolerance 1e-7 of peak against both."""
    res = simulate(OTHERS / "rail_in_grams.yaml")
    m1, m2, k, b, R, l, w = 0.794, 0.748, 400.0, 57.53, 0.025, 0.084, 74 * 2 * math.pi / 60

    def rail(t):
        th = w * t
        root = np.sqrt(l * l - R * R * np.sin(th) ** 2)
        return (R * np.cos(th) + root - R - l,
                -R * w * np.sin(th) - R * R * w * np.sin(th) * np.cos(th) / root)

    def rhs(t, z):
        x1, x2, v1, v2 = z
        y, yd = rail(t)
        f1 = k * (x2 - x1) + b * (v2 - v1)
        return [v1, v2, f1 / m1, (-f1 + k * (y - x2) + b * (yd - v2)) / m2]

    t = res.t
    x1, x2, v1, v2 = integrate(rhs, t, [0, 0, 0, 0])
    y, yd = rail(t)
    check_probe(res, "v(wagon)", v1)
    check_probe(res, "x(wagon)", x1)
    check_probe(res, "a(wagon)", (k * (x2 - x1) + b * (v2 - v1)) / m1)
    check_probe(res, "v(wagon,truck)", v1 - v2)
    check_probe(res, "x(track)", y)
    check_probe(res, "f(primary_spring)", k * (y - x2))
    mech = simulate(NETLISTS / "rail2dof_mech.yaml")
    assert np.allclose(mech.t[::2], t, rtol=0, atol=1e-12)
    for mine, theirs in [("v(wagon)", "v(body)"), ("x(wagon)", "x(body)"), ("a(wagon)", "a(body)"),
                         ("x(track)", "x(rail)"), ("f(primary_spring)", "f(K2)")]:
        assert rel_err(res[mine], mech[theirs][::2]) < TOL, (mine, theirs)
    assert res.unit("a(wagon)") == "m/s^2" and res.unit("v(wagon,truck)") == "m/s"


# ------------------------------------------------------------------ two_mass_hammer.yaml

def test_two_mass_hammer_integer_nodes_force_pulse():
    """others/two_mass_hammer.yaml: integer node names 1 and 2, ground 0, a spring written [0, 1]
    (so f(k_a) = k(x(0) − x(1)) = −k·x1), units 500 g, 2 kN/m, 4000 g/s, 0.8 N/mm, and a force pulse
    (SPICE shape, 50 N, period 0.5 s) pushing into node 2. Reference: solve_ivp of
    m1 x1'' = −ka x1 − ca v1 + kb(x2 − x1) + cb(v2 − v1), m2 x2'' = F − kb(x2 − x1) − cb(v2 − v1),
    integrated between the pulse's corners. Tolerance 1e-7 of peak."""
    res = simulate(OTHERS / "two_mass_hammer.yaml")
    m1, m2, ka, ca, kb, cb = 2.0, 0.5, 2000.0, 4.0, 800.0, 3.0
    P = dict(low=0.0, high=50.0, delay=10e-3, rise=1e-3, fall=2e-3, width=5e-3, period=0.5)
    F = lambda t: float(spice_pulse(t, **P))  # noqa: E731

    def rhs(t, z):
        x1, x2, v1, v2 = z
        fb = kb * (x2 - x1) + cb * (v2 - v1)
        return [v1, v2, (-ka * x1 - ca * v1 + fb) / m1, (F(t) - fb) / m2]

    t = res.t
    x1, x2, v1, v2 = integrate(rhs, t, [0, 0, 0, 0], pulse_corners(t[-1], **{k: P[k] for k in
                                                                        ("delay", "rise", "fall", "width", "period")}))
    Ft = spice_pulse(t, **P)
    check_probe(res, "x(1)", x1)
    check_probe(res, "x(2)", x2)
    check_probe(res, "v(2)", v2)
    check_probe(res, "v(2,1)", v2 - v1)
    check_probe(res, "f(k_a)", -ka * x1)
    check_probe(res, "f(hammer)", Ft)
    check_probe(res, "a(2)", (Ft - kb * (x2 - x1) - cb * (v2 - v1)) / m2)


# ------------------------------------------------------------------ forced_sdof_rad_s.yaml

def test_forced_sdof_frequency_in_rad_per_s():
    """others/forced_sdof_rad_s.yaml: force sine F0 = 10 N with `frequency: 20 rad/s` (so Ω = 20 rad/s,
    i.e. 20/(2π) Hz — not 20 Hz) and `delay: 100 ms`, on m 1 kg, k 900 N/m, b 3 N·s/m. Reference: the
    closed form from rest at t = 0.1 s: x = Im(F0 e^{jΩs}/(k − mΩ² + jbΩ)) plus the damped free response
    that cancels it at s = 0 (s = t − 0.1 s). Tolerance 1e-7 of peak."""
    res = simulate(OTHERS / "forced_sdof_rad_s.yaml")
    m, k, b, F0, W, d = 1.0, 900.0, 3.0, 10.0, 20.0, 0.1
    t = res.t
    s = np.clip(t - d, 0, None)
    H = F0 / (k - m * W * W + 1j * b * W)
    xp, vp = (H * np.exp(1j * W * s)).imag, (1j * W * H * np.exp(1j * W * s)).imag
    xh, vh, _ = damped_free(s, m, k, b, -H.imag, -(1j * W * H).imag)
    x = np.where(t >= d, xp + xh, 0.0)
    v = np.where(t >= d, vp + vh, 0.0)
    check_probe(res, "x(body)", x)
    check_probe(res, "v(body)", v)
    check_probe(res, "f(Shaker)", np.where(t >= d, F0 * np.sin(W * s), 0.0))
    check_probe(res, "f(Spring)", k * x)
    # the steady-state amplitude: |H| = 10/500 = 20 mm at 20 rad/s; 20 Hz would give ≈ 0.6 mm
    late = t > 3.0
    assert np.abs(res["x(body)"][late]).max() == pytest.approx(abs(H), rel=0.05)  # transient ~1 %


# ------------------------------------------------------------------ initial_state.yaml

def test_initial_state_released():
    """others/initial_state.yaml: initial v(top) = −v0/2 (an expression), x(top) = 15 mm, v(bottom) =
    0.1 m/s and f(Kg) = 3 N (Kg's ends carry no x0). Spec §5: Kc starts with f0 = k(x0(top) − x0(bottom))
    = 3 N, x probes start at x0, f(Kg) = 3 N + k·x(bottom). Reference: solve_ivp of
    ma a_top = −f(Kc) − b v_top, mb a_bot = f(Kc) − f(Kg), f(Kc) = 200(x_top − x_bot),
    f(Kg) = 3 + 600 x_bot. Tolerance 1e-7 of peak."""
    res = simulate(OTHERS / "initial_state.yaml")
    ma, mb, kc, kg, b, fg0 = 1.5, 0.5, 200.0, 600.0, 0.9, 3.0

    def rhs(t, z):
        xt, xb, vt, vb = z
        fc = kc * (xt - xb)
        fg = fg0 + kg * xb
        return [vt, vb, (-fc - b * vt) / ma, (fc - fg) / mb]

    t = res.t
    xt, xb, vt, vb = integrate(rhs, t, [0.015, 0.0, -0.2, 0.1])
    assert res["x(top)"][0] == pytest.approx(0.015, rel=1e-12)
    assert res["f(Kc)"][0] == pytest.approx(3.0, rel=1e-12)
    assert res["f(Kg)"][0] == pytest.approx(3.0, rel=1e-12)
    assert res["v(top)"][0] == pytest.approx(-0.2, rel=1e-12)
    check_probe(res, "x(top)", xt)
    check_probe(res, "x(bottom)", xb)
    check_probe(res, "x(top,bottom)", xt - xb)
    check_probe(res, "v(top)", vt)
    check_probe(res, "f(Kc)", kc * (xt - xb))
    check_probe(res, "f(Kg)", fg0 + kg * xb)


# ------------------------------------------------------------------ rlc_integer_nodes.yaml

def test_rlc_integer_nodes_current_pulse():
    """others/rlc_integer_nodes.yaml: electrical, integer nodes 1, 2, 3 (also written "2"), ground as
    0, "0" and gnd, 4.7 kΩ with the Ω sign, a current pulse pushing into node 1. Reference: solve_ivp of
    C2 v1' = I − v1/Rp − iL, L iL' = v1 − v3 − Rs iL, C1 v3' = iL, between the pulse's corners.
    Tolerance 1e-7 of peak."""
    res = simulate(OTHERS / "rlc_integer_nodes.yaml")
    Rs, Rp, L, C1, C2 = 4.7e3, 10e3, 0.33, 220e-9, 47e-9
    P = dict(low=0.0, high=2e-3, delay=0.2e-3, rise=50e-6, fall=50e-6, width=1e-3, period=4e-3)
    I = lambda t: float(spice_pulse(t, **P))  # noqa: E731

    def rhs(t, z):
        v1, iL, v3 = z
        return [(I(t) - v1 / Rp - iL) / C2, (v1 - v3 - Rs * iL) / L, iL / C1]

    t = res.t
    v1, iL, v3 = integrate(rhs, t, [0, 0, 0], pulse_corners(t[-1], **{k: P[k] for k in
                                                                   ("delay", "rise", "fall", "width", "period")}))
    check_probe(res, "v(1)", v1)
    check_probe(res, "v(3)", v3)
    check_probe(res, "v(1,3)", v1 - v3)
    check_probe(res, "i(L1)", iL)
    check_probe(res, "i(Iin)", spice_pulse(t, **P))
    assert res.unit("v(1,3)") == "V" and res.unit("i(Iin)") == "A"


# ------------------------------------------------------------------ table_base.yaml

def test_table_base_motion():
    """others/table_base.yaml: a displacement source reading others/base_profile.csv (header
    `t [ms],y [mm]`, a `#` comment line) drives a 12 kg seat through 8 kN/m || 150 N·s/m. Reference: the
    table as a piecewise-linear y(t) (held after its last point), ẏ piecewise constant, and solve_ivp of
    m x'' = k(y − x) + b(ẏ − x') between the table's points. Tolerance 1e-7 of peak."""
    res = simulate(OTHERS / "table_base.yaml")
    m, k, b = 12.0, 8000.0, 150.0
    tt = np.array([0, 100, 150, 200, 260, 300]) * 1e-3
    yy = np.array([0, 0, 8, 8, -4, 0]) * 1e-3

    def y_of(t):
        return np.interp(t, tt, yy)

    def yd_of(t):
        i = np.clip(np.searchsorted(tt, t, side="right") - 1, 0, len(tt) - 1)
        slopes = np.append(np.diff(yy) / np.diff(tt), 0.0)
        return slopes[i]

    def rhs(t, z):
        x, v = z
        return [v, (k * (y_of(t) - x) + b * (yd_of(t) - v)) / m]

    t = res.t
    x, v = integrate(rhs, t, [0, 0], tt)
    y, yd = y_of(t), yd_of(t)
    check_probe(res, "x(floor)", y)
    check_probe(res, "v(floor)", yd)
    check_probe(res, "x(s)", x)
    check_probe(res, "a(s)", (k * (y - x) + b * (yd - v)) / m)
    check_probe(res, "f(cushion)", k * (y - x))


# ------------------------------------------------------------------ shaker_rad_s.yaml

def test_shaker_velocity_source_rad_per_s():
    """others/shaker_rad_s.yaml: a velocity source v = V0 sin Ωt with V0 = 50 mm/s and `frequency: 20
    rad/s` (Ω = 20 rad/s) on node top (ground gnd), a damper to the 4 kg load, held by 1.6 kN/m to ground
    written 0. Reference: solve_ivp of m x'' = b(v_top − x') − k x; f(link) = b(v_top − v_load) and
    f(table) = −f(link) (spec §5). Tolerance 1e-7 of peak."""
    res = simulate(OTHERS / "shaker_rad_s.yaml")
    V0, W, b, k, m = 0.05, 20.0, 25.0, 1600.0, 4.0

    def rhs(t, z):
        x, v = z
        return [v, (b * (V0 * math.sin(W * t) - v) - k * x) / m]

    t = res.t
    x, v = integrate(rhs, t, [0, 0])
    vt = V0 * np.sin(W * t)
    check_probe(res, "v(top)", vt)
    check_probe(res, "x(top)", V0 / W * (1 - np.cos(W * t)))
    check_probe(res, "v(load)", v)
    check_probe(res, "v(top,load)", vt - v)
    check_probe(res, "f(link)", b * (vt - v))
    check_probe(res, "f(table)", -b * (vt - v))


# ------------------------------------------------------------------ sdof_plain_names.yaml

def test_sdof_plain_parameter_names():
    """others/sdof_plain_names.yaml: parameters named m, k, c as in textbooks, with `k: 800 N/m`.
    Spec §5: "inside an expression a number may be followed by a unit (k1 + 500 N/m) ... parameters may
    be called m2, ms or K": the unit after 800 is N/m, whatever parameters exist. Reference: the damped
    free response from x0 = 10 mm, v0 = 0 (m 2 kg, k 800 N/m, c 4 N·s/m). Tolerance 1e-7 of peak."""
    res = simulate(OTHERS / "sdof_plain_names.yaml")
    x, v, _ = damped_free(res.t, 2.0, 800.0, 4.0, 0.01, 0.0)
    check_probe(res, "x(x1)", x)
    check_probe(res, "v(x1)", v)
