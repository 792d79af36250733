"""netsim's electrical networks against ngspice (an independent, mature circuit simulator).

Each test has ngspice run the deck `netsim spice` writes of the netlist netsim runs
(netsim/report/spice.py `deck`: reltol 1e-7, abstol 1e-15, vntol 1e-12, the test's TMAX, `uic`;
every value with all its digits), reads its `wrdata` table and compares it with netsim on
netsim's output times (ngspice's samples linearly interpolated; it writes no row at t = 0).
Tolerance: 1e-4 of each probe's peak. SPICE's own sign convention is the spec's: i(V) flows
from p to n through the source, so i(V1) = −(current delivered into the circuit). The writer
writes an ideal jump as a short ramp that ends at the jump time (netsim's waveforms are
right-continuous: at the jump time the source already has its new value). The rail test keeps
a hand-written deck (`hand_deck`): its crank-slider velocity is a B-source formula there, where
the writer's sampled PWL of it takes ngspice 121 s.
"""
from __future__ import annotations

import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

import netsim
from conftest import EXAMPLES, NETLISTS, run_ngspice
from netsim.report.spice import deck

NGSPICE = shutil.which("ngspice")
TOL = 1e-4

pytestmark = pytest.mark.skipif(NGSPICE is None, reason="ngspice is not installed (no `ngspice` on PATH)")


def spice_of(tmp_path, net, name, tmax):
    """ngspice's answer to `net` itself: the deck `netsim spice` writes (TMAX `tmax`), run;
    returns {'time': t, probe text: values} for every probe the deck saves (its
    "* probe P is VEC" comments name the vectors whose text differs from the probe's)."""
    text = deck(net, tmax=tmax, data=str(tmp_path / name))
    vec = dict(re.findall(r"^\* probe (.+) is (\S+)$", text, re.M))
    table = run_ngspice(tmp_path, name, text, tmp_path / f"{name}_tran.txt")
    out = {"time": table["time"]}
    for pr in net.probes:
        v = vec.get(pr.text, pr.text)
        if v in table:
            out[pr.text] = table[v]
    return out


def hand_deck(tmp_path, name, elements, tstop, tmax, vectors):
    """Run a hand-written deck of `elements` (the options of `deck`, `uic`); return
    {'time': t, vector: values}."""
    out = tmp_path / f"{name}.txt"
    text = "\n".join([
        f"* {name}: netsim comparison deck",
        *elements,
        ".options reltol=1e-7 abstol=1e-15 vntol=1e-12 chgtol=1e-20",
        ".control",
        "set wr_singlescale",
        "set wr_vecnames",
        "set numdgt=15",
        f"tran {tmax!r} {tstop!r} 0 {tmax!r} uic",
        f"wrdata {out} {' '.join(vectors)}",
        ".endc",
        ".end",
        "",
    ])
    table = run_ngspice(tmp_path, name, text, out)
    assert list(table) == ["time", *vectors], list(table)
    return table


def compare(res, probe, spice, vec, sign=1.0, scale=1.0, tol=TOL):
    """max |netsim − interp(ngspice)| / peak, asserted below tol; returns it."""
    ref = sign * scale * np.interp(res.t, spice["time"], spice[vec])
    got = res[probe]
    err = float(np.abs(got - ref).max() / np.abs(ref).max())
    assert err < tol, f"{probe} vs ngspice {vec}: {err:.3g} of peak (tolerance {tol:g})"
    return err


def simulate(path_or_text, probes):
    if isinstance(path_or_text, Path):
        net = netsim.load(str(path_or_text))
    else:
        net = netsim.loads(path_or_text, file="inline.yaml")
    return netsim.simulate(net, probes=probes)


def against_writer(tmp_path, name, probes, tmax):
    """netsim's run of netlists/examples/NAME.yaml and ngspice's run of the writer's deck of
    it (both with `probes`), every probe compared to 1e-4 of its peak."""
    net = netsim.load(str(EXAMPLES / f"{name}.yaml"), probes=probes)
    spice = spice_of(tmp_path, net, name, tmax)
    assert sorted(spice) == sorted(["time", *probes]), sorted(spice)
    res = netsim.simulate(net)
    for p in probes:
        compare(res, p, spice, p)


def test_rc_step_vs_ngspice(tmp_path):
    """netlists/examples/rc_step.yaml (R 1 kΩ, C 1 µF, 5 V step at 1 ms) against ngspice
    (TMAX 1 µs): v(out), v(in), i(R1) and the source current i(V1) = −i(R1). Tolerance 1e-4
    of peak."""
    against_writer(tmp_path, "rc_step", ["v(in)", "v(out)", "i(R1)", "i(V1)"], 1e-6)


def test_rlc_series_vs_ngspice(tmp_path):
    """netlists/examples/rlc_series.yaml (R 20 Ω, L 10 mH, C 1 µF, 1 V step at 1 ms) against ngspice
    (TMAX 0.5 µs): v(out), v(a), i(L1) and i(V1) = −i(L1). Tolerance 1e-4 of peak."""
    against_writer(tmp_path, "rlc_series", ["v(out)", "v(a)", "i(L1)", "i(V1)"], 5e-7)


