"""Transient runs of networks with laws (extension B1), each against a reference written
here: the network's own ODE, hand-derived, integrated by scipy's solve_ivp at rtol 1e-12
(independent of netsim's assembly and of its integrator).

The tolerance of each comparison is the netlist's rtol (the contract's promise: each probe's
error of the order of rtol × its peak), measured as max |netsim − reference| / peak.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from netsim.engine.transient import simulate_transient
from netsim.errors import InputError, SimulationError
from netsim.model.netlist import loads


def _run(text):
    net = loads(text)
    return simulate_transient(net, net.analyses["transient"])


def _rel(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def _ref(rhs, t, y0, method="DOP853"):
    sol = solve_ivp(rhs, (0.0, t[-1]), y0, method=method, rtol=1e-12, atol=1e-15, t_eval=t)
    assert sol.success
    return sol.y


DUFFING = """
netsim: 1
name: duffing
domain: translational
parameters: {{m: 1 kg, k: 100 N/m, k3: 5e4 N/m^3, b: 0.5 N*s/m}}
elements:
  M: {{type: mass, nodes: [a], m: m}}
  K: {{type: spring, nodes: [a, ground], force: k*x + k3*x^3}}
  B: {{type: damper, nodes: [a, ground], b: b}}
  F: {{type: force_source, nodes: [ground, a], waveform: {{shape: sine, amplitude: 20 N, frequency: 2 Hz}}}}
analyses:
  transient: {{stop: {stop} s, step: 1 ms, rtol: {rtol}}}
probes: [x(a), v(a), f(K), a(a)]
"""


def test_duffing_against_its_ode():
    """m·ẍ + b·ẋ + k·x + k3·x³ = F(t): every probe within rtol (1e-8) of its peak."""
    res = _run(DUFFING.format(stop=2, rtol=1e-8))
    assert res.method.startswith("radau5-newton")

    def rhs(t, y):
        x, v = y
        return [v, 20 * np.sin(4 * np.pi * t) - 100 * x - 5e4 * x ** 3 - 0.5 * v]

    x, v = _ref(rhs, res.t, [0.0, 0.0])
    f = 100 * x + 5e4 * x ** 3
    acc = 20 * np.sin(4 * np.pi * res.t) - f - 0.5 * v
    for probe, ref in (("x(a)", x), ("v(a)", v), ("f(K)", f)):
        assert _rel(res[probe], ref) < 1e-8, probe
    assert _rel(res["a(a)"], acc) < 3e-8      # a rate, from the collocation polynomial's slope


def test_linear_law_is_the_linear_element():
    """force: k*x is stamped as the spring k: the same numbers, bit for bit (B1: to 1e-12)."""
    law = _run(DUFFING.format(stop=1, rtol=1e-8).replace("force: k*x + k3*x^3", "force: k*x"))
    lin = _run(DUFFING.format(stop=1, rtol=1e-8).replace("force: k*x + k3*x^3", "k: k"))
    assert law.method == lin.method and not law.method.startswith("radau5-newton")
    np.testing.assert_array_equal(law.values, lin.values)


QUADRATIC_DAMPER = """
netsim: 1
name: quad
domain: translational
parameters: {m: 2 kg, c2: 30 N*s^2/m^2, k: 800 N/m}
elements:
  M: {type: mass, nodes: [a], m: m}
  K: {type: spring, nodes: [a, ground], k: k}
  B: {type: damper, nodes: [a, ground], force: c2*v*abs(v)}
  F: {type: force_source, nodes: [ground, a], waveform: {shape: pulse, low: 0 N, high: 50 N, delay: 0.1 s, rise: 1 ms, fall: 1 ms, width: 0.3 s, period: 1 s}}
analyses:
  transient: {stop: 1.5 s, step: 1 ms, rtol: 1e-8}
