"""The paper's 2-DOF rail vehicle (netlists/rail2dof_mech.yaml) against an independent reference.

The reference integrates the paper's equations of motion (1)–(2) directly with
scipy.integrate.solve_ivp (DOP853, rtol 1e-11), with the crank-slider rail displacement
y(t) = R cos θ + √(l² − R² sin² θ) − (R + l), θ = θ̇ t (so y(0) = 0) and its exact derivative ẏ,
and Table II's values. It is written from the paper, not from netsim: netsim is used only to run
the netlist under test.
"""
from __future__ import annotations

import csv
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from conftest import NETLISTS, ROOT

NETLIST = NETLISTS / "rail2dof_mech.yaml"
PROBES = ["v(body)", "a(body)", "x(body)", "v(bogie)", "x(bogie)", "x(rail)", "v(rail)", "f(K2)", "f(Y)"]
UNITS = ["m/s", "m/s^2", "m", "m/s", "m", "m", "m/s", "N", "N"]

# Table II
M1, M2 = 0.794, 0.748          # kg
B1 = B2 = 57.53                # N·s/m
K1 = K2 = 400.0                # N/m
R_CRANK, L_ROD = 0.025, 0.084  # m
OMEGA = 74 * 2 * math.pi / 60  # 74 rpm in rad/s
T_STOP, DT = 6.0, 1e-3


def rail(t):
    """Crank-slider rail displacement y (y(0) = 0) and its exact velocity ẏ."""
    th = OMEGA * t
    root = np.sqrt(L_ROD ** 2 - R_CRANK ** 2 * np.sin(th) ** 2)
    y = R_CRANK * np.cos(th) + root - (R_CRANK + L_ROD)
    yd = -R_CRANK * OMEGA * np.sin(th) - R_CRANK ** 2 * OMEGA * np.sin(th) * np.cos(th) / root
    return y, yd


def paper_rhs(t, z):
    """Eq. (1): m1 ẍ1 + b1(ẋ1 − ẋ2) + k1(x1 − x2) = 0;
    eq. (2): m2 ẍ2 − b1(ẋ1 − ẋ2) − k1(x1 − x2) + b2(ẋ2 − ẏ) + k2(x2 − y) = 0."""
    x1, x2, v1, v2 = z
    y, yd = rail(t)
    a1 = -(B1 * (v1 - v2) + K1 * (x1 - x2)) / M1
    a2 = (B1 * (v1 - v2) + K1 * (x1 - x2) - B2 * (v2 - yd) - K2 * (x2 - y)) / M2
    return [v1, v2, a1, a2]


@pytest.fixture(scope="module")
def reference():
    t = np.round(np.arange(0, round(T_STOP / DT) + 1) * DT, 12)
    sol = solve_ivp(paper_rhs, (0, T_STOP), [0.0, 0.0, 0.0, 0.0], method="DOP853", t_eval=t,
                    rtol=1e-11, atol=1e-15)
    assert sol.success
    x1, x2, v1, v2 = sol.y
    a1 = np.array([paper_rhs(tt, z)[2] for tt, z in zip(t, sol.y.T)])
    y, yd = rail(t)
    return {"t": t, "x(body)": x1, "x(bogie)": x2, "v(body)": v1, "v(bogie)": v2, "a(body)": a1,
            "x(rail)": y, "v(rail)": yd, "f(K2)": K2 * (y - x2),
            "f(Y)": -(K2 * (y - x2) + B2 * (yd - v2))}


@pytest.fixture(scope="module")
def result():
    import netsim

    return netsim.simulate(netsim.load(str(NETLIST)))


def rel_err(got, ref):
    return float(np.abs(np.asarray(got) - ref).max() / np.abs(ref).max())


@pytest.mark.parametrize("probe", ["v(body)", "x(body)", "a(body)", "v(bogie)"])
def test_rail2dof_matches_paper_equations(result, reference, probe):
    """Reference: direct solve_ivp (DOP853, rtol 1e-11, atol 1e-15) of the paper's eqs. (1)–(2) with
    Table II and the exact crank-slider ẏ; sample by sample on the 1 ms grid over 0–6 s.
    Tolerance 1e-7 of the probe's peak (the netlist asks rtol 1e-9)."""
    assert np.array_equal(result.t, reference["t"]) or np.abs(result.t - reference["t"]).max() < 1e-12
    err = rel_err(result[probe], reference[probe])
    assert err < 1e-7, f"{probe}: {err:.3g} of peak"