def test_rlc_ladder_pulse_vs_ngspice(tmp_path):
    """netlists/examples/rlc_ladder.yaml: three sections of series R (5 Ω) and L (2 mH) with a shunt
    C (1 µF), 50 Ω load, driven by PULSE(0 1 0.1m 20u 20u 0.5m 2m), against ngspice (TMAX 0.1 µs):
    every node voltage and inductor current. Tolerance 1e-4 of peak."""
    against_writer(tmp_path, "rlc_ladder",
                   ["v(in)", "v(n1)", "v(n2)", "v(out)", "i(L1)", "i(L2)", "i(L3)", "i(V1)"], 1e-7)


# The paper's rail vehicle (Table II) as its mobility analog, S = 100: C = m/S, L = S/k, R = S/b,
# voltage = velocity, current = force/S; the rail is a voltage source equal to the crank-slider velocity.
M1, M2, B1, B2, K1, K2 = 0.794, 0.748, 57.53, 57.53, 400.0, 400.0
CRANK, ROD, OMEGA, S = 0.025, 0.084, 74 * 2 * math.pi / 60, 100.0

RAIL_ELEC = f"""
netsim: 1
name: rail2dof_mobility
title: 2-DOF rail vehicle, mobility analog (S = 100)
domain: electrical
parameters:
  S: {S!r}
  m1: {M1!r} kg
  m2: {M2!r} kg
  b1: {B1!r} N*s/m
  b2: {B2!r} N*s/m
  k1: {K1!r} N/m
  k2: {K2!r} N/m
elements:
  C1: {{type: capacitor, nodes: [body, 0], C: m1/S * 1 F/kg}}
  C2: {{type: capacitor, nodes: [bogie, 0], C: m2/S * 1 F/kg}}
  L1: {{type: inductor, nodes: [bogie, body], L: S/k1 * 1 H*N/m}}
  R1: {{type: resistor, nodes: [bogie, body], R: S/b1 * 1 ohm*N*s/m}}
  L2: {{type: inductor, nodes: [rail, bogie], L: S/k2 * 1 H*N/m}}
  R2: {{type: resistor, nodes: [rail, bogie], R: S/b2 * 1 ohm*N*s/m}}
  V1: {{type: voltage_source, nodes: [rail, 0],
        waveform: {{shape: crank_slider, crank: 25 mm, rod: 84 mm, speed: 74 rpm,
                    derivative: 1, gain: 1 V*s/m}}}}
analyses:
  transient: {{stop: 6 s, step: 1 ms, rtol: 1e-9}}
probes: [v(body), v(bogie), v(rail), i(L1), i(L2), i(R2), i(V1)]
"""


def test_rail_mobility_analog_vs_ngspice(tmp_path):
    """The rail model's electrical mobility analog (C = m/100, L = 100/k, R = 100/b, the rail a voltage
    source equal to the crank-slider velocity ẏ = −Rθ̇ sin θ − R²θ̇ sin θ cos θ/√(l² − R² sin² θ), in SPICE
    a B-source of that formula) against ngspice over 0–6 s (TMAX 20 µs): v(body), v(bogie), v(rail),
    i(L1), i(L2), i(V1). Tolerance 1e-4 of peak. Also netsim's analog against netsim's mechanical
    netlist: v(body) equal and 100·i(L2) = f(K2) to 1e-7 of peak (the analogy is exact)."""
    w, R, l = OMEGA, CRANK, ROD
    th = f"({w!r}*time)"
    ydot = (f"-{R!r}*{w!r}*sin({th}) - {R * R!r}*{w!r}*sin({th})*cos({th})"
            f"/sqrt({l * l!r} - {R * R!r}*sin({th})*sin({th}))")
    spice = hand_deck(tmp_path, "rail", [
        f"C1 body 0 {M1 / S!r}",
        f"C2 bogie 0 {M2 / S!r}",
        f"L1 bogie body {S / K1!r}",
        f"R1 bogie body {S / B1!r}",
        f"L2 rail bogie {S / K2!r}",
        f"R2 rail bogie {S / B2!r}",
        f"B1 rail 0 V = {ydot}",
    ], tstop=6.0, tmax=2e-5, vectors=["v(body)", "v(bogie)", "v(rail)", "i(L1)", "i(L2)", "i(B1)"])
    res = simulate(RAIL_ELEC, None)
    assert res.unit("v(body)") == "V" and res.unit("i(L1)") == "A"
    for p in ["v(body)", "v(bogie)", "v(rail)", "i(L1)", "i(L2)"]:
        compare(res, p, spice, p)
    compare(res, "i(V1)", spice, "i(B1)")
    mech = netsim.simulate(netsim.load(str(NETLISTS / "rail2dof_mech.yaml")))
    for pe, pm, sc in [("v(body)", "v(body)", 1.0), ("v(bogie)", "v(bogie)", 1.0), ("i(L2)", "f(K2)", S),
                       ("i(V1)", "f(Y)", S)]:
        err = np.abs(sc * res[pe] - mech[pm]).max() / np.abs(mech[pm]).max()
        assert err < 1e-7, f"{pe}·{sc:g} vs mechanical {pm}: {err:.3g}"
