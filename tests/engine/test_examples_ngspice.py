"""The multi-domain examples (netlists/examples/, contract A5) against ngspice, through their
all-electrical mobility analogs.

Each example's mobility analog is written here by hand as a SPICE deck (scale 1: across ↔ volt,
through ↔ ampere; an inertia or mass ↔ a capacitor of the same number, a spring k ↔ an inductor
1/k, a viscous b ↔ a resistor 1/b; hydraulic and thermal elements keep their numbers). The
couplers become SPICE's controlled sources:

* a transformer of ratio n (dc_motor K, gear n, voice_coil Bl), v(a) = n·v(b), i(b) = −n·i(a):
  an E source `E a_p s b_p b_n n` with a 0 V sense source `V s a_n 0` carrying i(a), and an F
  source `F b_p b_n V −n`;
* a gyrator of constant g (piston A), i(a) = g·v(b), i(b) = −g·v(a): two G sources,
  `G a_p a_n b_p b_n g` and `G b_p b_n a_p a_n −g`.

A step at t = 0 is a DC source with `uic` (every capacitor and inductor starts at its IC, the
sources at their value: a step exactly at 0). ngspice runs as in tests/engine/test_ngspice.py
(`-b`, reltol 1e-7, abstol 1e-15, vntol 1e-12, a small TMAX), its samples interpolated linearly
onto netsim's output times.

ngspice's own error: each deck's result is first measured against the closed form (the same
state-space references as tests/engine/test_examples_multidomain.py, rewritten here), and that
measured error, with a small margin, is the tolerance of netsim against ngspice (SPICE_TOL over
the whole run, LATE_TOL after ngspice's start-up; netsim itself is within 1e-9 of the closed
form): the two agree as closely as ngspice can resolve.
"""
from __future__ import annotations

import math
import shutil

import numpy as np
import pytest
import scipy.linalg as sla

import netsim
from conftest import EXAMPLES, run_ngspice

NGSPICE = shutil.which("ngspice")

pytestmark = pytest.mark.skipif(NGSPICE is None, reason="ngspice is not installed (no `ngspice` on PATH)")


def ngspice(tmp_path, name, elements, tstop, tmax, vectors, ac=None):
    """Run a deck in batch mode; {'time': t, vector: values} of its transient (and, with
    ac = (points per decade, f_start, f_stop, vector), {'freq': f, 'ac': complex values})."""
    out, aco = tmp_path / f"{name}.txt", tmp_path / f"{name}_ac.txt"
    ctrl = ["set wr_singlescale", "set wr_vecnames", "set numdgt=15",
            f"tran {tmax!r} {tstop!r} 0 {tmax!r} uic",
            f"wrdata {out} {' '.join(vectors)}"]
    if ac:
        n, f1, f2, vec = ac
        ctrl += [f"ac dec {n} {f1!r} {f2!r}", f"wrdata {aco} real({vec}) imag({vec})"]
    deck = "\n".join([f"* {name}: netsim comparison deck (mobility analog)", *elements,
                      ".options reltol=1e-7 abstol=1e-15 vntol=1e-12 chgtol=1e-20",
                      ".control", *ctrl, ".endc", ".end", ""])
    table = run_ngspice(tmp_path, name, deck, out, timeout=300)
    assert len(table) == len(vectors) + 1, list(table)
    cols = list(table.values())
    got = {"time": cols[0], **dict(zip(vectors, cols[1:]))}
    if ac:
        d = np.loadtxt(aco, skiprows=1)
        got["freq"], got["ac"] = d[:, 0], d[:, 1] + 1j * d[:, 2]
    return got


def on(t, spice, vec):
    """ngspice's vector on netsim's output times t (linear interpolation)."""
    return np.interp(t, spice["time"], spice[vec])


def err(got, ref) -> float:
    """max |got − ref| / max |ref|."""
    return float(np.abs(np.asarray(got) - ref).max() / np.abs(ref).max())


