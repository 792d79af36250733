"""Ideal diodes (B2): half-wave rectifiers against their piecewise closed forms.

A sine source V·sin(ωt) (f = 50 Hz), an ideal diode (r_on = 0, r_off = ∞, knee vf) and a
load R. Without a capacitor the load sees max(0, V·sin ωt − vf): on from asin(vf/V)/ω to
(π − asin(vf/V))/ω each period. With a smoothing capacitor C across R (vf = 0): on, the
output follows the source and the diode's current C·V·ω·cos ωt + V·sin ωt/R falls to 0 at
ω·t_off = π − atan(ωRC); off, it decays, v = V·sin(ω·t_off)·e^{−(t − t_off)/RC}, until the
source catches up with it (t_on: found here by brentq on that closed form, written apart
from netsim). Tolerances: every probe to 1e-9 of the peak V, every event time to 1e-9 ×
stop (the contract's promise).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import netsim
from netsim.engine.transient import simulate_transient

V, F, R, C = 10.0, 50.0, 1000.0, 100e-6
W = 2 * math.pi * F
STOP = 0.1

NET = """\
netsim: 1
name: rect
domain: electrical
elements:
  VS: {{type: voltage_source, nodes: [a, ground],
        waveform: {{shape: sine, amplitude: {V} V, frequency: {F} Hz}}}}
  D1: {{type: diode, nodes: [a, o], vf: {vf} V}}
  RL: {{type: resistor, nodes: [o, ground], R: {R} ohm}}
{cap}probes: [v(o), f(D1)]
analyses:
  transient: {{stop: {stop} s, step: 0.1 ms, rtol: 1e-10}}
"""


def load(tmp_path, vf=0.0, cap=""):
    path = tmp_path / "rect.yaml"
    path.write_text(NET.format(V=V, F=F, R=R, vf=vf, cap=cap, stop=STOP))
    return netsim.load(str(path))


@pytest.mark.parametrize("vf", [0.0, 0.7])
def test_half_wave(tmp_path, vf):
    net = load(tmp_path, vf)
    res = simulate_transient(net, net.analyses["transient"])
    ref = np.maximum(0.0, V * np.sin(W * res.t) - vf)
    assert np.max(np.abs(res["v(o)"] - ref)) <= 1e-9 * V
    assert np.max(np.abs(res["f(D1)"] - ref / R)) <= 1e-9 * V / R
    a = math.asin(vf / V) / W
    on = [a + k / F for k in range(5)]
    off = [0.5 / F - a + k / F for k in range(5)]
    want = sorted([(t, "on") for t in on[1:] if vf == 0] + [(t, "on") for t in on if vf > 0]
                  + [(t, "off") for t in off])
    want = [p for p in want if p[0] < STOP * (1 - 1e-12)]
    assert res.initial_modes == {"D1": "on" if vf == 0 else "off"}
    assert [e["to"] for e in res.events] == [m for _, m in want]
    assert max(abs(e["t"] - t) for e, (t, _) in zip(res.events, want)) <= 1e-9 * STOP


def smoothed_reference(t_stop):
    """The capacitor-smoothed rectifier's events [(t, mode)] and its output v(t)."""
    tau = R * C
    events, pieces = [], []       # pieces: (t_from, t_to, kind, t_off)
    t_on = 0.0
    k = 0
    while True:
        t_off = (math.pi - math.atan(W * R * C)) / W + k / F
        pieces.append((t_on, t_off, "on", None))
        events.append((t_off, "off"))
        v_off = V * math.sin(W * t_off)

        def gap(t, t_off=t_off, v_off=v_off):
            return V * math.sin(W * t) - v_off * math.exp(-(t - t_off) / tau)
        # the source catches up on its rising flank of the next period
        lo = (k + 1) / F - 0.25 / F
        t_on = brentq(gap, lo, (k + 1) / F + 0.25 / F, xtol=1e-15)
        pieces.append((t_off, t_on, "off", (t_off, v_off)))
        events.append((t_on, "on"))
        k += 1
        if t_on > t_stop:
            break

    def v(t):
        out = np.empty_like(t)
        for a, b, kind, p in pieces:
            sel = (t >= a) & (t < b)
            out[sel] = V * np.sin(W * t[sel]) if kind == "on" else \
                p[1] * np.exp(-(t[sel] - p[0]) / tau)
        return out
    return [e for e in events if e[0] < t_stop], v


def test_smoothing_capacitor(tmp_path):
    net = load(tmp_path, 0.0, f"  C1: {{type: capacitor, nodes: [o, ground], C: {C} F}}\n")
    res = simulate_transient(net, net.analyses["transient"])
    events, v = smoothed_reference(STOP)
    assert [e["to"] for e in res.events] == [m for _, m in events]
    assert max(abs(e["t"] - t) for e, (t, _) in zip(res.events, events)) <= 1e-9 * STOP
    assert np.max(np.abs(res["v(o)"] - v(res.t))) <= 1e-9 * V


def test_behind_a_transformer(tmp_path):
    """A coupler and a switched element together (the pencil of the default modes is not
    what decides: each mode is checked as it is built): an ideal transformer v(a) = n·v(s),
    n = 0.5, then the half-wave rectifier: v(o) = max(0, V·sin(ωt)/n), to 1e-9 of its peak."""
    text = NET.format(V=V, F=F, R=R, vf=0.0, cap="", stop=STOP)
    text = text.replace("  D1: {type: diode, nodes: [a, o], vf: 0.0 V}",
                        "  T1: {type: transformer, nodes: [a, ground, s, ground], n: 0.5}\n"
                        "  D1: {type: diode, nodes: [s, o]}")
    path = tmp_path / "xfmr.yaml"
    path.write_text(text)
    net = netsim.load(str(path))
    res = simulate_transient(net, net.analyses["transient"])
    ref = np.maximum(0.0, 2 * V * np.sin(W * res.t))
    assert np.max(np.abs(res["v(o)"] - ref)) <= 1e-9 * 2 * V
    assert [e["to"] for e in res.events][:3] == ["off", "on", "off"]


def test_release_tangent_to_zero_is_no_chatter():
    """A smoothing capacitor's diode releases where its off-mode voltage touches zero (a
    double zero: value and rate 0, then falling): at every output step the diode stays off
    (at step 0.05 ms this once read as chattering, exit 3). Reference: the half-wave
    example's own events, at step 0.1 ms."""
    from pathlib import Path

    import netsim

    path = Path(__file__).resolve().parents[2] / "netlists" / "examples" / "half_wave_rectifier.yaml"
    text = path.read_text()
    runs = []
    for step in ("0.1 ms", "0.05 ms", "0.025 ms"):
        net = netsim.loads(text.replace("step: 0.1 ms", f"step: {step}"), str(path))
        runs.append(netsim.simulate(net).events)
    for events in runs[1:]:
        assert [(e["element"], e["to"]) for e in events] == [(e["element"], e["to"]) for e in runs[0]]
        assert max(abs(a["t"] - b["t"]) for a, b in zip(events, runs[0])) < 1e-12
