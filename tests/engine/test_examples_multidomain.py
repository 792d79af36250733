"""The multi-domain examples of netlists/examples/ (contract A5) against references written here.

Each reference is derived in this file from the physics, with numpy/scipy and no netsim code:

* dc_motor_gear: armature Ra, La; motor constant K; rotor Jm, gear n, load JL, BL. Referred to
  the rotor, Jeff = Jm + JL/n², Beff = BL/n²; La·i' = Vs − Ra·i − K·w, Jeff·w' = K·i − Beff·w.
  From rest, with s1, s2 the roots of s² + (Ra/La + Beff/Jeff)·s + (Ra·Beff + K²)/(La·Jeff):
  w(t) = w∞·[1 + (s2·e^(s1·t) − s1·e^(s2·t))/(s1 − s2)], w∞ = K·Vs/(Ra·Beff + K²),
  i(t) = (Jeff·w' + Beff·w)/K. Tolerance 1e-9 of the peak (the netlist asks rtol 1e-10).
* loudspeaker: Z(f) = Re + jωLe + (Bl)²/Zm, Zm = jωMms + Rms + Kms/(jω), at the ac analysis's
  200 frequencies, to 1e-9 relative; its peak at the mechanical resonance 1/(2π√(Mms·Cms)).
  The transient (a sine current from rest) against the exact solution of the cone's 2-state
  model: a particular solution from the complex amplitude plus the homogeneous e^(At) part.
* hydraulic_cylinder: C·p' = (ps − p)/R − A·v, m·v' = A·p − k·x, x' = v, a supply step ps:
  x(t) by scipy's expm (the input step as one more state), to 1e-9 of each probe's peak; the modes against
  the eigenvalues of the same matrix.
* thermal_ladder: C·θ' = −G·θ + P·e1 (θ = T − Ta, G the ladder's conductance matrix, written
  here): θ(t) = V·diag((e^(λt) − 1)/λ)·V⁻¹·C⁻¹·P·e1 by the eigen-decomposition of −C⁻¹G, to 1e-9
  of the rise's peak (the rise, not the absolute temperature, whose 293 K would hide errors).

Power: every coupler is lossless, v(X.a)·i(X.a) + v(X.b)·i(X.b) = 0; over each run its sum
stays below 1e-12 of the ports' peak power. And `netsim check` gives each example 0 warnings.
"""
from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
import scipy.linalg as sla

import netsim
from conftest import EXAMPLES, rel_err, run

TOL = 1e-9          # of the reference's peak (the tolerance; the netlists ask rtol 1e-10)
POWER_TOL = 1e-12   # of the ports' peak power
COUPLERS = {"dc_motor_gear": ["M", "G"], "loudspeaker": ["VC"], "hydraulic_cylinder": ["P"],
            "thermal_ladder": []}


def ports(couplers):
    """The four probes of each coupler's power balance."""
    return [f"{q}({x}.{p})" for x in couplers for p in "ab" for q in "vi"]


def simulate(name, probes):
    """An example's own transient, with its probes plus `probes`."""
    net = netsim.load(str(EXAMPLES / f"{name}.yaml"))
    return netsim.simulate(net, probes=list(dict.fromkeys([p.text for p in net.probes] + probes)))


def check(res, probe, ref, tol=TOL):
    err = rel_err(res[probe], ref)
    assert err < tol, f"{probe}: error {err:.3g} of peak (tolerance {tol:g})"
    return err


def assert_lossless(res, couplers):
    """Σ over a coupler's two ports of across·through is 0 to POWER_TOL of its peak port power."""
    for x in couplers:
        pa = res[f"v({x}.a)"] * res[f"i({x}.a)"]
        pb = res[f"v({x}.b)"] * res[f"i({x}.b)"]
        peak = max(np.abs(pa).max(), np.abs(pb).max())
        assert peak > 0, f"{x} carries no power: the check would be empty"
        worst = np.abs(pa + pb).max() / peak
        assert worst < POWER_TOL, f"{x}: power imbalance {worst:.3g} of the peak port power"


