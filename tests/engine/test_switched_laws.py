"""Switched elements with laws in one network (B1 with B2): each mode marched by Newton
(engine.switched.law_config), events located on that solution.

References: (1) the same network with the law's linear twin, run by the exact switched
engine (exponential per mode): a law that is linear in value but written as a law
(`k*x + 0 N/m^3*x^3`) must give the same events and probes to the run's rtol; (2) a
hardening spring and a stop, against scipy's solve_ivp with its event location written
here (the piecewise ODE of the mass), rtol 1e-12.
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from netsim.engine.transient import simulate_transient
from netsim.model.netlist import loads

NET = """
netsim: 1
name: stoplaw
domain: translational
parameters: {{m: 1 kg, k: 100 N/m, k3: {k3} N/m^3, ks: 1e4 N/m}}
elements:
  M: {{type: mass, nodes: [a], m: m}}
  K: {{type: spring, nodes: [a, ground], {law}}}
  S: {{type: stop, nodes: [a, ground], k: ks, upper: 5 mm}}
analyses:
  transient: {{stop: 0.45 s, step: 1 ms, rtol: {rtol}, initial: {{v(a): 0.5 m/s}}}}
probes: [x(a), v(a), f(S), f(K)]
"""


def _run(**kw):
    net = loads(NET.format(**kw))
    return simulate_transient(net, net.analyses["transient"])


def test_law_with_stop_equals_its_linear_twin():
    """Events to 1e-10 s and probes to 10·rtol of peak against the exact linear run."""
    lin = _run(k3=0, law="k: k", rtol=1e-8)
    law = _run(k3=0, law="force: k*x + k3*x^3", rtol=1e-8)
    assert lin.method.startswith("exponential") and law.method.startswith("radau5-newton")
    assert [(e["element"], e["to"]) for e in law.events] == [(e["element"], e["to"]) for e in lin.events]
    assert len(law.events) == 4
    for a, b in zip(law.events, lin.events):
        assert abs(a["t"] - b["t"]) < 1e-10
    peak = np.max(np.abs(lin.values), axis=1)
    assert np.all(np.max(np.abs(law.values - lin.values), axis=1) <= 1e-7 * peak)


def test_hardening_spring_into_a_stop_against_solve_ivp():
    """m·ẍ = −(k·x + k3·x³) − ks·(x − upper)⁺: contact times from solve_ivp's events."""
    k, k3, ks, up = 100.0, 2e6, 1e4, 5e-3
    res = _run(k3=k3, law="force: k*x + k3*x^3", rtol=1e-9)

    def free(t, y):
        return [y[1], -(k * y[0] + k3 * y[0] ** 3)]

    def contact(t, y):
        return [y[1], -(k * y[0] + k3 * y[0] ** 3) - ks * (y[0] - up)]

    def hit(t, y):
        return y[0] - up

    t, y, mode, times = 0.0, [0.0, 0.5], "free", []
    while t < 0.45:
        rhs = free if mode == "free" else contact
        hit.terminal, hit.direction = True, (1 if mode == "free" else -1)
        sol = solve_ivp(rhs, (t, 0.45), y, method="DOP853", rtol=1e-12, atol=1e-15, events=hit)
        if not sol.t_events[0].size:
            break
        t, y = float(sol.t_events[0][0]), sol.y_events[0][0]
        times.append(t)
        mode = "contact" if mode == "free" else "free"
    got = [e["t"] for e in res.events]
    assert len(got) == len(times) >= 2
    assert np.max(np.abs(np.array(got) - times)) < 1e-9 * 0.45