probes: [x(a), v(a), f(B)]
"""


def test_quadratic_damper_across_breakpoints():
    """A pulse drives m·ẍ + c2·ẋ|ẋ| + k·x = F(t); the reference steps over each corner."""
    res = _run(QUADRATIC_DAMPER)
    corners = [0.0, 0.1, 0.101, 0.401, 0.402, 1.1, 1.101, 1.401, 1.402, 1.5]

    def force(t):
        return float(np.interp(t % 1.0, [0, 0.1, 0.101, 0.401, 0.402, 1.0], [0, 0, 50, 50, 0, 0])) \
            if t >= 0 else 0.0

    def rhs(t, y):
        x, v = y
        return [v, (force(t) - 30 * v * abs(v) - 800 * x) / 2]

    y, out = np.array([0.0, 0.0]), []
    for a, b in zip(corners[:-1], corners[1:]):
        sel = res.t[(res.t >= a) & ((res.t < b) | (b == corners[-1]))]
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-12, atol=1e-15,
                        t_eval=sel, dense_output=True)
        out.append(sol.y)
        y = sol.sol(b)
    x, v = np.concatenate(out, axis=1)
    assert _rel(res["x(a)"], x) < 1e-8
    assert _rel(res["v(a)"], v) < 1e-8
    assert _rel(res["f(B)"], 30 * v * np.abs(v)) < 1e-8


CHARGE_LAW = """
netsim: 1
name: varactor
domain: electrical
parameters: {R: 1 kohm, C0: 1 uF, C1: 0.2 uF/V^2}
elements:
  V: {type: voltage_source, nodes: [in, ground], waveform: {shape: sine, amplitude: 3 V, frequency: 200 Hz}}
  R1: {type: resistor, nodes: [in, out], R: R}
  C: {type: capacitor, nodes: [out, ground], charge: C0*v + C1*v^3}
analyses:
  transient: {stop: 20 ms, step: 10 us, rtol: 1e-8}
probes: [v(out), i(C), i(R1)]
"""


def test_charge_law_rc():
    """q = C0·v + C1·v³ charged through R: (C0 + 3·C1·v²)·v̇ = (V(t) − v)/R."""
    res = _run(CHARGE_LAW)

    def rhs(t, y):
        v = y[0]
        return [(3 * np.sin(400 * np.pi * t) - v) / 1e3 / (1e-6 + 3 * 0.2e-6 * v * v)]

    (v,) = _ref(rhs, res.t, [0.0], "Radau")
    i = (3 * np.sin(400 * np.pi * res.t) - v) / 1e3
    assert _rel(res["v(out)"], v) < 1e-8
    assert _rel(res["i(C)"], i) < 1e-7          # i(C) = q̇: a rate, one order less exact
    assert _rel(res["i(R1)"], i) < 1e-8


SHOCKLEY = """
netsim: 1
name: shockley_rc
domain: electrical
parameters: {R: 1 kohm, C: 10 uF}
elements:
  V: {type: voltage_source, nodes: [in, ground], waveform: {shape: sine, amplitude: 5 V, frequency: 50 Hz}}
  D: {type: diode, nodes: [in, out], model: shockley, is: 1e-14 A, n: 1}
  RL: {type: resistor, nodes: [out, ground], R: R}
  CL: {type: capacitor, nodes: [out, ground], C: C}
analyses:
  transient: {stop: 40 ms, step: 20 us, rtol: 1e-7}
