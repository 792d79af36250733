"""Coulomb friction (B2): a mass on a belt, stick–slip, against the analytic switching times.

A mass m on a spring k to ground rides a belt moving at v_b; friction F_c (sliding),
F_s ≥ F_c (breakaway) acts between them. From rest at x = 0 it slides (v_rel = −v_b) with
the belt pulling it by F_c: x = (F_c/k)(1 − cos ωt), until v = v_b at sin ωt₁ = m·ω·v_b/F_c
(the first branch of asin, with ω·t₁ < π/2 when the spring force k·x₁ stays below F_s at
t₁); stuck, x grows at v_b until k·x = F_s (t₂); then it slides back about x_e = F_c/k:
with u₀ = (F_s − F_c)/k and w₀ = v_b/ω, for ω·Δ = 2π − 2·atan2(u₀, w₀), until v = v_b
again at x = 2·x_e − F_s/k, where the holding force k·x ≤ F_s keeps it stuck; stuck again
for 2·(F_s − F_c)/(k·v_b) — the limit cycle. The reference is that closed form (written
here). Tolerance: each switching time to 1e-9 of the limit cycle's period.
"""
from __future__ import annotations

import math

import pytest

import netsim
from netsim.engine.transient import simulate_transient

M, K, FC, FS, VB = 1.0, 100.0, 1.0, 1.5, 0.05

NET = f"""\
netsim: 1
name: belt
domain: translational
elements:
  M1: {{type: mass, nodes: [m], m: {M} kg}}
  K1: {{type: spring, nodes: [m, ground], k: {K} N/m}}
  F1: {{type: friction, nodes: [m, belt], coulomb: {FC} N, static: {FS} N}}
  VB: {{type: velocity_source, nodes: [belt, ground], waveform: {VB} m/s}}
probes: [v(m), x(m), f(F1)]
analyses:
  transient: {{stop: 4 s, step: 5 ms, rtol: 1e-9}}
"""


def analytic(t_stop):
    """The switching times and the modes entered, from the closed form."""
    w = math.sqrt(K / M)
    t1 = math.asin(M * w * VB / FC) / w
    x1 = FC / K * (1 - math.cos(w * t1))
    out = [(t1, "stuck")]
    t = t1 + (FS / K - x1) / VB
    u0, w0 = (FS - FC) / K, VB / w
    slip = (2 * math.pi - 2 * math.atan2(u0, w0)) / w
    stick = 2 * (FS - FC) / (K * VB)
    while t < t_stop:
        out.append((t, "sliding"))
        t += slip
        if t < t_stop:
            out.append((t, "stuck"))
        t += stick
    return out, slip + stick


def test_stick_slip_on_a_belt(tmp_path):
    path = tmp_path / "belt.yaml"
    path.write_text(NET)
    net = netsim.load(str(path))
    tr = net.analyses["transient"]
    res = simulate_transient(net, tr)
    ref, period = analytic(tr.stop)
    assert res.initial_modes == {"F1": "sliding"}
    assert [e["to"] for e in res.events] == [m for _, m in ref]
    worst = max(abs(e["t"] - t) for e, (t, _) in zip(res.events, ref))
    assert worst <= 1e-9 * period, worst
    # stuck: the mass moves with the belt, and the holding force stays within ±F_s
    stuck = [(a["t"], b["t"]) for a, b in zip(res.events, res.events[1:]) if a["to"] == "stuck"]
    for a, b in stuck:
        sel = (res.t > a) & (res.t < b)
        assert abs(res["v(m)"][sel] - VB).max() <= 1e-9 * VB
        assert abs(res["f(F1)"][sel]).max() <= FS * (1 + 1e-9)


def test_starts_stuck_at_zero_slip(tmp_path):
    """At v_rel = 0 (the mass started at the belt's speed) it starts stuck, and breaks away
    once k·x reaches F_s: at t = F_s/(k·v_b)."""
    path = tmp_path / "belt0.yaml"
    path.write_text(NET.replace("rtol: 1e-9}", f"rtol: 1e-9, initial: {{v(m): {VB} m/s}}}}"))
    net = netsim.load(str(path))
    res = simulate_transient(net, net.analyses["transient"])
    assert res.initial_modes == {"F1": "stuck"}
    first = res.events[0]
    assert (first["from"], first["to"]) == ("stuck", "sliding")
    assert first["t"] == pytest.approx(FS / (K * VB), rel=1e-9)


