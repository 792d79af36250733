"""netlists/examples/rail2dof_gravity.yaml (B5: the rail model from static equilibrium under
gravity) against independent references:

- its operating point: the sags m·g/k summed down the springs (closed form), to 1e-12;
- its transient from `initial: equilibrium`: the network is linear, so by superposition its
  response is the paper's linear model's (netlists/rail2dof_mech.yaml, run from rest) plus
  the constant static state: x(body) = x_lin(body) + sag, f(K) = f_lin(K) + static force,
  to 1e-9 of peak (both runs at rtol 1e-9);
- its modes equal the linear model's (gravity moves the point, not the dynamics), to 1e-12.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import netsim
from netsim.analysis.modes import modes
from netsim.analysis.operating_point import operating_point

ROOT = Path(__file__).resolve().parents[2]
G, M1, M2, K1, K2 = 9.81, 0.794, 0.748, 400.0, 400.0


def test_sags_and_superposition_and_modes():
    grav = netsim.load(str(ROOT / "netlists" / "examples" / "rail2dof_gravity.yaml"))
    lin = netsim.load(str(ROOT / "netlists" / "rail2dof_mech.yaml"))
    op = operating_point(grav)
    bogie = -(M1 + M2) * G / K2
    body = bogie - M1 * G / K1
    assert op.integral["x(bogie)"] == pytest.approx(bogie, rel=1e-12)
    assert op.integral["x(body)"] == pytest.approx(body, rel=1e-12)
    assert op.through["f(K1)"] == pytest.approx(M1 * G, rel=1e-12)
    assert op.through["f(K2)"] == pytest.approx((M1 + M2) * G, rel=1e-12)

    rg, rl = netsim.simulate(grav), netsim.simulate(lin)
    np.testing.assert_array_equal(rg.t, rl.t)
    shift = {"x(body)": body, "x(bogie)": bogie, "v(body)": 0.0, "a(body)": 0.0,
             "f(K2)": (M1 + M2) * G}
    for probe, c in shift.items():
        ref = rl[probe] + c
        assert np.max(np.abs(rg[probe] - ref)) <= 1e-9 * np.max(np.abs(ref)), probe

    poles = [sorted((m.pole for m in modes(n)), key=lambda p: (p.real, p.imag)) for n in (grav, lin)]
    assert len(poles[0]) == len(poles[1]) == 4          # four real poles: the model is overdamped
    np.testing.assert_allclose(poles[0], poles[1], rtol=1e-12)