@pytest.mark.parametrize("name", sorted(COUPLERS))
def test_check_has_no_warnings(name):
    status, out, err = run(["check", EXAMPLES / f"{name}.yaml"])
    assert status == 0, err
    assert "warning" not in err and "0 warnings; ready for netsim run" in out, out + err


# ------------------------------------------------------------------------------ DC motor + gear

def test_dc_motor_gear_speed_step_response():
    Vs, Ra, La, K, Jm, n, JL, BL = 12.0, 2.0, 1e-3, 0.05, 5e-6, 10.0, 2e-3, 1e-3
    Jeff, Beff = Jm + JL / n ** 2, BL / n ** 2
    tau_e, tau_m = La / Ra, Ra * Jeff / K ** 2
    assert math.isclose(tau_e, 5e-4) and math.isclose(tau_m, 0.02)
    # the characteristic polynomial's roots (real: the drive is overdamped)
    b1, b0 = Ra / La + Beff / Jeff, (Ra * Beff + K * K) / (La * Jeff)
    disc = math.sqrt(b1 * b1 - 4 * b0)
    s1, s2 = (-b1 + disc) / 2, (-b1 - disc) / 2
    w_inf = K * Vs / (Ra * Beff + K * K)
    res = simulate("dc_motor_gear", ports(COUPLERS["dc_motor_gear"]) + ["tau(G.b)", "phi(load)"])
    t = res.t
    assert t[-1] == pytest.approx(5 * tau_m) and len(t) == 1001
    e1, e2 = np.exp(s1 * t), np.exp(s2 * t)
    w = w_inf * (1 + (s2 * e1 - s1 * e2) / (s1 - s2))
    dw = w_inf * s1 * s2 * (e1 - e2) / (s1 - s2)
    i = (Jeff * dw + Beff * w) / K
    phi = w_inf * (t + (s2 / s1 * (e1 - 1) - s1 / s2 * (e2 - 1)) / (s1 - s2))   # ∫ w dt
    check(res, "w(rotor)", w)
    check(res, "w(load)", w / n)
    check(res, "phi(load)", phi / n)
    check(res, "i(La)", i)
    check(res, "v(M.a)", K * w)                   # the back-EMF
    check(res, "tau(M.b)", -K * i)                # port b's through: into the motor from the rotor
    check(res, "tau(G.b)", -n * res["tau(G.a)"])  # the gear multiplies the torque by n
    assert abs(w[-1] - w_inf) < 1e-2 * w_inf     # the run reaches its steady state
    assert_lossless(res, COUPLERS["dc_motor_gear"])
    # the transfer function Vs -> w(load): poles s1, s2 (about −1/tau_m, −1/tau_e), DC gain w∞/(n·Vs)
    status, out, err = run(["tf", EXAMPLES / "dc_motor_gear.yaml", "--json"])
    assert status == 0, err
    tf = json.loads(out)
    poles = sorted(complex(*p).real for p in tf["poles"])
    assert poles == pytest.approx([s2, s1], rel=1e-9) and all(p[1] == 0 for p in tf["poles"])
    assert tf["num"][-1] / tf["den"][-1] == pytest.approx(w_inf / (n * Vs), rel=1e-9)
    assert abs(s1 * tau_m + 1) < 0.05 and abs(s2 * tau_e + 1) < 0.05


def test_dc_motor_gear_against_expm_of_the_state_matrix():
    """The same step response from scipy's expm of the hand-written 2x2 state matrix (the second
    reference the issue names), on the rotor speed and the current."""
    Vs, Ra, La, K, Jm, n, JL, BL = 12.0, 2.0, 1e-3, 0.05, 5e-6, 10.0, 2e-3, 1e-3
    Jeff, Beff = Jm + JL / n ** 2, BL / n ** 2
    A = np.array([[-Ra / La, -K / La], [K / Jeff, -Beff / Jeff]])
    b = np.array([Vs / La, 0.0])
    res = simulate("dc_motor_gear", [])
    x = step_response(A, b, res.t)
    check(res, "i(La)", x[:, 0])
    check(res, "w(rotor)", x[:, 1])


