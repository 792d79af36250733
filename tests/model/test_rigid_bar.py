"""The `rigid_bar` part (components/parts/rigid_bar.yaml, contract extension A2 "Rigid bodies in
the plane"): a bar of mass m and pitch inertia J whose front and rear points sit a and b from the
centre of mass, built from a mass, an inertia and two `rack_pinion` arms.

References, each written here from the bar's mechanics, not from netsim:

- kinematics of a rigid bar (small angles): v(front) = v(cg) + a·w(pitch) and
  v(rear) = v(cg) − b·w(pitch) at every sample, and each arm's moment on the pitch inertia
  tau = −r·f (the transformer's through(b) = −n·through(a)), to 1e-12 of the peak: the arms are
  algebraic constraints, solved exactly at every step, so only rounding may differ;
- a free bar on two ground springs k_f (front) and k_r (rear): K = [[k_f + k_r, k_f·a − k_r·b],
  [k_f·a − k_r·b, k_f·a² + k_r·b²]] on (z, θ), M = diag(m, J); uncoupled when k_f·a = k_r·b
  (bounce ω² = (k_f + k_r)/m, pitch ω² = (k_f·a² + k_r·b²)/J), and otherwise the two roots of
  det(K − ω²M) = 0 by the quadratic formula; netsim's modes to 1e-10 relative.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import netsim
from netsim.analysis.modes import modes
from netsim.model.library import parts

from conftest import run

MASS, INERTIA, A_FRONT, B_REAR = 10.0, 2.0, 0.6, 0.4       # kg, kg·m², m, m


def bar_netlist(kf, kr, extra="", analyses="transient: {stop: 2 s, step: 1 ms, rtol: 1e-9}",
                force="F: {type: force_source, nodes: [ground, f], waveform: {shape: step, value: 10 N}}"):
    """A rigid bar (front f, rear r, centre of mass c, pitch p) on a spring to ground at each end."""
    return f"""
netsim: 1
name: bar
domain: translational
parameters: {{mb: {MASS} kg, Jb: {INERTIA} kg*m^2, la: {A_FRONT} m, lb: {B_REAR} m,
              kf: {kf} N/m, kr: {kr} N/m}}
elements:
  body: {{type: part, part: rigid_bar, ports: {{front: f, rear: r, cg: c, pitch: p}},
          m: mb, J: Jb, a: la, b: lb}}
  KF: {{type: spring, nodes: [f, ground], k: kf}}
  KR: {{type: spring, nodes: [r, ground], k: kr}}
  {force}
  {extra}
analyses:
  {analyses}
probes: [v(f), v(r), v(c), w(p), "f(body.front_arm.a)", "tau(body.front_arm.b)",
         "f(body.rear_arm.a)", "tau(body.rear_arm.b)", f(KF), f(KR)]
"""


def test_part_in_library():
    """The contract's ports, parameters and inner names."""
    spec = parts()["rigid_bar"].spec
    assert list(spec["ports"]) == ["front", "rear", "cg", "pitch"]
    assert set(spec["parameters"]) == {"m", "J", "a", "b"}
    assert list(spec["elements"]) == ["M", "J", "front_arm", "rear_arm"]


def test_expansion():
    """The instance expands into a mass at cg, an inertia at pitch (rotational) and two
    rack_pinion arms [front, cg, pitch, ground] with r = a and [rear, cg, pitch, ground] with
    r = −b; the ports keep the netlist's node names."""
    net = netsim.loads(bar_netlist(1000, 1500), file="bar.yaml")
    el = net.elements
    assert (el["body.M"].etype.name, el["body.M"].value) == ("mass", MASS)
    assert (el["body.J"].etype.name, el["body.J"].value) == ("inertia", INERTIA)
    assert el["body.J"].etype.domain == "rotational"
    assert el["body.front_arm"].etype.name == el["body.rear_arm"].etype.name == "rack_pinion"
    assert el["body.front_arm"].value == A_FRONT and el["body.rear_arm"].value == -B_REAR
    assert tuple(el["body.front_arm"].nodes) == ("f", "c", "p", "ground")
    assert tuple(el["body.rear_arm"].nodes) == ("r", "c", "p", "ground")
    assert net.node_domain["p"] == "rotational"
    assert {net.node_domain[n] for n in ("f", "r", "c")} == {"translational"}


@pytest.fixture(scope="module")
def forced():
    """A coupled bar (k_f·a ≠ k_r·b) with a 10 N step at the front and a damper at the rear:
    bounce and pitch both move."""
    text = bar_netlist(1000, 2500, extra="BR: {type: damper, nodes: [r, ground], b: 30 N*s/m}")
    return netsim.simulate(netsim.loads(text, file="bar.yaml"))


def test_kinematics_exact(forced):
    """v(front) = v(cg) + a·w(pitch), v(rear) = v(cg) − b·w(pitch): 1e-12 of the peak velocity."""
    vf, vr, vc, w = (forced[p] for p in ("v(f)", "v(r)", "v(c)", "w(p)"))
    peak = max(np.abs(vf).max(), np.abs(vr).max(), np.abs(vc).max())
    assert peak > 1e-3 and np.abs(w).max() > 1e-3, "the bar must bounce and pitch"
    assert np.abs(vf - (vc + A_FRONT * w)).max() <= 1e-12 * peak
    assert np.abs(vr - (vc - B_REAR * w)).max() <= 1e-12 * peak


