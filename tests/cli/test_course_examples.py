"""The first-hour course examples through the command line, against their textbook answers:
netlists/examples/base_step.yaml (a base step, an impulse through the damper) and
netlists/examples/two_dof_fixed.yaml (a 2-DOF chain between two walls: two undamped modes,
no 0 Hz one). References: closed forms written here (the netlists' comments derive them)."""
from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
EX = ROOT / "netlists" / "examples"


def _run(netlist, out, *extra):
    p = subprocess.run([sys.executable, "-m", "netsim", "run", str(netlist), "--out", str(out), "--json",
                        *extra], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    assert "Traceback" not in p.stderr
    return json.loads(p.stdout)


def _csv(path):
    with open(path) as fh:
        rows = list(csv.reader(fh))
    head = [h.split(" [")[0] for h in rows[0]]
    data = np.array(rows[1:], float)
    return {h: data[:, i] for i, h in enumerate(head)}


def test_base_step_through_run(tmp_path):
    rep = _run(EX / "base_step.yaml", tmp_path)
    d = _csv(rep["analyses"]["transient"]["csv"])
    t = d["t"]
    m, k, b, Y, t0 = 1.0, 400.0, 4.0, 0.01, 0.2
    wn = math.sqrt(k / m)
    z = b / (2 * math.sqrt(k * m))
    wd = wn * math.sqrt(1 - z * z)
    s = np.clip(t - t0, 0, None)
    A, B = -Y, (b * Y / m + z * wn * -Y) / wd
    x = np.where(t >= t0, Y + np.exp(-z * wn * s) * (A * np.cos(wd * s) + B * np.sin(wd * s)), 0.0)
    assert np.abs(d["x(mass)"] - x).max() < 1e-6 * Y
    assert np.abs(d["x(base)"] - np.where(t >= t0, Y, 0.0)).max() < 1e-12
    i = int(np.searchsorted(t, t0))
    assert abs(d["v(mass)"][i] - b * Y / m) < 1e-9           # the damper's impulse
    assert abs(d["f(K)"][i] - k * Y) < 1e-9                  # the spring's deflection


def test_two_dof_fixed_fixed_through_run_and_modes(tmp_path):
    rep = _run(EX / "two_dof_fixed.yaml", tmp_path)
    modes = rep["analyses"]["modes"]["modes"]
    w = sorted(math.hypot(*mo["pole"]) for mo in modes)
    assert len(modes) == 2
    assert np.allclose(w, [10.0, math.sqrt(300.0)], rtol=1e-12)
    for mo in modes:
        assert mo["kind"] == "undamped" and mo["damping_ratio"] == 0 and mo["pole"][0] == 0
    d = _csv(rep["analyses"]["transient"]["csv"])
    t = d["t"]
    w1, w2 = 10.0, math.sqrt(300.0)
    assert np.abs(d["x(x1)"] - 0.005 * (np.cos(w1 * t) + np.cos(w2 * t))).max() < 1e-7 * 0.01
    assert np.abs(d["x(x2)"] - 0.005 * (np.cos(w1 * t) - np.cos(w2 * t))).max() < 1e-7 * 0.01


def test_undamped_modes_print_zeta_zero(tmp_path):
    p = subprocess.run([sys.executable, "-m", "netsim", "run", str(EX / "two_dof_fixed.yaml"), "--out",
                        str(tmp_path)], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    rows = [ln.split() for ln in p.stdout.splitlines() if "undamped:" in ln and "±" in ln]
    assert len(rows) == 2 and all(r[:2] == ["0", "±"] and r[3] in ("1.5915", "2.7566") and r[4] == "0"
                                  for r in rows), p.stdout
    assert "UNSTABLE" not in p.stdout.upper() and "rigid" not in p.stdout