@pytest.mark.parametrize("probe", ["x(bogie)", "x(rail)", "v(rail)", "f(K2)", "f(Y)"])
def test_rail2dof_other_probes(result, reference, probe):
    """The netlist's remaining probes against the same reference: x(rail) = y(t) − y(0), v(rail) = ẏ,
    f(K2) = k2(y − x2), f(Y) = −(f(K2) + f(B2)) (spec §5: the source delivering power has the negative
    through value). Tolerance 1e-7 of peak."""
    err = rel_err(result[probe], reference[probe])
    assert err < 1e-7, f"{probe}: {err:.3g} of peak"


def test_rail2dof_rms_values(result):
    """The paper's figures over 0–6 s from the netlist as-is: RMS v(body) = 0.16122 m/s (±0.2 %),
    RMS a(body) = 1.2777 m/s² (±0.5 %)."""
    rms = lambda p: float(np.sqrt(np.mean(result[p] ** 2)))  # noqa: E731
    assert result.t[0] == 0.0 and result.t[-1] == pytest.approx(6.0, abs=1e-12) and len(result.t) == 6001
    assert rms("v(body)") == pytest.approx(0.16122, rel=2e-3)
    assert rms("a(body)") == pytest.approx(1.2777, rel=5e-3)
    assert result.unit("v(body)") == "m/s" and result.unit("a(body)") == "m/s^2"


def netsim_cmd():
    exe = shutil.which("netsim")
    return [exe] if exe else [sys.executable, "-m", "netsim"]


def test_rail2dof_cli_json_and_csv(tmp_path, result):
    """`netsim run netlists/rail2dof_mech.yaml --json --out DIR` (spec §4 Outputs): exit 0, stdout is one
    JSON object of exactly the shape {"netlist", "analyses": {"transient": {"points", "t_stop", "probes":
    {P: {"unit", "rms", "min", "max", "mean"}}, "csv"}}} plus netsim's "method" and "seconds", probes in the netlist's order; DIR/NAME.csv has
    the header `t [s],PROBE [unit],...` and one row per output time, equal to the API's samples (1e-15
    relative: repr round trip) and consistent with the JSON summary (1e-12 relative)."""
    out = tmp_path / "out"
    proc = subprocess.run(netsim_cmd() + ["run", str(NETLIST), "--json", "--out", str(out)],
                          capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert set(doc) == {"netlist", "analyses"}
    assert doc["netlist"] == "rail2dof_mech"
    assert set(doc["analyses"]) == {"transient"}
    tr = doc["analyses"]["transient"]
    # the contract's keys, plus netsim's documented extension (docs/spec-notes.md)
    assert set(tr) == {"points", "t_stop", "probes", "csv", "method", "seconds"}
    assert tr["method"] == "exponential"
    assert tr["points"] == 6001 and isinstance(tr["points"], int)
    assert tr["t_stop"] == pytest.approx(6.0)
    assert list(tr["probes"]) == PROBES
    for p, unit in zip(PROBES, UNITS):
        s = tr["probes"][p]
        assert set(s) == {"unit", "rms", "min", "max", "mean"}
        assert s["unit"] == unit
        assert all(isinstance(s[k], float) for k in ("rms", "min", "max", "mean"))
    csv_path = Path(tr["csv"])
    if not csv_path.is_absolute():
        csv_path = ROOT / csv_path
    assert csv_path.resolve() == (out / "rail2dof_mech.csv").resolve()
    assert [p.name for p in out.iterdir()] == ["rail2dof_mech.csv"], "no temporary files left"

    with open(csv_path, newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["t [s]"] + [f"{p} [{u}]" for p, u in zip(PROBES, UNITS)]
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (6001, 1 + len(PROBES))
    assert np.abs(data[:, 0] - np.arange(6001) * 1e-3).max() < 1e-12
    assert data[0, 0] == 0.0 and data[-1, 0] == 6.0
    for j, p in enumerate(PROBES, start=1):
        col = data[:, j]
        s = tr["probes"][p]
        scale = np.abs(col).max()
        assert np.abs(col - result[p]).max() <= 1e-15 * scale
        assert float(np.sqrt(np.mean(col ** 2))) == pytest.approx(s["rms"], rel=1e-12)
        assert col.min() == pytest.approx(s["min"], rel=1e-12, abs=1e-300)
        assert col.max() == pytest.approx(s["max"], rel=1e-12, abs=1e-300)
        assert float(col.mean()) == pytest.approx(s["mean"], rel=1e-9, abs=1e-15 * scale)
    assert tr["probes"]["v(body)"]["rms"] == pytest.approx(0.16122, rel=2e-3)
    assert tr["probes"]["a(body)"]["rms"] == pytest.approx(1.2777, rel=5e-3)