def agree(t, got, spice, pairs, exact, tol):
    """For each (netsim probe, ngspice vector, sign): ngspice against the closed form and netsim
    (`got[probe]` on the times t) against ngspice, both below `tol` of the peak over the whole run
    and below LATE_TOL after its first tenth (past ngspice's start-up error); netsim against the
    closed form below 1e-9. Returns {probe: (ngspice's error, netsim − ngspice)}."""
    out, late = {}, t >= 0.1 * t[-1]
    for probe, vec, sign in pairs:
        s, ref = sign * on(t, spice, vec), exact[probe]
        e_spice, diff = err(s, ref), err(got[probe], s)
        assert e_spice < tol, f"ngspice {vec} vs closed form: {e_spice:.3g} of peak (stated {tol:g})"
        assert diff < tol, f"{probe} vs ngspice {vec}: {diff:.3g} of peak (tolerance {tol:g})"
        peak = np.abs(ref).max()
        e_late = np.abs(s - ref)[late].max() / peak
        d_late = np.abs(got[probe] - s)[late].max() / peak
        assert e_late < LATE_TOL, f"ngspice {vec} after t = {t[-1] / 10:g} s: {e_late:.3g} of peak"
        assert d_late < LATE_TOL, f"{probe} vs ngspice after t = {t[-1] / 10:g} s: {d_late:.3g} of peak"
        assert err(got[probe], ref) < 1e-9, probe
        out[probe] = (e_spice, diff)
    return out


def run_example(name, probes):
    """netsim's transient of an example: (its times, {probe: samples})."""
    res = netsim.simulate(netsim.load(str(EXAMPLES / f"{name}.yaml")), probes=probes)
    return res.t, {p: res[p] for p in probes}


def step_response(A, b, t):
    """x' = A·x + b from 0 on a uniform grid: z = (x, 1), z_k = e^(Â·h)·z_(k−1) (scipy's expm)."""
    n, h = len(b), t[1] - t[0]
    assert np.allclose(np.diff(t), h, rtol=1e-9, atol=0)
    Ah = np.zeros((n + 1, n + 1))
    Ah[:n, :n], Ah[:n, n] = A, b
    Phi = sla.expm(Ah * h)
    z = np.zeros((len(t), n + 1))
    z[0, n] = 1.0
    for k in range(1, len(t)):
        z[k] = Phi @ z[k - 1]
    return z[:, :n].T


def transformer(name, a_p, a_n, b_p, b_n, n):
    """An ideal transformer v(a) = n·v(b), i(b) = −n·i(a): E, its 0 V sense source, F."""
    return [f"E{name} {a_p} s{name} {b_p} {b_n} {n!r}",
            f"Vs{name} s{name} {a_n} DC 0",
            f"F{name} {b_p} {b_n} Vs{name} {-n!r}"]


def gyrator(name, a_p, a_n, b_p, b_n, g):
    """An ideal gyrator i(a) = g·v(b), i(b) = −g·v(a): two G sources."""
    return [f"Ga{name} {a_p} {a_n} {b_p} {b_n} {g!r}",
            f"Gb{name} {b_p} {b_n} {a_p} {a_n} {-g!r}"]


# ngspice's error against the closed form, measured (ngspice-39, these decks and TMAX; max over
# each deck's probes, of the probe's peak): over the whole run it sits at the first samples, where
# `uic` starts the integration (i(La) 2.2e-5, p(chamber) 7.1e-6, v(plus) 4.0e-7, T(die) − Ta 1.0e-4,
# all at t = 0); after the first tenth of the run it is below 4.3e-8 everywhere (the loudspeaker's
# sine, TMAX-limited). The tolerances are those bounds with a margin of 2.5 to 3.
SPICE_TOL = {"dc_motor_gear": 6e-5, "loudspeaker": 1e-6, "hydraulic_cylinder": 2e-5,
             "thermal_ladder": 3e-4}
LATE_TOL = 1e-7


