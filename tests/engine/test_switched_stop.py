"""Stops (B2) against the piecewise closed form of a mass hitting them.

A mass m moving at v0 towards a stop (stiffness k, damping b) `gap` away: free flight until
t_c = gap/v0; in contact m·δ̈ = −k·δ − b·δ̇ from δ = 0, δ̇ = v0, i.e. δ(τ) =
(v0/ω_d)·e^{−στ}·sin(ω_d·τ) (σ = b/2m, ω_d = sqrt(k/m − σ²)); the contact ends when the
force k·δ + b·δ̇ falls to 0: ω_d·τ_r = π − atan(b·ω_d/(k − b·σ)) (τ_r = π/ω with b = 0,
the rebound velocity then −v0); afterwards free flight at the release velocity. The
reference is that formula, written here (not netsim's). Tolerances: event times to 1e-9
relative (the contract's location promise is 1e-9 × stop; these are within ~1e-15), the
probes to 1e-9 of their peak (rtol 1e-10 asked).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import netsim
from netsim.engine.transient import simulate_transient

M, K, V0, GAP, STOP = 2.0, 8000.0, 1.0, 0.01, 0.1

NET = """\
netsim: 1
name: bump
domain: translational
elements:
  M1: {{type: mass, nodes: [m], m: {m} kg}}
  S1: {{type: stop, nodes: [m, ground], k: {k} N/m, b: {b} N*s/m, {side}}}
probes: [v(m), x(m), f(S1)]
analyses:
  transient: {{stop: {stop} s, step: 0.5 ms, rtol: 1e-10, initial: {{v(m): {v0} m/s}}}}