def step_response(A, b, t):
    """x(t_k) of x' = A·x + b (b constant) from x(0) = 0 on a uniform grid t: the input as one more
    state (Â = [[A, b], [0, 0]]) and the exact one-step propagator Φ = e^(Â·h) by scipy's expm,
    applied sample after sample (rounding grows like k·eps, far below 1e-9). Rows: samples."""
    n, h = len(b), t[1] - t[0]
    assert t[0] == 0 and np.allclose(np.diff(t), h, rtol=1e-9, atol=0)
    Ah = np.zeros((n + 1, n + 1))
    Ah[:n, :n], Ah[:n, n] = A, b
    Phi = sla.expm(Ah * h)
    z = np.zeros((len(t), n + 1))
    z[0, n] = 1.0
    for k in range(1, len(t)):
        z[k] = Phi @ z[k - 1]
    return z[:, :n]


# ------------------------------------------------------------------------------ loudspeaker

SPK = dict(Re=5.6, Le=0.4e-3, Bl=6.5, Mms=12e-3, Cms=1e-3, Rms=1.2, I=0.1)


def impedance(f):
    p = SPK
    jw = 2j * np.pi * np.asarray(f, float)
    Zm = jw * p["Mms"] + p["Rms"] + 1 / (p["Cms"] * jw)
    return p["Re"] + jw * p["Le"] + p["Bl"] ** 2 / Zm