def test_dc_motor_gear_vs_ngspice(tmp_path):
    """The motor drive's analog: 12 V into Ra, La, the motor as a transformer K, the rotor a
    capacitor Jm, the gear a transformer n, the load a capacitor JL beside a resistor 1/BL.
    TMAX 1 µs (tau_e = 0.5 ms)."""
    Vs, Ra, La, K, Jm, n, JL, BL = 12.0, 2.0, 1e-3, 0.05, 5e-6, 10.0, 2e-3, 1e-3
    spice = ngspice(tmp_path, "dcm", [
        f"V1 in 0 DC {Vs!r}",
        f"Ra in arm {Ra!r}",
        f"La arm emf {La!r} IC=0",
        *transformer("M", "emf", "0", "rotor", "0", K),
        f"CJm rotor 0 {Jm!r} IC=0",
        *transformer("G", "rotor", "0", "load", "0", n),
        f"CJL load 0 {JL!r} IC=0",
        f"RBL load 0 {1 / BL!r}",
    ], tstop=0.1, tmax=1e-6, vectors=["v(rotor)", "v(load)", "i(La)", "v(emf)", "i(VsM)"])
    t, got = run_example("dc_motor_gear", ["w(rotor)", "w(load)", "i(La)", "v(M.a)", "i(M.a)"])
    Jeff, Beff = Jm + JL / n ** 2, BL / n ** 2
    A = np.array([[-Ra / La, -K / La], [K / Jeff, -Beff / Jeff]])
    i, w = step_response(A, np.array([Vs / La, 0.0]), t)
    exact = {"w(rotor)": w, "w(load)": w / n, "i(La)": i, "v(M.a)": K * w, "i(M.a)": i}
    agree(t, got, spice, [("w(rotor)", "v(rotor)", 1), ("w(load)", "v(load)", 1),
                          ("i(La)", "i(La)", 1), ("v(M.a)", "v(emf)", 1), ("i(M.a)", "i(VsM)", 1)],
          exact, SPICE_TOL["dc_motor_gear"])


def test_loudspeaker_vs_ngspice(tmp_path):
    """The loudspeaker's analog: the bench's sine current into Re, Le, the voice coil a transformer
    Bl, the cone a capacitor Mms beside an inductor Cms and a resistor 1/Rms. TMAX 1 µs; and
    ngspice's ac analysis of v(plus) per ampere (its Z(f), 20 points per decade, 5 Hz .. 5 kHz)
    against the formula and netsim's frequency response."""
    Re, Le, Bl, Mms, Cms, Rms, I = 5.6, 0.4e-3, 6.5, 12e-3, 1e-3, 1.2, 0.1
    ws = 1 / math.sqrt(Mms * Cms)
    spice = ngspice(tmp_path, "spk", [
        f"I1 0 plus SIN(0 {I!r} {ws / (2 * math.pi)!r}) AC 1",
        f"Re plus coil {Re!r}",
        f"Le coil emf {Le!r} IC=0",
        *transformer("VC", "emf", "0", "cone", "0", Bl),
        f"CM cone 0 {Mms!r} IC=0",
        f"LK cone 0 {Cms!r} IC=0",
        f"RB cone 0 {1 / Rms!r}",
    ], tstop=0.2, tmax=1e-6, vectors=["v(plus)", "v(cone)", "i(LK)"], ac=(20, 5.0, 5000.0, "v(plus)"))
    t, got = run_example("loudspeaker", ["v(plus)", "v(cone)", "f(Kms)"])
    A = np.array([[-Rms / Mms, -1 / Mms], [1 / Cms, 0.0]])
    Y = np.linalg.solve(1j * ws * np.eye(2) - A, np.array([Bl / Mms, 0.0]) * I)
    Phi, hom = sla.expm(A * (t[1] - t[0])), np.zeros((2, len(t)))
    hom[:, 0] = -np.imag(Y)
    for k in range(1, len(t)):
        hom[:, k] = Phi @ hom[:, k - 1]
    v, fk = np.imag(Y[:, None] * np.exp(1j * ws * t)[None, :]) + hom
    i = I * np.sin(ws * t)
    exact = {"v(cone)": v, "f(Kms)": fk, "v(plus)": Re * i + Le * I * ws * np.cos(ws * t) + Bl * v}
    # the spring force is the analog inductor's current (SPICE's i(LK) flows cone -> 0 through it)
    agree(t, got, spice, [("v(plus)", "v(plus)", 1), ("v(cone)", "v(cone)", 1), ("f(Kms)", "i(LK)", 1)],
          exact, SPICE_TOL["loudspeaker"])
    # ac: the direct solve of ngspice and of netsim against the formula, at ngspice's frequencies
    from netsim.analysis.responses import frequency_response

    f = spice["freq"]
    jw = 2j * np.pi * f
    Z = Re + jw * Le + Bl ** 2 / (jw * Mms + Rms + 1 / (Cms * jw))
    assert len(f) == 61
    e_spice = float(np.abs(spice["ac"] - Z).max() / np.abs(Z).min())
    assert e_spice < 1e-9, f"ngspice's ac Z(f): {e_spice:.3g} relative"
    H, _, _ = frequency_response(netsim.load(str(EXAMPLES / "loudspeaker.yaml")), f, "amp", ["v(plus)"])
    assert float(np.abs(H[0] - spice["ac"]).max() / np.abs(Z).min()) < 1e-9