"""


def load(tmp_path, b=0.0, side=None, v0=V0):
    side = side or f"upper: {GAP} m"
    path = tmp_path / "bump.yaml"
    path.write_text(NET.format(m=M, k=K, b=b, side=side, stop=STOP, v0=v0))
    return netsim.load(str(path))


def contact(b):
    """(τ_r, δ(τ), δ̇(τ)) of the damped contact: its duration and its motion."""
    s = b / (2 * M)
    wd = math.sqrt(K / M - s * s)
    tau_r = (math.pi - math.atan2(b * wd, K - b * s)) / wd

    def d(t):
        return V0 / wd * np.exp(-s * t) * np.sin(wd * t)

    def dd(t):
        return V0 * np.exp(-s * t) * (np.cos(wd * t) - s / wd * np.sin(wd * t))
    return tau_r, d, dd


@pytest.mark.parametrize("b", [0.0, 40.0])
def test_mass_into_stop(tmp_path, b):
    net = load(tmp_path, b)
    res = simulate_transient(net, net.analyses["transient"])
    tc = GAP / V0
    tau_r, d, dd = contact(b)
    assert res.initial_modes == {"S1": "free"}
    assert [(e["element"], e["from"], e["to"]) for e in res.events] == [
        ("S1", "free", "contact"), ("S1", "contact", "free")]
    assert res.events[0]["t"] == pytest.approx(tc, rel=1e-9, abs=0)
    assert res.events[1]["t"] == pytest.approx(tc + tau_r, rel=1e-9, abs=0)
    # the rebound velocity, and the whole motion, against the piecewise closed form
    t = res.t
    vr, xr = dd(tau_r), GAP + d(tau_r)
    x_ref = np.where(t < tc, V0 * t, np.where(t < tc + tau_r, GAP + d(t - tc),
                                              xr + vr * (t - tc - tau_r)))
    v_ref = np.where(t < tc, V0, np.where(t < tc + tau_r, dd(t - tc), vr))
    assert abs(res["v(m)"][-1] - vr) <= 1e-9 * V0
    if b == 0.0:
        assert vr == pytest.approx(-V0, rel=1e-12)
    assert np.max(np.abs(res["x(m)"] - x_ref)) <= 1e-9 * np.max(np.abs(x_ref))
    assert np.max(np.abs(res["v(m)"] - v_ref)) <= 1e-9 * V0
    # the stop's force: k·δ + b·δ̇ in contact, never pulling
    f_ref = np.where((t >= tc) & (t < tc + tau_r), K * d(t - tc) + b * dd(t - tc), 0.0)
    assert np.max(np.abs(res["f(S1)"] - f_ref)) <= 1e-9 * np.max(f_ref)
    assert res["f(S1)"].min() >= -1e-9 * np.max(f_ref)


def test_lower_stop_and_initial_displacement(tmp_path):
    """A lower stop met moving backwards; a mass started inside the contact (x0 beyond the
    range) starts in contact and is pushed out (the same closed form from δ(0) ≠ 0)."""
    net = load(tmp_path, 0.0, side=f"lower: {-GAP} m", v0=-V0)
    res = simulate_transient(net, net.analyses["transient"])
    assert [e["to"] for e in res.events] == ["contact", "free"]
    assert res.events[1]["t"] == pytest.approx(GAP / V0 + math.pi * math.sqrt(M / K), rel=1e-9)
    assert res["v(m)"][-1] == pytest.approx(V0, rel=1e-9)
    # started compressed by 1 mm, at rest: a half period of contact, leaving at w·δ0
    path = tmp_path / "pre.yaml"
    path.write_text(NET.format(m=M, k=K, b=0.0, side=f"upper: {GAP} m", stop=STOP, v0=0.0)
                    .replace("v(m): 0.0 m/s", "x(m): 0.011 m"))
    net = netsim.load(str(path))
    res = simulate_transient(net, net.analyses["transient"])
    w = math.sqrt(K / M)
    assert res.initial_modes == {"S1": "contact"}
    assert [e["to"] for e in res.events] == ["free"]
    assert res.events[0]["t"] == pytest.approx(math.pi / (2 * w), rel=1e-9)
    assert res["v(m)"][-1] == pytest.approx(-0.001 * w, rel=1e-9)


def test_events_before_the_output_starts(tmp_path):
    """`start` trims the output only: the contact at t_c = 10 ms, before start = 50 ms, is
    found on the detection grid all the same (the closed form's times, 1e-9)."""
    path = tmp_path / "late.yaml"
    path.write_text(NET.format(m=M, k=K, b=0.0, side=f"upper: {GAP} m", stop=STOP, v0=V0)
                    .replace("step: 0.5 ms,", "step: 0.5 ms, start: 50 ms,"))
    net = netsim.load(str(path))
    res = simulate_transient(net, net.analyses["transient"])
    assert res.t[0] == 0.05
    tc = GAP / V0
    assert [e["t"] for e in res.events] == pytest.approx(
        [tc, tc + math.pi * math.sqrt(M / K)], rel=1e-9)
    assert res["v(m)"][-1] == pytest.approx(-V0, rel=1e-9)


def test_given_contact_at_the_boundary(tmp_path):
    """`initial: state(S1): contact` at d = lower exactly (not fixed by the initial values):
    the side d is nearer, held while a 10 N force presses the mass into it. The damped step
    response x = lower − (F/k)·(1 − e^{−σt}(cos ω_d t + σ/ω_d·sin ω_d t)) (closed form,
    σ = b/2m) to 1e-9 of F/k, and no event (the force never pulls)."""
    path = tmp_path / "press.yaml"
    path.write_text("""\
netsim: 1
name: press
domain: translational
elements:
  M1: {type: mass, nodes: [m], m: 1 kg}
  S1: {type: stop, nodes: [m, ground], k: 1e4 N/m, b: 20 N*s/m, lower: -1 mm, upper: 1 mm}
  P1: {type: force_source, nodes: [m, ground], waveform: 10 N}
probes: [x(m)]
analyses:
  transient: {stop: 0.5 s, step: 1 ms, rtol: 1e-10,
              initial: {x(m): -1 mm, state(S1): contact}}
""")
    net = netsim.load(str(path))
    res = simulate_transient(net, net.analyses["transient"])
    assert res.initial_modes == {"S1": "contact"} and res.events == []
    k, b, f, lo = 1e4, 20.0, 10.0, -1e-3
    s = b / 2
    wd = math.sqrt(k - s * s)
    t = res.t
    ref = lo - f / k * (1 - np.exp(-s * t) * (np.cos(wd * t) + s / wd * np.sin(wd * t)))
    assert np.max(np.abs(res["x(m)"] - ref)) <= 1e-9 * f / k
