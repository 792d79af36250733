"""netlists/examples/rail2dof_nonlinear.yaml (B5: the paper's rail model with a hardening
secondary spring and primary bump stops) against its equations of motion, written here
from the netlist's physics and integrated by scipy's DOP853 at rtol 1e-12:

    m1·ẍ1 = g(x2 − x1) + b1·(ẋ2 − ẋ1)
    m2·ẍ2 = k2·(xr − x2) + b2·(ẋr − ẋ2) + s(xr − x2, ẋr − ẋ2) − g(x2 − x1) − b1·(ẋ2 − ẋ1)

g(x) = k1·x + k3·x³; s the stop's force of B2's table (zero inside ±travel; beyond,
ks·(d ∓ travel) + bs·ḋ while it pushes); xr(t) = R·cos ωt + √(l² − R² sin² ωt) − (R + l),
the crank-slider from rest. The reference steps to each event the engine reports (the kinks
of s), so both integrate smooth pieces.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

import netsim

NETLIST = Path(__file__).resolve().parents[2] / "netlists" / "examples" / "rail2dof_nonlinear.yaml"
m1, m2, b1, b2, k1, k3, k2, ks, bs, travel = 0.794, 0.748, 57.53, 57.53, 400, 2.2e7, 400, 2e4, 50, 4e-3
R, L, W = 0.025, 0.084, 74 * 2 * np.pi / 60


def _rail(t):
    s, c = np.sin(W * t), np.cos(W * t)
    root = np.sqrt(L * L - R * R * s * s)
    x = R * c + root - (R + L)
    v = -R * W * s - R * R * W * s * c / root
    return x, v


def _stop(d, dd):
    if d > travel:
        return max(0.0, ks * (d - travel) + bs * dd)
    if d < -travel:
        return min(0.0, ks * (d + travel) + bs * dd)
    return 0.0


def _rhs(t, y):
    x1, v1, x2, v2 = y
    xr, vr = _rail(t)
    f1 = k1 * (x2 - x1) + k3 * (x2 - x1) ** 3 + b1 * (v2 - v1)
    f2 = k2 * (xr - x2) + b2 * (vr - v2) + _stop(xr - x2, vr - v2)
    return [v1, f1 / m1, v2, (f2 - f1) / m2]


def test_rail_with_hardening_spring_and_bump_stops():
    net = netsim.load(str(NETLIST))
    res = netsim.simulate(net)
    assert res.method.startswith("radau5-newton, switched")
    assert len(res.events) >= 10 and {e["element"] for e in res.events} == {"S2"}
    cuts = [0.0] + [e["t"] for e in res.events] + [res.t[-1]]
    y, parts = np.zeros(4), []
    for a, b in zip(cuts[:-1], cuts[1:]):
        sel = res.t[(res.t >= a) & ((res.t < b) | (b == cuts[-1]))]
        sol = solve_ivp(_rhs, (a, b), y, method="DOP853", rtol=1e-12, atol=1e-15, t_eval=sel,
                        dense_output=True)
        parts.append(sol.y)
        y = sol.sol(b)
    x1, v1, x2, v2 = np.concatenate(parts, axis=1)
    rtol = net.analyses["transient"].rtol
    for probe, ref in (("v(body)", v1), ("x(body)", x1), ("x(bogie)", x2)):
        err = np.max(np.abs(res[probe] - ref)) / np.max(np.abs(ref))
        assert err < rtol, (probe, err)             # the contract: each probe within rtol of its peak
    f1 = k1 * (x2 - x1) + k3 * (x2 - x1) ** 3
    assert np.max(np.abs(res["f(K1)"] - f1)) / np.max(np.abs(f1)) < rtol
