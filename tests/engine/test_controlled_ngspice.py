"""Controlled sources and coupled inductors (contract A2) against independent references.

- A sky-hook damper, a force source controlled by the body's velocity, against a plain damper
  to ground (the same law: a through source pushes into its second node, so a force of value
  c·v(body) from body into ground is a damper b = c to ground) and against the closed form of
  the mass-spring-damper driven by a ramp through the spring.
- SPICE's E, G, H, F and K elements (netsim's vcvs, vccs, ccvs, cccs, mutual_inductance) in
  circuits run by ngspice (batch mode, the deck `netsim spice` writes of the very netlist netsim
  runs, as in tests/engine/test_ngspice.py: reltol 1e-7, TMAX 0.1 µs, `uic`). Tolerance: 5e-6 of each probe's peak, measured against
  ngspice's own error: ngspice at TMAX 0.1 µs differs from ngspice at 25 ns by up to 1.6e-6 of
  peak on these circuits (its trapezoidal error, which falls 16-fold at a quarter of the step),
  netsim from ngspice at 0.1 µs by up to 1.7e-6 and from ngspice at 25 ns by up to 1.1e-7; so
  the disagreement is ngspice's error, and the tolerance is three times it.
- k = 1 (an ideal coupling): ngspice cannot run it (its inductance matrix is singular: it
  returns peaks 1e-5 to 1e-10 of the true ones, and at k = 1 − 1e-8 it diverges), so the
  reference is (a) the direct calculation of the ideal transformer with magnetising inductance L1 and turns
  ratio n = √(L2/L1), a two-state ODE integrated by scipy (tolerance 1e-10; measured 2e-12),
  and (b) ngspice at k = 1 − 1e-5 and 1 − 1e-6 extrapolated linearly to k = 1 (its error is
  first order in 1 − k: 5e-3 of peak at 1 − 1e-4, 5e-5 at 1 − 1e-6), tolerance 3e-5 (measured
  1.2e-5: the extrapolation's second-order remainder and ngspice's own error).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import netsim
from test_ngspice import NGSPICE, spice_of

TOL = 5e-6
TMAX = 1e-7
STOP = 4e-3
PULSE_YAML = ("{shape: pulse, low: 0 V, high: 1 V, delay: 0.1 ms, rise: 20 us, fall: 20 us,"
              " width: 0.5 ms, period: 2 ms}")

needs_ngspice = pytest.mark.skipif(NGSPICE is None, reason="ngspice is not installed")


def circuit(body: str, probes) -> "netsim.Network":
    """A circuit driven by V1 = the pulse at node `in`, loaded (netsim runs it, and
    ngspice the deck `netsim spice` writes of it)."""
    net = netsim.loads(f"""\
netsim: 1
name: controlled
elements:
  V1: {{type: voltage_source, nodes: [in, 0], waveform: {PULSE_YAML}}}
{body}
probes: [{', '.join(f'"{p}"' for p in probes)}]
analyses:
  transient: {{stop: {STOP!r} s, step: 2 us, rtol: 1e-10}}
