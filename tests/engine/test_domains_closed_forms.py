"""The rotational, hydraulic and thermal domains (contract A1) against closed forms, through
`netsim run` as a user runs it: the example netlists of netlists/examples/, the CSV read back
with its headers (the probe as written, its unit in ASCII).

References, each written here from the physics, not from netsim:
* flywheel J on a rotary damper b from w0: w = w0·exp(−t/τ), τ = J/b; φ = w0·τ·(1 − exp(−t/τ));
  α = −w/τ; the damper's torque b·w;
* accumulator C emptying through R from p0: p = p0·exp(−t/(RC)), q = p/R, dp/dt = −p/(RC),
  the volume passed through R, V = C·p0·(1 − exp(−t/(RC)));
* heat capacity C heated by P through R to an ambient Ta: T = Ta + P·R·(1 − exp(−t/(RC))),
  heat through R = (T − Ta)/R, dT/dt = (P/C)·exp(−t/(RC)); 20 degC = 293.15 K.
"""
from __future__ import annotations

import csv
import math

import pytest

from conftest import EXAMPLES, rel_err, run_netsim

TOL = 1e-7   # of the reference's peak: the examples ask rtol 1e-9 on an exact (exponential) path


def run_csv(tmp_path, name):
    """`netsim run` of an example; (header, columns by header) of its CSV."""
    r = run_netsim(["run", EXAMPLES / f"{name}.yaml", "--out", tmp_path])
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr
    with open(tmp_path / f"{name}.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    header, body = rows[0], rows[1:]
    cols = {h: [float(row[i]) for row in body] for i, h in enumerate(header)}
    return header, cols


def check(got, ref, tol=TOL):
    err = rel_err(got, ref)
    assert err < tol, f"error {err:.3g} of peak"


def test_flywheel_spins_down(tmp_path):
    header, c = run_csv(tmp_path, "spin_down")
    assert header == ["t [s]", "w(shaft) [rad/s]", "phi(shaft) [rad]", "alpha(shaft) [rad/s^2]",
                      "tau(B1) [N*m]"]
    J, b, w0 = 0.5, 0.25, 100.0
    tau = J / b
    t = c["t [s]"]
    assert len(t) == 1001 and t[-1] == 10.0
    w = [w0 * math.exp(-s / tau) for s in t]
    check(c["w(shaft) [rad/s]"], w)
    check(c["phi(shaft) [rad]"], [w0 * tau * (1 - math.exp(-s / tau)) for s in t])
    check(c["alpha(shaft) [rad/s^2]"], [-x / tau for x in w])
    check(c["tau(B1) [N*m]"], [b * x for x in w])


def test_accumulator_empties(tmp_path):
    header, c = run_csv(tmp_path, "hydraulic_rc")
    assert header == ["t [s]", "p(chamber) [Pa]", "q(ORF) [m^3/s]", "a(chamber) [Pa/s]",
                      "x(ORF) [m^3]"]
    C, R, p0 = 2e-11, 5e9, 2e5          # 2 bar = 2e5 Pa
    tau = R * C
    t = c["t [s]"]
    p = [p0 * math.exp(-s / tau) for s in t]
    check(c["p(chamber) [Pa]"], p)
    check(c["q(ORF) [m^3/s]"], [x / R for x in p])
    check(c["a(chamber) [Pa/s]"], [-x / tau for x in p])
    check(c["x(ORF) [m^3]"], [C * p0 * (1 - math.exp(-s / tau)) for s in t])


def test_heat_capacity_heated_to_ambient(tmp_path):
    header, c = run_csv(tmp_path, "thermal_rc")
    assert header == ["t [s]", "T(case) [K]", "heat(Rth) [W]", "T(case, air) [K]", "a(case) [K/s]"]
    C, R, P, Ta = 10.0, 2.0, 10.0, 293.15
    tau = R * C
    t = c["t [s]"]
    rise = [P * R * (1 - math.exp(-s / tau)) for s in t]
    check(c["T(case) [K]"], [Ta + d for d in rise])
    # the rise itself, not only the absolute temperature (whose peak hides errors 15x)
    check([x - Ta for x in c["T(case) [K]"]], rise)
    check(c["T(case, air) [K]"], rise)
    check(c["heat(Rth) [W]"], [d / R for d in rise])
    check(c["a(case) [K/s]"], [P / C * math.exp(-s / tau) for s in t])
    assert c["T(case) [K]"][0] == pytest.approx(293.15, rel=1e-12)


@pytest.mark.parametrize("name, pole, gain", [
    ("spin_down", -0.25 / 0.5, 1 / 0.25),        # w/tau: 1/(J s + b)
    ("hydraulic_rc", -1 / (5e9 * 2e-11), 5e9),   # p/q: R/(R C s + 1)
    ("thermal_rc", -1 / 20.0, 2.0),              # T/P: Rth/(Rth C s + 1)
])
def test_transfer_functions(name, pole, gain):
    """`netsim tf` of each example: one real pole at −1/τ and the DC gain of its closed form."""
    import json

    r = run_netsim(["tf", EXAMPLES / f"{name}.yaml", "--json"])
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert len(out["poles"]) == 1
    assert out["poles"][0][0] == pytest.approx(pole, rel=1e-9)
    assert out["poles"][0][1] == 0.0
    assert out["num"][-1] / out["den"][-1] == pytest.approx(gain, rel=1e-9)


# The T-kind types of the new domains, inline: J on a torsion spring k from w0 swings as
# w = w0·cos(ωn t), ωn = √(k/J), and the spring's torque is tau = k·φ = w0·√(k·J)·sin(ωn t);
# a fluid inertance I discharging a capacitance C from p0: p = p0·cos(ωn t), ωn = 1/√(I·C),
# q = p0·√(C/I)·sin(ωn t).
TORSION = """\
netsim: 1
elements:
  J1: {type: inertia, nodes: [hub], J: 0.02 kg*m^2}
  K1: {type: torsion_spring, nodes: [hub, ground], k: 8 N*m/rad}
analyses:
  transient: {stop: 1 s, step: 1 ms, rtol: 1e-10, initial: {w(hub): 3 rad/s}}
probes: [w(hub), tau(K1)]
"""
SLOSH = """\
netsim: 1
elements:
  C1: {type: fluid_capacitance, nodes: [tank], C: 1e-9 m^3/Pa}
  L1: {type: fluid_inertance, nodes: [tank, ground], I: 4e6 Pa*s^2/m^3}
analyses:
  transient: {stop: 1 s, step: 1 ms, rtol: 1e-10, initial: {p(tank): 1e5 Pa}}
probes: [p(tank), q(L1)]
"""


def test_torsion_spring_and_fluid_inertance_oscillate():
    import numpy as np

    from conftest import check_probe, simulate

    res = simulate(TORSION)
    t = np.asarray(res.t)
    wn = math.sqrt(8 / 0.02)
    check_probe(res, "w(hub)", 3 * np.cos(wn * t))
    check_probe(res, "tau(K1)", 3 * math.sqrt(8 * 0.02) * np.sin(wn * t))
    res = simulate(SLOSH)
    t = np.asarray(res.t)
    wn = 1 / math.sqrt(4e6 * 1e-9)
    check_probe(res, "p(tank)", 1e5 * np.cos(wn * t))
    check_probe(res, "q(L1)", 1e5 * math.sqrt(1e-9 / 4e6) * np.sin(wn * t))


# The across sources of the new domains. An angle source phi = A·sin(Ω t) on a damper b to
# ground imposes w = A·Ω·cos(Ω t) and the damper's torque b·w; a pressure step P at t0
# through R into C gives p = P·(1 − exp(−(t − t0)/(RC))) after t0, q(R) = (P − p)/R.
SOURCES = """\
netsim: 1
elements:
  S1: {type: angle_source, nodes: [arm, ground],
       waveform: {shape: sine, amplitude: 0.3 rad, frequency: 5 rad/s}}
  B1: {type: rotary_damper, nodes: [arm, ground], b: 2 N*m*s/rad}
  P1: {type: pressure_source, nodes: [line, ground],
       waveform: {shape: step, value: 3 bar, at: 0.1 s}}
  R1: {type: fluid_resistance, nodes: [line, tank], R: 1e9 Pa*s/m^3}
  C1: {type: fluid_capacitance, nodes: [tank], C: 1e-10 m^3/Pa}
analyses:
  transient: {stop: 1 s, step: 1 ms, rtol: 1e-10}
probes: [w(arm), phi(arm), tau(B1), p(tank), q(R1)]
"""


def test_angle_and_pressure_sources():
    import numpy as np

    from conftest import check_probe, simulate

    res = simulate(SOURCES)
    t = np.asarray(res.t)
    check_probe(res, "w(arm)", 0.3 * 5 * np.cos(5 * t))
    check_probe(res, "phi(arm)", 0.3 * np.sin(5 * t))
    check_probe(res, "tau(B1)", 2 * 0.3 * 5 * np.cos(5 * t))
    tau = 1e9 * 1e-10
    p = np.where(t >= 0.1, 3e5 * (1 - np.exp(-(t - 0.1) / tau)), 0.0)
    check_probe(res, "p(tank)", p)
    check_probe(res, "q(R1)", np.where(t >= 0.1, (3e5 - p) / 1e9, 0.0))
