"""Hardening 1: stiff or small elements must never be dropped (a scale-free reduction).

An LC tank of 1 pF ∥ 1 mH printed zeros; so did 1 kg on 1e10 N/m and an RC of 0.1 pF.
References: the closed forms cos(ω t), sin(ω t)/ω and 1 − exp(−t/RC), written here. Each
probe within 10·rtol of its peak (rtol 1e-6; the promise is "of the order of rtol").
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import netsim

RTOL = 1e-6


def _err(res, probe, ref):
    return float(np.abs(res[probe] - ref).max() / np.abs(ref).max())


@pytest.mark.parametrize("C", [10.0 ** e for e in range(-12, 1)])
def test_lc_tank_over_twelve_decades_of_capacitance(C):
    L = 1e-3
    w = 1 / math.sqrt(L * C)
    period = 2 * math.pi / w
    net = netsim.loads(f"""netsim: 1
name: lc
domain: electrical
elements:
  C: {{type: capacitor, nodes: [a, ground], C: {C!r}}}
  L: {{type: inductor, nodes: [a, ground], L: {L!r}}}
analyses:
  transient: {{stop: {10 * period!r}, step: {period / 50!r}, initial: {{v(a): 1 V}}}}
probes: [v(a), i(L)]
""")
    res = netsim.simulate(net)
    assert _err(res, "v(a)", np.cos(w * res.t)) < 10 * RTOL
    assert _err(res, "i(L)", math.sqrt(C / L) * np.sin(w * res.t)) < 10 * RTOL


def _sdof(m, k, method="auto"):
    w = math.sqrt(k / m)
    period = 2 * math.pi / w
    return netsim.loads(f"""netsim: 1
name: sdof
domain: translational
elements:
  M: {{type: mass, nodes: [x], m: {m!r}}}
  K: {{type: spring, nodes: [x, ground], k: {k!r}}}
analyses:
  transient: {{stop: {5 * period!r}, step: {period / 50!r}, method: {method},
              initial: {{v(x): 1 m/s}}}}
probes: [v(x), f(K)]
"""), w


@pytest.mark.parametrize("k", [10.0 ** e for e in range(0, 16)])
def test_mass_on_a_spring_from_1_to_1e15_newtons_per_metre(k):
    net, w = _sdof(1.0, k)
    res = netsim.simulate(net)
    assert _err(res, "v(x)", np.cos(w * res.t)) < 10 * RTOL
    assert _err(res, "f(K)", (k / w) * np.sin(w * res.t)) < 10 * RTOL


@pytest.mark.parametrize("method", ["auto", "dop853", "radau", "bdf", "radau5", "trapezoid"])
def test_a_nanogram_on_1e15_under_every_method(method):
    net, w = _sdof(1e-9, 1e15, method)
    res = netsim.simulate(net)
    tol = 10 * RTOL if method != "trapezoid" else 1e-4   # second order, kept for comparison
    assert _err(res, "v(x)", np.cos(w * res.t)) < tol


@pytest.mark.parametrize("C", [1e-13, 1e-9, 1e-3])
def test_rc_step_with_a_tiny_capacitor(C):
    R = 1e3
    tau = R * C
    net = netsim.loads(f"""netsim: 1
name: rc
domain: electrical
elements:
  V: {{type: voltage_source, nodes: [in, ground], waveform: 1}}
  R: {{type: resistor, nodes: [in, out], R: {R!r}}}
  C: {{type: capacitor, nodes: [out, ground], C: {C!r}}}
analyses:
  transient: {{stop: {8 * tau!r}, step: {tau / 20!r}}}
probes: [v(out), i(C)]
""")
    res = netsim.simulate(net)
    assert _err(res, "v(out)", 1 - np.exp(-res.t / tau)) < 10 * RTOL
    assert _err(res, "i(C)", np.exp(-res.t / tau) / R) < 10 * RTOL