def test_loudspeaker_impedance_at_200_frequencies(tmp_path):
    """`netsim run`'s ac CSV: |v(plus)| per ampere of the bench's current is |Z(f)|, at its 200
    frequencies (5 Hz .. 5 kHz, log-spaced), to 1e-9 relative; v(cone)/i = Bl/Zm."""
    status, out, err = run(["run", EXAMPLES / "loudspeaker.yaml", "--out", tmp_path])
    assert status == 0, err
    with open(tmp_path / "loudspeaker_ac.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    head, data = rows[0], np.array(rows[1:], float)
    col = {h: data[:, k] for k, h in enumerate(head)}
    f = col["f [Hz]"]
    assert len(f) == 200 and f[0] == pytest.approx(5.0) and f[-1] == pytest.approx(5000.0)
    assert np.allclose(f, np.geomspace(5.0, 5000.0, 200), rtol=1e-12)
    Z = impedance(f)
    err = np.abs(col["|v(plus)| [V/A]"] - np.abs(Z)) / np.abs(Z)
    assert err.max() < TOL, f"|Z| error {err.max():.3g} relative"
    p = SPK
    vc = p["Bl"] / (2j * np.pi * f * p["Mms"] + p["Rms"] + p["Cms"] ** -1 / (2j * np.pi * f))
    assert (np.abs(col["|v(cone)| [(m/s)/A]"] - np.abs(vc)) / np.abs(vc)).max() < TOL
    ph = np.degrees(np.angle(Z))
    assert np.abs(col["v(plus) phase [deg]"] - ph).max() < 1e-7   # degrees


def test_loudspeaker_impedance_peak_is_the_mechanical_resonance():
    """The complex Z(f) of netsim's frequency response (direct solves) equals the formula; |Z| peaks
    at fs = 1/(2π√(Mms·Cms)) within the small shift Le causes, at about Re + Bl²/Rms."""
    from netsim.analysis.responses import frequency_response

    p = SPK
    fs = 1 / (2 * math.pi * math.sqrt(p["Mms"] * p["Cms"]))
    net = netsim.load(str(EXAMPLES / "loudspeaker.yaml"))
    f = np.geomspace(fs / 1.2, fs * 1.2, 20001)
    H, probes, src = frequency_response(net, f, "amp", ["v(plus)"])
    assert src.name == "amp" and probes[0].text == "v(plus)"
    Z = impedance(f)
    assert (np.abs(H[0] - Z) / np.abs(Z)).max() < TOL
    k = int(np.argmax(np.abs(Z)))
    assert abs(f[k] / fs - 1) < 1e-3                      # the peak is at the resonance
    assert abs(abs(Z[k]) - (p["Re"] + p["Bl"] ** 2 / p["Rms"])) < 1e-3 * abs(Z[k])
    assert abs(H[0][k]) == pytest.approx(abs(Z[k]), rel=TOL)


def test_loudspeaker_tone_burst_transient():
    """A sine current I·sin(ωs·t) from rest. Cone states y = (v, f_K): Mms·v' = Bl·i − Rms·v − f_K,
    f_K' = Kms·v; v(plus) = Re·i + Le·i' + Bl·v. Exact: y = Re(Y·e^(jωt)) + e^(At)·(0 − Re(Y))."""
    p = SPK
    ws = 1 / math.sqrt(p["Mms"] * p["Cms"])
    A = np.array([[-p["Rms"] / p["Mms"], -1 / p["Mms"]], [1 / p["Cms"], 0.0]])
    b = np.array([p["Bl"] / p["Mms"], 0.0])            # times i(t) = I sin(ωt) = Im(I e^(jωt))
    Y = np.linalg.solve(1j * ws * np.eye(2) - A, b * p["I"])   # particular: Im(Y e^(jωt))
    res = simulate("loudspeaker", ports(COUPLERS["loudspeaker"]) + ["f(Kms)"])
    t = res.t
    part = np.imag(Y[:, None] * np.exp(1j * ws * t)[None, :])
    Phi, hom = sla.expm(A * (t[1] - t[0])), np.zeros((2, len(t)))   # e^(At_k) = Φ^k: a uniform grid
    assert np.allclose(np.diff(t), t[1] - t[0], rtol=1e-9, atol=0)
    hom[:, 0] = -np.imag(Y)
    for k in range(1, len(t)):
        hom[:, k] = Phi @ hom[:, k - 1]
    v, fk = part + hom
    i = p["I"] * np.sin(ws * t)
    di = p["I"] * ws * np.cos(ws * t)
    check(res, "v(cone)", v)
    check(res, "f(Kms)", fk)
    check(res, "x(cone)", fk * p["Cms"])
    check(res, "i(Le)", i)
    check(res, "v(plus)", p["Re"] * i + p["Le"] * di + p["Bl"] * v)
    check(res, "v(VC.a)", p["Bl"] * v)
    check(res, "f(VC.b)", -p["Bl"] * i)
    # built up to the steady amplitude I·|Z(fs)| (the mechanical time constant 2·Mms/Rms = 20 ms)
    tail = res["v(plus)"][t > 0.15]
    assert abs(tail.max() / (p["I"] * abs(impedance(ws / (2 * math.pi)))) - 1) < 1e-3
    assert_lossless(res, COUPLERS["loudspeaker"])


# ------------------------------------------------------------------------------ hydraulic cylinder

HYD = dict(ps=1e6, R=1e9, C=2.5e-11, A=1e-3, m=100.0, k=2e4)


def hyd_matrix():
    """The state matrix of (p, v, x) and the input vector per pascal of supply."""
    h = HYD
    A = np.array([[-1 / (h["R"] * h["C"]), -h["A"] / h["C"], 0.0],
                  [h["A"] / h["m"], 0.0, -h["k"] / h["m"]],
                  [0.0, 1.0, 0.0]])
    return A, np.array([1 / (h["R"] * h["C"]), 0.0, 0.0])


def test_hydraulic_cylinder_step_against_state_space():
    h = HYD
    A, b = hyd_matrix()
    res = simulate("hydraulic_cylinder", ports(COUPLERS["hydraulic_cylinder"]))
    y = step_response(A, b * h["ps"], res.t)
    p, v, x = y.T
    check(res, "p(chamber)", p)
    check(res, "v(rod)", v)
    check(res, "x(rod)", x)
    check(res, "f(K)", h["k"] * x)
    check(res, "q(ORF)", (h["ps"] - p) / h["R"])
    check(res, "q(P.a)", h["A"] * v)                 # the flow the piston displaces
    check(res, "f(P.b)", -h["A"] * p)                # the rod's force A·p, as port b's through
    assert abs(x[-1] - h["A"] * h["ps"] / h["k"]) < 1e-3 * x[-1]   # settles at A·ps/k = 50 mm
    assert_lossless(res, COUPLERS["hydraulic_cylinder"])


def test_hydraulic_cylinder_against_solve_ivp():
    """The same model integrated by scipy's solve_ivp (DOP853, rtol 1e-12): a second, independent
    route to the reference (no matrix exponential)."""
    from scipy.integrate import solve_ivp

    h = HYD
    A, b = hyd_matrix()
    res = simulate("hydraulic_cylinder", [])
    sol = solve_ivp(lambda _t, y: A @ y + b * h["ps"], (0, res.t[-1]), np.zeros(3), method="DOP853",
                    t_eval=res.t, rtol=1e-12, atol=1e-14 * np.array([h["ps"], 1.0, 0.1]))
    assert sol.success
    for k, probe in enumerate(["p(chamber)", "v(rod)", "x(rod)"]):
        check(res, probe, sol.y[k])


def test_hydraulic_cylinder_modes_are_the_state_matrix_eigenvalues(tmp_path):
    status, out, err = run(["run", EXAMPLES / "hydraulic_cylinder.yaml", "--out", tmp_path, "--json"])
    assert status == 0, err
    modes = json.loads(out)["analyses"]["modes"]["modes"]
    got = sorted((complex(m["pole"][0], abs(m["pole"][1])) for m in modes), key=lambda z: z.real)
    lam = np.linalg.eigvals(hyd_matrix()[0])
    want = sorted((z for z in lam if z.imag >= 0), key=lambda z: z.real)   # one per pair
    assert len(got) == len(want) == 2
    for g, w in zip(got, want):
        assert abs(g - w) < 1e-9 * abs(w), (g, w)


# ------------------------------------------------------------------------------ thermal ladder

TH = dict(P=20.0, Ta=293.15, C=[0.5, 5.0, 40.0, 120.0], R=[0.5, 0.2, 0.3, 1.0])


def test_thermal_ladder_step_by_eigen_decomposition():
    P, Ta, Cs, Rs = TH["P"], TH["Ta"], TH["C"], TH["R"]
    N = len(Cs)
    G = np.zeros((N, N))
    for k, R in enumerate(Rs):          # R_k joins node k to k+1; the last one to the ambient
        g = 1 / R
        G[k, k] += g
        if k + 1 < N:
            G[k + 1, k + 1] += g
            G[k, k + 1] -= g
            G[k + 1, k] -= g
    M = -np.linalg.solve(np.diag(Cs), G)
    lam, V = np.linalg.eig(M)
    assert np.all(np.abs(lam.imag) == 0) and np.all(lam.real < 0)
    lam, V = lam.real, V.real
    c = np.linalg.solve(V, np.array([P / Cs[0], 0, 0, 0]))
    res = simulate("thermal_ladder", ["heat(R2)", "heat(R3)"])
    t = res.t
    theta = V @ (c[:, None] * np.expm1(lam[:, None] * t[None, :]) / lam[:, None])
    for k, node in enumerate(["die", "case", "base", "fins"]):
        err = rel_err(res[f"T({node})"] - Ta, theta[k])
        assert err < TOL, f"T({node}) - Ta: error {err:.3g} of the rise's peak"
    check(res, "T(die, air)", theta[0])
    for k, r in enumerate(["R1", "R2", "R3"]):
        check(res, f"heat({r})", (theta[k] - theta[k + 1]) / Rs[k])
    check(res, "heat(R4)", theta[3] / Rs[3])
    # the steady state P·ΣR = 40 K above ambient, approached with the slowest time constant
    assert sorted(-1 / lam) == pytest.approx([0.22133820, 0.98211950, 9.7687950, 169.52775], rel=1e-7)
    assert abs(theta[0][-1] - P * sum(Rs)) < 0.2