def test_arm_forces(forced):
    """Each arm carries its end's spring force to the centre of mass and its moment r·f to the
    pitch inertia: f(arm.a) = the end's spring force, tau(arm.b) = −r·f(arm.a) (1e-12)."""
    ff, fr = forced["f(body.front_arm.a)"], forced["f(body.rear_arm.a)"]
    tf, tr = forced["tau(body.front_arm.b)"], forced["tau(body.rear_arm.b)"]
    peak = max(np.abs(ff).max(), np.abs(fr).max())
    assert peak > 1.0
    assert np.abs(tf + A_FRONT * ff).max() <= 1e-12 * peak
    assert np.abs(tr - B_REAR * fr).max() <= 1e-12 * peak
    # the front node: the source's 10 N in, the spring KF and the arm out (after the step)
    t = forced.t
    after = t > 0
    assert np.abs((10.0 - forced["f(KF)"] - ff)[after]).max() <= 1e-9 * peak


def closed_form_omegas(kf, kr, m=MASS, J=INERTIA, a=A_FRONT, b=B_REAR):
    """The two undamped natural frequencies (rad/s) of the bar on two springs, ascending:
    det(K − ω²M) = 0 with K = [[kf + kr, c], [c, kf a² + kr b²]], c = kf a − kr b, M = diag(m, J)."""
    p, q, c = (kf + kr) / m, (kf * a * a + kr * b * b) / J, kf * a - kr * b
    mid, half = (p + q) / 2, math.sqrt(((p - q) / 2) ** 2 + c * c / (m * J))
    return sorted([math.sqrt(mid - half), math.sqrt(mid + half)])


def bar_modes(kf, kr):
    net = netsim.loads(bar_netlist(kf, kr, analyses="modes:", force=""), file="bar.yaml")
    found = modes(net)
    assert all(md.kind == "undamped" and md.multiplicity == 1 for md in found)
    return sorted(md.natural_frequency for md in found)


def test_uncoupled_bounce_and_pitch():
    """k_f·a = k_r·b (1000·0.6 = 1500·0.4): bounce √((k_f + k_r)/m) = √250 rad/s and pitch
    √((k_f·a² + k_r·b²)/J) = √300 rad/s, 1e-10 relative."""
    kf, kr = 1000.0, 1500.0
    assert kf * A_FRONT == pytest.approx(kr * B_REAR, rel=1e-15)
    bounce = math.sqrt((kf + kr) / MASS)
    pitch = math.sqrt((kf * A_FRONT ** 2 + kr * B_REAR ** 2) / INERTIA)
    got = bar_modes(kf, kr)
    assert got == pytest.approx(sorted([bounce, pitch]), rel=1e-10)


@pytest.mark.parametrize("kf, kr", [(1000.0, 2500.0), (4000.0, 500.0)])
def test_coupled_bounce_and_pitch(kf, kr):
    """k_f·a ≠ k_r·b: the two roots of det(K − ω²M) = 0, 1e-10 relative."""
    assert bar_modes(kf, kr) == pytest.approx(closed_form_omegas(kf, kr), rel=1e-10)


def test_free_bounce_transient():
    """Uncoupled bar started with v(c) = 0.1 m/s and no pitch: pure bounce, v(c) = v0·cos(ωt)
    with ω = √((k_f + k_r)/m), and w(pitch) stays 0 (1e-7 of the peak; rtol 1e-9)."""
    text = bar_netlist(1000, 1500, force="",
                       analyses="transient: {stop: 1 s, step: 1 ms, rtol: 1e-10, initial: {v(c): 0.1 m/s}}")
    res = netsim.simulate(netsim.loads(text, file="bar.yaml"))
    om = math.sqrt(2500.0 / MASS)
    ref = 0.1 * np.cos(om * res.t)
    assert np.abs(res["v(c)"] - ref).max() <= 1e-7 * 0.1
    assert np.abs(res["w(p)"]).max() <= 1e-7 * 0.1 / A_FRONT


def test_pitch_port_on_a_translational_node(tmp_path):
    """The pitch port joined to a translational node: exit 2, the domains named."""
    path = tmp_path / "bad.yaml"
    path.write_text(bar_netlist(1000, 1500).replace("pitch: p}", "pitch: c}"))
    status, _out, err = run(["check", path])
    assert status == 2
    assert "translational" in err and "rotational" in err and "error:" in err


def test_pitch_port_on_ground_blames_the_instance(tmp_path):
    """The pitch port joined to ground shorts the inertia: exit 2 at the instance's `pitch:`
    entry (not inside the part file), naming the port."""
    text = bar_netlist(1000, 1500).replace("pitch: p}", "pitch: ground}")
    path = tmp_path / "grounded.yaml"
    path.write_text(text)
    status, _out, err = run(["check", path])
    assert status == 2
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "pitch: ground" in s)
    col = text.splitlines()[line - 1].index("ground}") + 1
    assert err.startswith(f"{path}:{line}:{col}: error:"), err
    assert "body.J" in err and "port 'pitch'" in err