def test_initial_state_given(tmp_path):
    """`initial: state(F1): stuck` on a mass that moves relative to the belt: the contract's
    word wins at t = 0 (the mass is taken to the belt's speed, a constraint: its momentum
    is not kept), and it breaks away when k·x reaches F_s, at t = F_s/(k·v_b)."""
    path = tmp_path / "belt1.yaml"
    path.write_text(NET.replace("rtol: 1e-9}", "rtol: 1e-9, initial: {state(F1): stuck}}"))
    net = netsim.load(str(path))
    res = simulate_transient(net, net.analyses["transient"])
    assert res.initial_modes == {"F1": "stuck"}
    assert res["v(m)"][0] == pytest.approx(VB, rel=1e-12)
    assert (res.events[0]["from"], res.events[0]["to"]) == ("stuck", "sliding")
    assert res.events[0]["t"] == pytest.approx(FS / (K * VB), rel=1e-9)


def test_stuck_across_a_velocity_source_is_named(tmp_path):
    """A friction directly across the belt's velocity source: stuck, it closes a loop of
    across sources; the message names the elements, the mode and the time (exit 3)."""
    from conftest import run

    text = NET.replace("F1: {type: friction, nodes: [m, belt]",
                       "F1: {type: friction, nodes: [belt, ground]")
    path = tmp_path / "loop.yaml"
    path.write_text(text.replace("rtol: 1e-9}", "rtol: 1e-9, initial: {state(F1): stuck}}"))
    status, out, err = run(["run", path, "--out", tmp_path])
    assert status == 3, (out, err)
    assert "at t = 0 s" in err and "F1 stuck" in err and "VB" in err


PUSH = """\
netsim: 1
name: push
domain: translational
elements:
  M1: {{type: mass, nodes: [m], m: 2 kg}}
  F1: {{type: friction, nodes: [m, ground], coulomb: 3 N, static: 4 N}}
  P1: {{type: force_source, nodes: [ground, m], waveform: {f0} N}}
probes: [v(m), f(F1)]
analyses:
  transient: {{stop: 2 s, step: 10 ms, rtol: 1e-10, initial: {{v(m): 1 m/s}}}}
"""


@pytest.mark.parametrize("f0", [-2.0, -5.0])
def test_sliding_ends_stuck_or_reverses(tmp_path, f0):
    """A mass sliding at 1 m/s against a constant force f0 (< 0): it decelerates at
    (F_c − f0)/m to rest at t₀ = m·v0/(F_c − f0); there the holding force −f0 is within
    F_s = 4 N (f0 = −2 N: it sticks, v = 0 after) or not (f0 = −5 N: it slides on the other
    way at (f0 + F_c)/m, with no stuck mode in between: no event, the word stays sliding).
    Reference: that closed form; v(m) to 1e-9 of v0, t₀ to 1e-9."""
    path = tmp_path / "push.yaml"
    path.write_text(PUSH.format(f0=f0))
    net = netsim.load(str(path))
    res = simulate_transient(net, net.analyses["transient"])
    m, fc, v0 = 2.0, 3.0, 1.0
    t0 = m * v0 / (fc - f0)
    t = res.t
    after = 0.0 if abs(f0) <= 4.0 else (f0 + fc) / m
    ref = (v0 + (f0 - fc) / m * t) * (t < t0) + after * (t - t0) * (t >= t0)
    assert abs(res["v(m)"] - ref).max() <= 1e-9 * v0
    if abs(f0) <= 4.0:
        assert res.events == [{"t": pytest.approx(t0, rel=1e-9), "element": "F1",
                               "from": "sliding", "to": "stuck"}]
        assert res["f(F1)"][t > t0] == pytest.approx(f0, rel=1e-12)   # its through holds f0
    else:
        assert res.events == []


def test_behind_a_lever_starts_sliding(tmp_path):
    """A friction on the far end of a lever driven at 0.1 m/s: stuck, it would fight the
    source through the lever (that mode is singular, and so would the whole network be to
    the pencil check of the default modes); it starts sliding, as v_rel = 0.1/n ≠ 0 says:
    v(b) = 0.05 m/s, its force F_c = 1 N (exact: 1e-12)."""
    path = tmp_path / "lever.yaml"
    path.write_text("""\
netsim: 1
name: lever
domain: translational
elements:
  VB: {type: velocity_source, nodes: [a, ground], waveform: 0.1 m/s}
  L1: {type: lever, nodes: [a, ground, b, ground], n: 2}
  F1: {type: friction, nodes: [b, ground], coulomb: 1 N}
probes: [v(b), f(F1)]
analyses:
  transient: {stop: 10 ms, step: 1 ms}
""")
    net = netsim.load(str(path))
    res = simulate_transient(net, net.analyses["transient"])
    assert res.initial_modes == {"F1": "sliding"} and res.events == []
    assert res["v(b)"] == pytest.approx(0.05, rel=1e-12)
    assert res["f(F1)"] == pytest.approx(1.0, rel=1e-12)