def test_hydraulic_cylinder_vs_ngspice(tmp_path):
    """The cylinder's analog: the 10 bar supply a voltage source, the orifice a resistor R, the
    accumulator a capacitor C, the piston a gyrator A (two G sources), the load a capacitor m
    beside an inductor 1/k. TMAX 20 µs."""
    ps, R, C, Ap, m, k = 1e6, 1e9, 2.5e-11, 1e-3, 100.0, 2e4
    spice = ngspice(tmp_path, "hyd", [
        f"V1 supply 0 DC {ps!r}",
        f"RORF supply chamber {R!r}",
        f"CACC chamber 0 {C!r} IC=0",
        *gyrator("P", "chamber", "0", "rod", "0", Ap),
        f"CM rod 0 {m!r} IC=0",
        f"LK rod 0 {1 / k!r} IC=0",
    ], tstop=1.5, tmax=2e-5, vectors=["v(chamber)", "v(rod)", "i(LK)"])
    t, got = run_example("hydraulic_cylinder", ["p(chamber)", "v(rod)", "f(K)"])
    A = np.array([[-1 / (R * C), -Ap / C, 0.0], [Ap / m, 0.0, -k / m], [0.0, 1.0, 0.0]])
    p, v, x = step_response(A, np.array([ps / (R * C), 0.0, 0.0]), t)
    exact = {"p(chamber)": p, "v(rod)": v, "f(K)": k * x}
    agree(t, got, spice, [("p(chamber)", "v(chamber)", 1), ("v(rod)", "v(rod)", 1), ("f(K)", "i(LK)", 1)],
          exact, SPICE_TOL["hydraulic_cylinder"])


def test_thermal_ladder_vs_ngspice(tmp_path):
    """The heat sink's analog: the 20 W a current source, the heat capacities capacitors from
    ground (absolute zero) starting at 293.15 V, the thermal resistances resistors, the room a
    293.15 V source. TMAX 10 ms; the rise above ambient compared (its peak 40 K)."""
    P, Ta = 20.0, 293.15
    Cs, Rs = [0.5, 5.0, 40.0, 120.0], [0.5, 0.2, 0.3, 1.0]
    nodes = ["die", "case", "base", "fins", "air"]
    deck = [f"I1 0 die DC {P!r}", f"Vamb air 0 DC {Ta!r}"]
    deck += [f"C{j + 1} {nodes[j]} 0 {c!r} IC={Ta!r}" for j, c in enumerate(Cs)]
    deck += [f"R{j + 1} {nodes[j]} {nodes[j + 1]} {r!r}" for j, r in enumerate(Rs)]
    spice = ngspice(tmp_path, "th", deck, tstop=900.0, tmax=1e-2,
                    vectors=[f"v({n})" for n in nodes[:4]])
    t, got = run_example("thermal_ladder", [f"T({n})" for n in nodes[:4]])
    G = np.zeros((4, 4))
    for j, r in enumerate(Rs):
        G[j, j] += 1 / r
        if j < 3:
            G[j + 1, j + 1] += 1 / r
            G[j, j + 1] -= 1 / r
            G[j + 1, j] -= 1 / r
    theta = step_response(-np.linalg.solve(np.diag(Cs), G), np.array([P / Cs[0], 0, 0, 0]), t)
    for n in nodes[:4]:                     # compare the rises: T − Ta on both sides
        got[f"T({n})"] = got[f"T({n})"] - Ta
        spice[f"v({n})"] = spice[f"v({n})"] - Ta
    exact = {f"T({n})": theta[j] for j, n in enumerate(nodes[:4])}
    agree(t, got, spice, [(f"T({n})", f"v({n})", 1) for n in nodes[:4]], exact,
          SPICE_TOL["thermal_ladder"])
