"""Delayed waveforms through the solver (issue 14, A4): it lands on the delayed breakpoints,
t = delay included, and the responses are the textbook ones shifted.

Each test writes its reference here from the equations (RC step, ramp and sine responses, the
SDOF base step's impulse, the crank-slider's x(θ)), or compares two netsim runs that must agree
sample by sample (the delayed crank-slider against the undelayed run shifted by the delay).
The netlists ask rtol 1e-10 or 1e-9; tolerances are 1e-7 of the reference's peak or tighter.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from conftest import EXAMPLES, NETLISTS, check_probe, run, simulate

RC_NET = """netsim: 1
name: rc_delay
domain: electrical
elements:
  V1: {{type: voltage_source, nodes: [in, ground], waveform: {wave}}}
  R1: {{type: resistor, nodes: [in, out], R: 1 kohm}}
  C1: {{type: capacitor, nodes: [out, ground], C: 1 uF}}
analyses:
  transient: {{stop: 8 ms, step: 10 us, rtol: 1e-10}}
probes: [v(in), v(out), i(R1)]
"""
TAU = 1e-3     # R·C


@pytest.mark.parametrize("delay,d", [("1 ms", 1e-3), ("1.00437 ms", 1.00437e-3)])
def test_delayed_step_into_rc(delay, d):
    """A 5 V step at 0 delayed by d: v_C = V(1 − e^{−(t−d)/RC}) for t ≥ d, 0 before;
    i = (V/R) e^{−(t−d)/RC}. A d on the 10 µs output grid: at that sample the source already
    gives V (right-continuous) and the sample before is 0; a d between samples: the solver must
    land on t = d itself (the delayed breakpoint). Tolerance 1e-8 of peak."""
    res = simulate(RC_NET.format(wave=f"{{shape: step, value: 5 V, delay: {delay}}}"))
    V, t = 5.0, res.t
    on = t >= d
    e = np.where(on, np.exp(-(t - d) / TAU), 0.0)
    check_probe(res, "v(in)", np.where(on, V, 0.0), tol=1e-12)
    check_probe(res, "v(out)", np.where(on, V * (1 - e), 0.0), tol=1e-8)
    check_probe(res, "i(R1)", V / 1e3 * e, tol=1e-8)
    if d == 1e-3:
        j = int(np.flatnonzero(t == d)[0])
        assert res["v(in)"][j] == 5.0 and res["v(in)"][j - 1] == 0.0
        assert res["i(R1)"][j] == pytest.approx(V / 1e3, rel=1e-8)


def test_delayed_step_after_zero_into_rc_same_as_the_step_at_the_sum():
    """A step at 0.5 ms delayed by 1.5 ms is the step at 2 ms: the same closed form with t0 = 2 ms."""
    res = simulate(RC_NET.format(wave="{shape: step, value: 5 V, at: 0.5 ms, delay: 1.5 ms}"))
    t0, t = 2e-3, res.t
    on = t >= t0 - 1e-15
    check_probe(res, "v(out)", np.where(on, 5.0 * (1 - np.exp(-(t - t0) / TAU)), 0.0), tol=1e-8)


def test_delayed_pwl_ramp_into_rc():
    """pwl [[0, 0], [1 ms, 5 V]] delayed by 2.00311 ms (between output samples): with s = t − d, a ramp a = V/T on [0, T] then
    held. RC closed form: v = a(s − τ(1 − e^{−s/τ})) on [0, T], then V + (v(T) − V) e^{−(s−T)/τ};
    0 before d. The kinks at d and d + T are breakpoints. Tolerance 1e-8 of peak."""
    res = simulate(RC_NET.format(wave="{shape: pwl, points: [[0, 0], [1 ms, 5 V]], delay: 2.00311 ms}"))
    V, T, d = 5.0, 1e-3, 2.00311e-3
    a = V / T
    s = res.t - d
    ramp = a * (s - TAU * (1 - np.exp(-np.clip(s, 0, None) / TAU)))
    vT = a * (T - TAU * (1 - math.exp(-T / TAU)))
    held = V + (vT - V) * np.exp(-(s - T) / TAU)
    ref = np.where(s < 0, 0.0, np.where(s < T, ramp, held))
    check_probe(res, "v(out)", ref, tol=1e-8)
    check_probe(res, "v(in)", np.clip(a * s, 0, V), tol=1e-12)


def test_delayed_sine_into_rc():
    """A 2 V, 300 Hz sine with `delay: 1.50273 ms` (between output samples; 0 before, phase 0): with s = t − d, ω = 2π·300,
    v_C = A/(1 + (ωτ)²)·(sin ωs − ωτ cos ωs + ωτ e^{−s/τ}), 0 before. Tolerance 1e-8 of peak."""
    res = simulate(RC_NET.format(wave="{shape: sine, amplitude: 2 V, frequency: 300 Hz, delay: 1.50273 ms}"))
    A, w, d = 2.0, 2 * math.pi * 300, 1.50273e-3
    s = res.t - d
    wt = w * TAU
    ref = A / (1 + wt * wt) * (np.sin(w * s) - wt * np.cos(w * s) + wt * np.exp(-s / TAU))
    check_probe(res, "v(out)", np.where(s >= 0, ref, 0.0), tol=1e-8)


def test_delayed_displacement_step_is_the_base_step_impulse():
    """netlists/examples/base_step.yaml with its step moved to t = 0 and `delay: 0.2 s`: the
    displacement jumps at t = d (an impulse through the damper), the example's own closed form:
    x = Y + e^{−ζωn s}(A cos ωd s + B sin ωd s), A = −Y, B = (bY/m + ζωn A)/ωd, s = t − 0.2 s.
    Tolerance 1e-7 of peak."""
    text = (EXAMPLES / "base_step.yaml").read_text()
    text = text.replace("{shape: step, value: Y, at: 0.2 s}", "{shape: step, value: Y, delay: 0.2 s}")
    text = text.replace("step: 1 ms}", "step: 1 ms, rtol: 1e-10}")
    assert "delay: 0.2 s" in text and "rtol: 1e-10" in text
    res = simulate(text)
    m, k, b, Y = 1.0, 400.0, 4.0, 0.01
    wn = math.sqrt(k / m)
    z = b / (2 * math.sqrt(k * m))
    wd = wn * math.sqrt(1 - z * z)
    s = res.t - 0.2
    A, B = -Y, (b * Y / m + z * wn * (-Y)) / wd
    env = np.exp(-z * wn * np.clip(s, 0, None))
    x = np.where(s >= 0, Y + env * (A * np.cos(wd * s) + B * np.sin(wd * s)), 0.0)
    xd = np.where(s >= 0, env * ((-z * wn * A + wd * B) * np.cos(wd * s) + (-z * wn * B - wd * A) * np.sin(wd * s)), 0.0)
    check_probe(res, "x(mass)", x, tol=1e-7)
    check_probe(res, "v(mass)", xd, tol=1e-7)
    check_probe(res, "x(base)", np.where(s >= 0, Y, 0.0), tol=1e-12)


# ---------------------------------------------------------------- the crank-slider, delayed by 0.4 s

def _rail(delay: str | None, rtol: str = "1e-11") -> str:
    text = (NETLISTS / "rail2dof_mech.yaml").read_text()
    old = "{shape: crank_slider, crank: crank, rod: rod, speed: speed}"
    assert old in text
    if delay is not None:
        text = text.replace(old, old[:-1] + f", delay: {delay}}}")
    return re.sub(r"rtol: [0-9e.-]+", f"rtol: {rtol}", text)


@pytest.fixture(scope="module")
def rail_runs():
    return simulate(_rail(None)), simulate(_rail("0.4 s"))


def test_delayed_crank_slider_is_the_undelayed_run_shifted(rail_runs):
    """The rail vehicle driven by the crank-slider delayed by 0.4 s equals the undelayed run
    shifted by 0.4 s (400 samples of 1 ms), sample by sample within 1e-9 of each probe's peak,
    and is at rest (the undelayed run's t = 0 state) before 0.4 s. Reference: the other run."""
    a, b = rail_runs
    n = 400
    assert b.t[n] == 0.4
    for p in a.probes:
        ya, yb = a[p], b[p]
        peak = np.max(np.abs(ya))
        assert np.max(np.abs(yb[n:] - ya[:-n])) <= 1e-9 * peak, p
        assert np.max(np.abs(yb[:n + 1] - ya[0])) <= 1e-9 * peak, p


def test_delayed_crank_slider_rail_is_the_exact_formula(rail_runs):
    """x(rail) and v(rail) of the delayed run against y(θ) − y(0) (the probe x is the node's
    displacement from its start, as undelayed) with y(θ) = R cos θ + √(l² − R² sin² θ), and
    ω dy/dθ, θ = ω(t − 0.4 s) from 0.4 s on (both 0 before). Tolerance 1e-12 of peak."""
    _, b = rail_runs
    R, l, w = 0.025, 0.084, 74 * 2 * math.pi / 60
    th = w * (b.t - 0.4)
    on = b.t >= 0.4
    s, c = np.sin(th), np.cos(th)
    x = np.where(on, R * c + np.sqrt(l * l - R * R * s * s) - (R + l), 0.0)
    v = np.where(on, w * (-R * s - R * R * s * c / np.sqrt(l * l - R * R * s * s)), 0.0)
    check_probe(b, "x(rail)", x, tol=1e-12)
    check_probe(b, "v(rail)", v, tol=1e-12)


def test_delay_zero_is_bit_for_bit_no_delay():
    """`delay: 0 s` on the rail's crank-slider gives today's numbers bit for bit."""
    a = simulate(_rail(None, "1e-9"))
    b = simulate(_rail("0 s", "1e-9"))
    assert np.array_equal(a.t, b.t) and np.array_equal(a.values, b.values)


def test_contract_example_loads_and_runs(tmp_path):
    """The contract's `{shape: crank_slider, crank: 25 mm, rod: 84 mm, speed: 74 rpm, delay: 0.4 s}`
    on the command line: `netsim run` exits 0; the rail stands still (x(rail) = 0, its start) until
    0.4 s, then follows y(θ) − (R + l) with θ = ω(t − 0.4 s) (to the CSV's printed digits)."""
    text = _rail(None, "1e-9").replace(
        "{shape: crank_slider, crank: crank, rod: rod, speed: speed}",
        "{shape: crank_slider, crank: 25 mm, rod: 84 mm, speed: 74 rpm, delay: 0.4 s}")
    assert "delay: 0.4 s" in text
    p = tmp_path / "rail_delayed.yaml"
    p.write_text(text)
    status, out, err = run(["run", str(p), "--out", str(tmp_path / "out"), "--json"])
    assert status == 0, err
    import json

    summary = json.loads(out)
    assert summary
    import csv

    csvs = list(Path(tmp_path / "out").glob("*.csv"))
    assert csvs
    rows = list(csv.reader(line for line in csvs[0].read_text().splitlines() if not line.startswith("#")))
    head = rows[0]
    ti = next(i for i, h in enumerate(head) if h.startswith("t"))
    xi = next(i for i, h in enumerate(head) if h.startswith("x(rail)"))
    before = [float(r[xi]) for r in rows[1:] if float(r[ti]) < 0.4]
    assert len(before) == 400 and all(x == 0.0 for x in before)
    R, l, w = 0.025, 0.084, 74 * 2 * math.pi / 60
    for r in rows[1:]:
        t = float(r[ti])
        if t >= 0.4:
            th = w * (t - 0.4)
            ref = R * math.cos(th) + math.sqrt(l * l - (R * math.sin(th)) ** 2) - (R + l)
            assert abs(float(r[xi]) - ref) <= 1e-9 * 2 * R, t


@pytest.mark.parametrize("method", ["auto", "radau5", "trapezoid", "dop853", "radau"])
def test_every_method_lands_on_the_delayed_step(method):
    """A step at 0 delayed by 1.00437 ms (between output samples) is, to every integrator, the
    step at 1.00437 ms: the same input, the same breakpoint. Reference: the run of `at: 1.00437 ms`
    with the same method, within 1e-13 of peak (and the RC closed form within 1e-7 of peak)."""
    net = RC_NET.replace("rtol: 1e-10}", f"rtol: 1e-9, method: {method}}}")
    a = simulate(net.format(wave="{shape: step, value: 5 V, delay: 1.00437 ms}"))
    b = simulate(net.format(wave="{shape: step, value: 5 V, at: 1.00437 ms}"))
    assert a.method == b.method
    for p in a.probes:
        check_probe(a, p, b[p], tol=1e-13)
    d, t = 1.00437e-3, a.t
    check_probe(a, "v(out)", np.where(t >= d, 5.0 * (1 - np.exp(-(t - d) / TAU)), 0.0), tol=1e-7)


def test_delayed_table_into_rc(tmp_path):
    """A `table` (time [ms], value [V]: a 0 → 5 V ramp over 1 ms, then held) delayed by 2.00311 ms
    is the delayed pwl ramp: the same RC closed form as test_delayed_pwl_ramp_into_rc, 1e-8 of peak."""
    (tmp_path / "ramp.csv").write_text("time [ms],value [V]\n0,0\n1,5\n")
    p = tmp_path / "rc.yaml"
    p.write_text(RC_NET.format(wave="{shape: table, file: ramp.csv, delay: 2.00311 ms}"))
    res = simulate(p)
    V, T, d = 5.0, 1e-3, 2.00311e-3
    a = V / T
    s = res.t - d
    vT = a * (T - TAU * (1 - math.exp(-T / TAU)))
    ref = np.where(s < 0, 0.0, np.where(s < T, a * (s - TAU * (1 - np.exp(-np.clip(s, 0, None) / TAU))),
                                         V + (vT - V) * np.exp(-(s - T) / TAU)))
    check_probe(res, "v(out)", ref, tol=1e-8)
