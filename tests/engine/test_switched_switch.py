"""Time switches (B2): an RC charged through a switch, against its closed form.

A 1 V source charges C through R and a switch: closed, v(c) = 1 − e^{−t/RC}; open
(r_off = ∞), v(c) holds. The switch's changes are breakpoints of its waveform (a step: at
its time exactly) or the instants where a smooth waveform crosses 0.5 (a sine of 100 Hz:
closed from ωt = π/6 to 5π/6 of each period), reported as events. Reference: that closed
form, written here. Tolerances: v(c) to 1e-9 of its peak, event times to 1e-12 s (they
are the waveform's own times).
"""
from __future__ import annotations

import math

import numpy as np

import netsim
from netsim.engine.transient import simulate_transient

R, C = 1000.0, 1e-6
TAU = R * C

NET = """\
netsim: 1
name: rcsw
domain: electrical
elements:
  V1: {{type: voltage_source, nodes: [a, ground], waveform: 1 V}}
  S1: {{type: switch, nodes: [a, b], closed: {closed}}}
  R1: {{type: resistor, nodes: [b, c], R: {R} ohm}}
  C1: {{type: capacitor, nodes: [c, ground], C: {C} F}}
probes: [v(c), f(S1)]
analyses:
  transient: {{stop: {stop} s, step: 10 us, rtol: 1e-10}}
"""


def run(tmp_path, closed, stop):
    path = tmp_path / "rcsw.yaml"
    path.write_text(NET.format(closed=closed, R=R, C=C, stop=stop))
    net = netsim.load(str(path))
    return simulate_transient(net, net.analyses["transient"])


def test_switch_opens(tmp_path):
    t_open = 2e-3
    res = run(tmp_path, f"{{shape: step, at: {t_open} s, initial: 1, value: 0}}", 5e-3)
    assert res.initial_modes == {"S1": "closed"}
    assert res.events == [{"t": t_open, "element": "S1", "from": "closed", "to": "open"}]
    t = res.t
    ref = 1 - np.exp(-np.minimum(t, t_open) / TAU)
    assert np.max(np.abs(res["v(c)"] - ref)) <= 1e-9
    assert np.max(np.abs(res["f(S1)"] - np.where(t < t_open, np.exp(-t / TAU) / R, 0))) <= 1e-9 / R


def test_switch_by_a_smooth_waveform(tmp_path):
    f = 100.0
    res = run(tmp_path, f"{{shape: sine, amplitude: 1, frequency: {f} Hz}}", 0.02)
    w = 2 * math.pi * f
    on = [(math.pi / 6 + 2 * math.pi * k) / w for k in range(2)]
    off = [(5 * math.pi / 6 + 2 * math.pi * k) / w for k in range(2)]
    want = sorted([(t, "closed") for t in on] + [(t, "open") for t in off])
    assert res.initial_modes == {"S1": "open"}
    assert [e["to"] for e in res.events] == [m for _, m in want]
    assert max(abs(e["t"] - t) for e, (t, _) in zip(res.events, want)) <= 1e-12
    # v(c): charges while closed, holds while open
    vc = 0.0
    level = {}
    for (ta, _), (tb, _) in zip(want[::2], want[1::2]):
        vc = 1 - (1 - vc) * math.exp(-(tb - ta) / TAU)
        level[(ta, tb)] = vc
    ref = np.zeros_like(res.t)
    vc = 0.0
    for (ta, tb), after in level.items():
        sel = (res.t >= ta) & (res.t < tb)
        ref[sel] = 1 - (1 - vc) * np.exp(-(res.t[sel] - ta) / TAU)
        ref[res.t >= tb] = after
        vc = after
    assert np.max(np.abs(res["v(c)"] - ref)) <= 1e-9