""", file="controlled.yaml")
    return net


def error(res, probe, ref_t, ref) -> float:
    """max |netsim − reference (linearly interpolated onto netsim's times)| / peak."""
    r = np.interp(res.t, ref_t, ref)
    return float(np.abs(res[probe] - r).max() / np.abs(r).max())


def against_ngspice(tmp_path, name, net, probes, tol=TOL):
    """netsim's run of `net` against ngspice's run of the writer's deck of it (TMAX 0.1 µs):
    each of `probes` (all saved by the deck) within `tol` of its peak; returns netsim's run."""
    res = netsim.simulate(net)
    spice = spice_of(tmp_path, net, name, TMAX)
    for probe in probes:
        assert probe in spice, f"{name}: the deck saves no vector of {probe}"
        err = error(res, probe, spice["time"], spice[probe])
        assert err < tol, f"{name}: {probe} vs ngspice: {err:.3g} of peak (tolerance {tol:g})"
    return res


# --- the sky-hook damper -----------------------------------------------------------------------

SKY = """\
netsim: 1
name: skyhook
elements:
  M: {type: mass, nodes: [body], m: 2 kg}
  K: {type: spring, nodes: [body, base], k: 800 N/m}
  Y: {type: velocity_source, nodes: [base, ground], waveform: {shape: step, value: 0.1 m/s}}
  DAMPER
probes: [v(body), x(body), f(K)]
analyses:
  transient: {stop: 1 s, step: 1 ms, rtol: 1e-10}
"""
M, K, C, V = 2.0, 800.0, 30.0, 0.1


@pytest.mark.parametrize("nodes, gain", [("[body, ground]", "30 N*s/m"),
                                         ("[ground, body]", "-30 N*s/m")])
def test_skyhook_is_a_damper_to_ground(nodes, gain):
    """`force_source [body, ground], control: v(body), gain: c` (or the source turned round
    with gain −c: the force −c·v(body) into body) against `damper [body, ground], b: c`: the
    same equations, so equal to 1e-12 of each probe's peak (measured: 0)."""
    sky = netsim.simulate(netsim.loads(SKY.replace(
        "DAMPER", f"F: {{type: force_source, nodes: {nodes}, control: v(body), gain: {gain}}}")))
    plain = netsim.simulate(netsim.loads(SKY.replace(
        "DAMPER", "D: {type: damper, nodes: [body, ground], b: 30 N*s/m}")))
    for p in ("v(body)", "x(body)", "f(K)"):
        assert np.abs(sky[p] - plain[p]).max() <= 1e-12 * np.abs(plain[p]).max(), p


def test_skyhook_closed_form():
    """m·ẍ + c·ẋ + k·x = k·V·t from rest (the base ramps at V = 0.1 m/s through the spring):
    x = V·t − cV/k + e^(−σt)(A cos ωd·t + B sin ωd·t), A = cV/k, B = (σA − V)/ωd; the
    sky-hook run against it to 1e-10 of each probe's peak (rtol 1e-10; measured 6e-13)."""
    res = netsim.simulate(netsim.loads(SKY.replace(
        "DAMPER", "F: {type: force_source, nodes: [body, ground], control: v(body), gain: 30 N*s/m}")))
    t = res.t
    w = math.sqrt(K / M)
    sigma = C / (2 * M)
    wd = math.sqrt(w * w - sigma * sigma)
    A = C * V / K
    B = (sigma * A - V) / wd
    e, c, s = np.exp(-sigma * t), np.cos(wd * t), np.sin(wd * t)
    x = V * t - A + e * (A * c + B * s)
    v = V + e * ((wd * B - sigma * A) * c - (sigma * B + wd * A) * s)
    for probe, ref in (("x(body)", x), ("v(body)", v), ("f(K)", K * (x - V * t))):
        err = np.abs(res[probe] - ref).max() / np.abs(ref).max()
        assert err < 1e-10, f"{probe}: {err:.3g} of peak"


# --- SPICE's E, G, H, F ------------------------------------------------------------------------

@needs_ngspice
def test_vcvs_and_vccs_vs_ngspice(tmp_path):
    """E (gain 3, controlled by an RC node) driving an RLC, and G (2 mA/V of the inductor's
    voltage, pushing into node e) into an RC: every node, the inductor's current and the E's
    own current (SPICE's sign: p to n through the source). Tolerance 5e-6 of peak."""
    net = circuit("""\
  R1: {type: resistor, nodes: [in, a], R: 1 kohm}
  C1: {type: capacitor, nodes: [a, 0], C: 100 nF}
  E1: {type: vcvs, nodes: [b, 0], control: v(a), gain: 3}
  R2: {type: resistor, nodes: [b, c], R: 200 ohm}
  L1: {type: inductor, nodes: [c, d], L: 10 mH}
  C2: {type: capacitor, nodes: [d, 0], C: 1 uF}
  G1: {type: vccs, nodes: [0, e], control: "v(c, d)", gain: 2 mA/V}
  R3: {type: resistor, nodes: [e, 0], R: 1 kohm}
  C3: {type: capacitor, nodes: [e, 0], C: 1 uF}""",
                  ["v(a)", "v(b)", "v(d)", "v(e)", "i(L1)", "i(E1)"])
    against_ngspice(tmp_path, "vcvs_vccs", net, ("v(a)", "v(b)", "v(d)", "v(e)", "i(L1)", "i(E1)"))


CCXS = """\
  R1: {type: resistor, nodes: [in, a], R: 100 ohm}
  L1: {type: inductor, nodes: [a, s], L: 10 mH}
  Vs: {type: voltage_source, nodes: [s, 0], waveform: 0 V}
  H1: {type: ccvs, nodes: [b, 0], control: SENSE, gain: 50 ohm}
  R2: {type: resistor, nodes: [b, c], R: 100 ohm}
  C1: {type: capacitor, nodes: [c, 0], C: 1 uF}
  F1: {type: cccs, nodes: [0, d], control: SENSE, gain: 2}
  R3: {type: resistor, nodes: [d, 0], R: 100 ohm}
  C2: {type: capacitor, nodes: [d, 0], C: 1 uF}"""


@needs_ngspice
@pytest.mark.parametrize("sense", ["i(Vs)", "i(L1)"])
def test_ccvs_and_cccs_vs_ngspice(tmp_path, sense):
    """H (50 Ω of the current through a 0 V sense source) and F (twice it, pushing into node
    d): every node and current, H's and F's own currents included. netsim may sense the current of any
    element: controlled by i(L1), the same current (the writer senses it with a 0 V source in
    series with L1), it must match.
    Tolerance 5e-6 of peak."""
    probes = ["v(b)", "v(c)", "v(d)", "i(L1)", "i(Vs)", "i(H1)", "i(F1)"]
    res = against_ngspice(tmp_path, "ccvs_cccs", circuit(CCXS.replace("SENSE", sense), probes),
                          probes)
    # i(F1) (ngspice's @f1[i]) is the source's own value, 2·i(Vs)
    assert np.abs(res["i(F1)"] - 2 * res["i(Vs)"]).max() <= 1e-12 * np.abs(res["i(F1)"]).max()


# --- SPICE's K ---------------------------------------------------------------------------------

R1, L1, L2, R2, C2 = 10.0, 10e-3, 40e-3, 100.0, 100e-9
PROBES_K = ["v(a)", "v(b)", "i(L1)", "i(L2)"]


def coupled(k) -> str:
    return f"""\
  R1: {{type: resistor, nodes: [in, a], R: {R1!r} ohm}}
  L1: {{type: inductor, nodes: [a, 0], L: {L1!r} H}}
  L2: {{type: inductor, nodes: [b, 0], L: {L2!r} H}}
  R2: {{type: resistor, nodes: [b, 0], R: {R2!r} ohm}}
  C2: {{type: capacitor, nodes: [b, 0], C: {C2!r} F}}
  K1: {{type: mutual_inductance, inductors: [L1, L2], k: {k!r}}}"""


@needs_ngspice
@pytest.mark.parametrize("k", [0.9, -0.9, 0.3])
def test_mutual_inductance_vs_ngspice(tmp_path, k):
    """A pulse into L1 (10 mH, through 10 Ω), L2 (40 mH) loaded by 100 Ω ∥ 100 nF, coupled by
    k (negative: the dots on opposite ends, as in SPICE); both voltages and currents.
    Tolerance 5e-6 of peak."""
    against_ngspice(tmp_path, f"mutual_{k:+.1f}", circuit(coupled(k), PROBES_K), PROBES_K)


def pulse(t: float) -> float:
    """V1's pulse (0 to 1 V, delay 0.1 ms, rise and fall 20 µs, width 0.5 ms, period 2 ms)
    at time t."""
    if t < 0.1e-3:
        return 0.0
    return float(np.interp((t - 0.1e-3) % 2e-3, [0, 20e-6, 520e-6, 540e-6, 2e-3], [0, 1, 1, 0, 0]))


def ideal_transformer(t):
    """The k = 1 circuit calculated directly: an ideal transformer of ratio n = √(L2/L1) with
    magnetising inductance L1 on the primary. States: the magnetising current im = i1 + n·i2
    and v(b) = n·v(a); R1·n·C2·dv(b)/dt = V − R1·im − v(b)·(1/n + R1·n/R2), L1·dim/dt = v(a).
    Integrated by scipy (Radau, rtol 1e-12) piecewise between the pulse's corners.
    Returns {probe: values at t}."""
    from scipy.integrate import solve_ivp

    n = math.sqrt(L2 / L1)

    def rhs(s, y):
        im, vb = y
        return [vb / n / L1, (pulse(s) - R1 * im - vb * (1 / n + R1 * n / R2)) / (R1 * n * C2)]

    corners = [0.0, 0.1e-3, 0.12e-3, 0.62e-3, 0.64e-3, 2.1e-3, 2.12e-3, 2.62e-3, 2.64e-3, STOP]
    y, parts = [0.0, 0.0], []
    for a, b in zip(corners, corners[1:]):
        m = (t >= a) & ((t < b) if b < STOP else (t <= b))
        sol = solve_ivp(rhs, (a, b), y, method="Radau", rtol=1e-12, atol=1e-16, t_eval=t[m],
                        dense_output=True)
        parts.append(sol.y)
        y = sol.sol(b)
    im, vb = np.hstack(parts)
    dvb = np.array([rhs(s, yy)[1] for s, yy in zip(t, zip(im, vb))])
    i2 = -(vb / R2 + C2 * dvb)
    return {"v(a)": vb / n, "v(b)": vb, "i(L1)": im - n * i2, "i(L2)": i2}


def test_ideal_coupling_vs_direct_calculation():
    """k = 1 against the ideal transformer calculated directly: tolerance 1e-10 of peak."""
    res = netsim.simulate(circuit(coupled(1.0), PROBES_K))
    ref = ideal_transformer(res.t)
    for p in PROBES_K:
        err = np.abs(res[p] - ref[p]).max() / np.abs(ref[p]).max()
        assert err < 1e-10, f"{p}: {err:.3g} of peak"


@needs_ngspice
def test_ideal_coupling_vs_ngspice_extrapolated(tmp_path):
    """k = 1 against ngspice at k = 1 − 1e-5 and 1 − 1e-6, extrapolated linearly in 1 − k to
    k = 1 (ngspice cannot run k = 1 itself). Tolerance 3e-5 of peak."""
    res = netsim.simulate(circuit(coupled(1.0), PROBES_K))
    runs = [spice_of(tmp_path, circuit(coupled(1 - 10.0 ** -j), PROBES_K), f"k{j}", TMAX)
            for j in (5, 6)]
    for p in PROBES_K:
        r5, r6 = (np.interp(res.t, r["time"], r[p]) for r in runs)
        ref = (10 * r6 - r5) / 9
        err = np.abs(res[p] - ref).max() / np.abs(ref).max()
        assert err < 3e-5, f"{p}: {err:.3g} of peak"