probes: [v(out), i(D)]
"""


def test_shockley_half_wave_rectifier():
    """A Shockley diode charging C || R from a sine: C·v̇ = Is·(e^{(V − v)/vt} − 1) − v/R
    (stiff: the reference is scipy's Radau at rtol 1e-12)."""
    res = _run(SHOCKLEY)
    vt = 25.85e-3

    def rhs(t, y):
        v = y[0]
        return [(1e-14 * np.expm1((5 * np.sin(100 * np.pi * t) - v) / vt) - v / 1e3) / 10e-6]

    (v,) = _ref(rhs, res.t, [0.0], "Radau")
    assert _rel(res["v(out)"], v) < 1e-7
    i = 1e-14 * np.expm1((5 * np.sin(100 * np.pi * res.t) - v) / vt)
    assert _rel(res["i(D)"], i) < 1e-5     # i(D) = g(v): the exponential amplifies v's error by i/vt


def _chain(n, rtol):
    els = ["  F: {type: force_source, nodes: [ground, m1], waveform: {shape: sine, amplitude: 5 N,"
           " frequency: 3 Hz}}"]
    for i in range(1, n + 1):
        els.append(f"  M{i}: {{type: mass, nodes: [m{i}], m: m}}")
        right = f"m{i + 1}" if i < n else "ground"
        els.append(f"  K{i}: {{type: spring, nodes: [m{i}, {right}], force: k*x + k3*x^3}}")
        els.append(f"  B{i}: {{type: damper, nodes: [m{i}, {right}], b: b}}")
    return ("netsim: 1\nname: chain\ndomain: translational\n"
            "parameters: {m: 0.1 kg, k: 2000 N/m, k3: 1e7 N/m^3, b: 0.3 N*s/m}\nelements:\n"
            + "\n".join(els) + f"\nanalyses:\n  transient: {{stop: 1 s, step: 1 ms, rtol: {rtol}}}\n"
            f"probes: [x(m1), v(m{n // 2}), f(K{n // 4})]\n")


def test_cubic_chain_on_the_sparse_path():
    """A chain of 40 masses with cubic springs (more unknowns than the dense limit: sparse
    LU) against its ODE: m·ẍ_i = f_{i−1} − f_i, f_i = g(x_i − x_{i+1}) + b·(ẋ_i − ẋ_{i+1})."""
    from netsim.engine.integrators import newton

    n = 40
    res = _run(_chain(n, 1e-7))
    assert 4 * n > newton.DENSE_MAX and "LAPACK" not in res.method

    def g(d):
        return 2000 * d + 1e7 * d ** 3

    def rhs(t, y):
        x, v = y[:n], y[n:]
        dx = x - np.append(x[1:], 0.0)
        dv = v - np.append(v[1:], 0.0)
        f = g(dx) + 0.3 * dv
        a = -f + np.concatenate([[5 * np.sin(6 * np.pi * t)], f[:-1]])
        return np.concatenate([v, a / 0.1])

    y = _ref(rhs, res.t, np.zeros(2 * n), "Radau")
    assert _rel(res["x(m1)"], y[0]) < 1e-7
    assert _rel(res[f"v(m{n // 2})"], y[n + n // 2 - 1]) < 1e-7
    q = n // 4
    assert _rel(res[f"f(K{q})"], g(y[q - 1] - y[q])) < 1e-7


def test_spring_law_starts_from_initial_displacement():
    """B1: a spring law starts at g(x0(p) − x0(n)): a mass released from x0 = 20 mm oscillates
    about 0 with the hardening law's period, from f(K) = g(x0) at t = 0."""
    text = DUFFING.format(stop=0.5, rtol=1e-9).replace(
        "amplitude: 20 N", "amplitude: 0 N").replace(
        "rtol: 1e-09}", "rtol: 1e-09, initial: {x(a): 20 mm}}")
    res = _run(text)

    def rhs(t, y):
        x, v = y
        return [v, -100 * x - 5e4 * x ** 3 - 0.5 * v]

    x, v = _ref(rhs, res.t, [0.02, 0.0])
    assert res["f(K)"][0] == pytest.approx(100 * 0.02 + 5e4 * 0.02 ** 3, rel=1e-12)
    assert _rel(res["x(a)"], x) < 1e-9


def test_other_methods_are_refused():
    net = loads(DUFFING.format(stop=1, rtol=1e-6).replace("rtol: 1e-06}", "rtol: 1e-06, method: dop853}"))
    with pytest.raises(InputError, match="cannot integrate a network with laws"):
        simulate_transient(net, net.analyses["transient"])


def test_law_leaving_its_domain_is_named():
    """A law defined at rest that the motion takes out of its domain (a negative
    deflection to a fractional power) stops the run with a SimulationError naming the element."""
    text = DUFFING.format(stop=1, rtol=1e-6).replace(
        "force: k*x + k3*x^3", "force: k*x + 1 N*(1 + x/(1 mm))^1.5 - 1 N")
    with pytest.raises(SimulationError, match="K"):
        _run(text)
