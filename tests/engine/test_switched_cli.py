"""Switched networks on the command line (B2): events in `run --json`, the summary's counts,
chattering refused with exit 3 naming the element, a mode that leaves a node floating
named with its time, and what `check` accepts.

References: the bump stop's closed-form contact times (t_c = gap/v0 and t_c + π·sqrt(m/k),
written here) to 1e-9 relative in the JSON; for the chattering friction, the contract's
bound (10⁵ mode changes per second of simulated time): a stick–slip at ω = 10⁶ rad/s
(k = 10⁶ N/m, m = 1 mg) sticks for 2·(F_s − F_c)/(k·v_b) = 2 µs and slips for about
2π/ω: about 2.5·10⁵ changes a second.
"""
from __future__ import annotations

import json
import math

import pytest

from conftest import run

STOP_NET = """\
netsim: 1
name: bump
domain: translational
elements:
  M1: {type: mass, nodes: [m], m: 2 kg}
  S1: {type: stop, nodes: [m, ground], k: 8000 N/m, upper: 10 mm}
probes: [v(m)]
analyses:
  transient: {stop: 0.1 s, step: 1 ms, initial: {v(m): 1 m/s}}
"""

CHATTER_NET = """\
netsim: 1
name: chatter
domain: translational
elements:
  M1: {type: mass, nodes: [m], m: 1 mg}
  K1: {type: spring, nodes: [m, ground], k: 1e6 N/m}
  F1: {type: friction, nodes: [m, belt], coulomb: 1 N, static: 1.1 N}
  VB: {type: velocity_source, nodes: [belt, ground], waveform: 0.1 m/s}
probes: [v(m)]
analyses:
  transient: {stop: 1 ms, step: 10 us}
"""

BRIDGE_NET = """\
netsim: 1
name: bridge
domain: electrical
elements:
  VS: {type: voltage_source, nodes: [a, ground],
       waveform: {shape: sine, amplitude: 10 V, frequency: 50 Hz}}
  D1: {type: diode, nodes: [a, p]}
  D2: {type: diode, nodes: [ground, p]}
  D3: {type: diode, nodes: [n, a]}
  D4: {type: diode, nodes: [n, ground]}
  RL: {type: resistor, nodes: [p, n], R: 1 kohm}
probes: ["v(p,n)"]
analyses:
  transient: {stop: 40 ms, step: 0.1 ms}
"""


def write(tmp_path, text, name):
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return path


def test_events_in_run_json(tmp_path):
    path = write(tmp_path, STOP_NET, "bump")
    status, out, err = run(["run", path, "--json", "--out", tmp_path])
    assert status == 0, err
    tr = json.loads(out)["analyses"]["transient"]
    assert tr["initial_modes"] == {"S1": "free"}
    ev = tr["events"]
    assert [(e["element"], e["from"], e["to"]) for e in ev] == [
        ("S1", "free", "contact"), ("S1", "contact", "free")]
    assert ev[0]["t"] == pytest.approx(0.01, rel=1e-9)
    assert ev[1]["t"] == pytest.approx(0.01 + math.pi * math.sqrt(2 / 8000), rel=1e-9)
    assert tr["method"].startswith("exponential, switched")
    status, out, err = run(["run", path, "--out", tmp_path])
    assert status == 0, err
    assert "events (mode changes after t = 0): S1 2" in out


def test_chattering_refused(tmp_path):
    status, out, err = run(["run", write(tmp_path, CHATTER_NET, "chatter"), "--out", tmp_path])
    assert status == 3, (out, err)
    assert "F1 chatters" in err and "per second of simulated time" in err
    assert "Traceback" not in err


def test_bridge_with_a_floating_node(tmp_path):
    """Every diode of the bridge blocks at t = 0 (an ideal diode, r_off = ∞): the load's
    nodes float. The message names the elements, their modes, the nodes and the time."""
    status, out, err = run(["run", write(tmp_path, BRIDGE_NET, "bridge"), "--out", tmp_path])
    assert status == 3, (out, err)
    assert "at t = 0 s" in err
    for name in ("D1 off", "D2 off", "D3 off", "D4 off"):
        assert name in err
    assert "'p'" in err or "'n'" in err
    # with a finite r_off every mode is solvable: a full-wave rectifier, |v| on the load
    text = BRIDGE_NET.replace("nodes: [a, p]}", "nodes: [a, p], r_off: 1e12 ohm}")
    for d in ("[ground, p]}", "[n, a]}", "[n, ground]}"):
        text = text.replace(f"nodes: {d}", f"nodes: {d[:-1]}, r_off: 1e12 ohm}}")
    status, out, err = run(["run", write(tmp_path, text, "bridge2"), "--json", "--out", tmp_path])
    assert status == 0, err
    tr = json.loads(out)["analyses"]["transient"]
    peak = tr["probes"]["v(p,n)"]
    assert peak["max"] == pytest.approx(10.0, rel=1e-9)
    assert peak["min"] >= -1e-9 * 10
    # each diode turns on and off once a period (the D1/D4 pair, then D2/D3)
    counts = {}
    for e in tr["events"]:
        counts[e["element"]] = counts.get(e["element"], 0) + 1
    assert set(counts) == {"D1", "D2", "D3", "D4"}


def test_check_accepts_switched(tmp_path):
    status, out, err = run(["check", write(tmp_path, STOP_NET, "bump")])
    assert status == 0, err


def test_other_methods_refused(tmp_path):
    """Only `auto` integrates switched elements (exactly per mode, events located): another
    method is an input error at the analysis (exit 2, FILE:LINE:COL)."""
    text = STOP_NET.replace("step: 1 ms,", "step: 1 ms, method: radau5,")
    status, out, err = run(["run", write(tmp_path, text, "m"), "--out", tmp_path])
    assert status == 2, (out, err)
    assert "m.yaml:" in err and "method radau5 cannot integrate switched elements" in err
    assert "use method auto" in err
