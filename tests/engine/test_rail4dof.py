"""The 4-DOF rail vehicle (netlists/examples/rail4dof_mech.yaml: a `rigid_bar` body that bounces
and pitches on two bogies) against references written here from its equations of motion.

State q = [z, θ, z1, z2]: body bounce (centre of mass, up), body pitch (nose up), front bogie,
rear bogie. With the body's front and rear points at z + a·θ and z − b·θ (small angles),
Newton's second law gives M q'' + C q' + K q = k2·[0, 0, y_f, y_r] + b2·[0, 0, y_f', y_r'] with

    M = diag(m, J, m2, m2)
    K = [[2 k1,        k1 (a − b),       −k1,       −k1      ],
         [k1 (a − b),  k1 (a² + b²),     −k1 a,      k1 b    ],
         [−k1,         −k1 a,            k1 + k2,    0       ],
         [−k1,          k1 b,            0,          k1 + k2 ]]

and C the same with b1, b2 in place of k1, k2. The values are the netlist's, written out here:
Table II (m1 = 0.794 kg per half body, m2 = 0.748 kg, k1 = k2 = 400 N/m, b1 = b2 = 57.53 N·s/m,
R = 25 mm, l = 84 mm, 74 rpm), body m = 2·m1, L = 0.5 m, J = m L²/12, a = b = 0.175 m; the rear
rail is the front one delayed by d = wheelbase / train_speed = 0.35 m / (0.5 m · 74/60 1/s).

References: the eigenvalues of the state matrix [[0, I], [−M⁻¹K, −M⁻¹C]] by scipy.linalg.eig
(1e-9 relative on every one); the paper's eq. (22) denominator (the bounce modes, since each
half of the body is the paper's 2-DOF model); scipy.integrate.solve_ivp (DOP853, rtol 1e-11) of
the equations above, split at t = d, sample by sample (1e-7 of the peak; the netlist asks rtol
1e-9); the frequency response X(jω) = (K − ω²M + jωC)⁻¹ F by numpy.linalg.solve (1e-9); the
crank-slider's closed-form velocity for both rails (1e-12).
"""
from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
import scipy.linalg as la
from scipy.integrate import solve_ivp

import netsim
from netsim.analysis.modes import modes

from conftest import EXAMPLES, run

NETLIST = EXAMPLES / "rail4dof_mech.yaml"

M1, M2 = 0.794, 0.748                  # kg: the paper's body (per half) and bogie
K1 = K2 = 400.0                        # N/m
B1 = B2 = 57.53                        # N·s/m
R_CRANK, L_ROD = 0.025, 0.084          # m
OMEGA = 74 * 2 * math.pi / 60          # rad/s
MB = 2 * M1                            # kg: the whole body
LENGTH, WHEELBASE = 0.5, 0.35          # m
JB = MB * LENGTH ** 2 / 12             # kg·m²: a uniform board
A_ = B_ = WHEELBASE / 2                # m
SPEED = 0.5 * OMEGA / (2 * math.pi)    # m/s: one crank turn per 0.5 m rail
DELAY = WHEELBASE / SPEED              # s
T_STOP, DT = 6.0, 1e-3


def matrices():
    """M, C, K of q = [z, θ, z1, z2], from the free-body diagrams (module docstring)."""
    a, b = A_, B_

    def stiffness(k_sec, k_pri):
        return np.array([[2 * k_sec, k_sec * (a - b), -k_sec, -k_sec],
                         [k_sec * (a - b), k_sec * (a * a + b * b), -k_sec * a, k_sec * b],
                         [-k_sec, -k_sec * a, k_sec + k_pri, 0.0],
                         [-k_sec, k_sec * b, 0.0, k_sec + k_pri]])

    return np.diag([MB, JB, M2, M2]), stiffness(B1, B2), stiffness(K1, K2)


def reference_poles():
    """The 8 eigenvalues of the first-order form of M q'' + C q' + K q = 0."""
    M, C, K = matrices()
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((4, 4)), np.eye(4)], [-Mi @ K, -Mi @ C]])
    return la.eig(A)[0]


def netsim_poles(found):
    """Every pole of netsim's modes: multiplicities expanded, conjugates added."""
    out = []
    for md in found:
        p = complex(md.pole)
        out += [p] * md.multiplicity + ([p.conjugate()] * md.multiplicity if p.imag else [])
    return np.array(out)


def match(got, ref, rel):
    """Pair each reference eigenvalue with its nearest netsim pole (one to one) and check."""
    got, ref = list(got), list(ref)
    assert len(got) == len(ref), f"{len(got)} poles, expected {len(ref)}"
    for r in sorted(ref, key=abs):
        j = min(range(len(got)), key=lambda i: abs(got[i] - r))
        assert abs(got[j] - r) <= rel * abs(r), f"pole {got[j]} vs reference {r}"
        got.pop(j)


@pytest.fixture(scope="module")
def net():
    return netsim.load(str(NETLIST))


def test_netlist_values_are_the_references(net):
    """The constants above are the netlist's own (so the references describe this netlist)."""
    el = net.elements
    assert el["body.M"].value == pytest.approx(MB, rel=1e-15)
    assert el["body.J"].value == pytest.approx(JB, rel=1e-15)
    assert el["body.front_arm"].value == pytest.approx(A_, rel=1e-15)
    assert el["body.rear_arm"].value == pytest.approx(-B_, rel=1e-15)
    assert el["M_front"].value == el["M_rear"].value == M2
    for side in ("front", "rear"):
        assert el[f"secondary_{side}.K"].value == K1 and el[f"secondary_{side}.B"].value == B1
        assert el[f"primary_{side}.K"].value == K2 and el[f"primary_{side}.B"].value == B2
    assert net.parameters["rear_delay"].to("s").magnitude == pytest.approx(DELAY, rel=1e-14)
    assert DELAY == pytest.approx(0.5676, abs=1e-4)


def test_modes_against_scipy_eig(net):
    """netsim's modes (the analysis behind `netsim run`'s modes: and `netsim tf`) against
    scipy.linalg.eig of the hand-derived M, C, K: 8 poles, 1e-9 relative each."""
    found = modes(net)
    ref = reference_poles()
    assert len(ref) == 8 and np.all(ref.real < 0)
    match(netsim_poles(found), ref, 1e-9)


def test_bounce_modes_are_the_papers():
    """a = b and equal halves: bounce decouples from pitch, and each half is the paper's 2-DOF
    model, so the roots of eq. (22)'s denominator are four of the eight poles (1e-9)."""
    A = M2 * B1 + M1 * B1 + M1 * B2
    B = M2 * K1 + B1 * B2 + M1 * K1 + M1 * K2
    C = B2 * K1 + B1 * K2
    paper = np.roots([M1 * M2, A, B, C, K1 * K2])
    ref = list(reference_poles())
    for p in paper:
        assert min(abs(r - p) for r in ref) <= 1e-9 * abs(p)


@pytest.fixture(scope="module")
def run_json(tmp_path_factory):
    """`netsim run NETLIST --json --out DIR`: (the analyses' JSON, DIR)."""
    out = tmp_path_factory.mktemp("rail4dof")
    status, text, err = run(["run", NETLIST, "--json", "--out", out])
    assert status == 0, err
    return json.loads(text)["analyses"], out


def test_modes_in_run_json(run_json):
    """`netsim run --json`: transient, transfer_function, modes and ac; the modes entry's poles
    are the same 8 poles (1e-9 relative)."""
    doc, _out = run_json
    assert set(doc) == {"transient", "transfer_function", "modes", "ac"}
    poles = []
    for md in doc["modes"]["modes"]:
        p = complex(*md["pole"])
        n = md.get("multiplicity", 1)
        poles += [p] * n + ([p.conjugate()] * n if p.imag else [])
    match(poles, reference_poles(), 1e-9)


def test_ac_against_direct_solve(run_json):
    """The ac analysis (front rail alone) against X(jω) = (K − ω²M + jωC)⁻¹ [0, 0, k2 + jωb2, 0]
    per metre of front rail: the velocity ratios v/v(rail_front) are the displacement ratios and
    w(pitch)/v(rail_front) = θ/y_f. Magnitude and phase at every frequency, 1e-9 relative
    (phase 1e-9 rad)."""
    doc, _out = run_json
    with open(doc["ac"]["csv"], newline="") as fh:
        rows = list(csv.reader(fh))
    head, data = rows[0], np.array(rows[1:], dtype=float)
    f = data[:, 0]
    assert head[0] == "f [Hz]" and f[0] == pytest.approx(0.1) and f[-1] == pytest.approx(100.0)
    M, C, K = matrices()
    ref = np.array([np.linalg.solve(K - (2 * np.pi * ff) ** 2 * M + 2j * np.pi * ff * C,
                                    [0, 0, K2 + 2j * np.pi * ff * B2, 0]) for ff in f])
    for j, probe in enumerate(["v(body)", "w(body_pitch)", "v(bogie_front)", "v(bogie_rear)"]):
        mag = data[:, next(i for i, h in enumerate(head) if h.startswith(f"|{probe}|"))]
        phase = data[:, head.index(f"{probe} phase [deg]")]
        assert np.abs(mag - np.abs(ref[:, j])).max() <= 1e-9 * np.abs(ref[:, j]).max(), probe
        dphi = np.angle(np.exp(1j * np.radians(phase)) / np.exp(1j * np.angle(ref[:, j])))
        assert np.abs(dphi).max() <= 1e-9, probe
    assert np.abs(ref[0, 1]) == pytest.approx(1 / WHEELBASE, rel=1e-2)   # the rigid-tilt limit


def rail(t):
    """Crank-slider displacement from its start, y(t) − y(0), and its exact velocity."""
    th = OMEGA * t
    root = np.sqrt(L_ROD ** 2 - R_CRANK ** 2 * np.sin(th) ** 2)
    y = R_CRANK * np.cos(th) + root - (R_CRANK + L_ROD)
    yd = -R_CRANK * OMEGA * np.sin(th) - R_CRANK ** 2 * OMEGA * np.sin(th) * np.cos(th) / root
    return y, yd


def rails(t, delay):
    """Front and rear rail (displacement, velocity); the rear at rest until `delay`."""
    yf, vf = rail(t)
    yr, vr = rail(np.maximum(t - delay, 0.0))
    return yf, vf, yr, vr


def simulate_reference(delay):
    """solve_ivp of M q'' + C q' + K q = rail forcing on the 1 ms grid, split at t = delay."""
    M, C, K = matrices()
    Mi = np.linalg.inv(M)

    def rhs(t, s):
        q, qd = s[:4], s[4:]
        yf, vf, yr, vr = rails(t, delay)
        force = np.array([0.0, 0.0, K2 * yf + B2 * vf, K2 * yr + B2 * vr])
        return np.concatenate([qd, Mi @ (force - C @ qd - K @ q)])

    t = np.round(np.arange(round(T_STOP / DT) + 1) * DT, 12)
    cuts = [0.0] + ([delay] if 0 < delay < T_STOP else []) + [T_STOP]
    state, parts = np.zeros(8), []
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        sel = t[(t >= lo) & ((t < hi) | (hi == T_STOP))]
        sol = solve_ivp(rhs, (lo, hi), state, method="DOP853", t_eval=sel, rtol=1e-11, atol=1e-15,
                        dense_output=True)
        assert sol.success
        parts.append(sol.y)
        state = sol.sol(hi)
    y = np.hstack(parts)
    acc = np.array([rhs(tt, s)[4] for tt, s in zip(t, y.T)])
    return t, {"x(body)": y[0], "phi(body_pitch)": y[1], "x(bogie_front)": y[2],
               "x(bogie_rear)": y[3], "w(body_pitch)": y[5], "a(body)": acc}


@pytest.fixture(scope="module")
def transient(net):
    return netsim.simulate(net)


@pytest.fixture(scope="module")
def reference():
    return simulate_reference(DELAY)


@pytest.mark.parametrize("probe", ["x(body)", "a(body)", "phi(body_pitch)", "w(body_pitch)",
                                   "x(bogie_front)", "x(bogie_rear)"])
def test_transient_against_solve_ivp(transient, reference, probe):
    """Bounce, pitch and both bogies: 1e-7 of the reference's peak, sample by sample."""
    t, ref = reference
    assert np.abs(transient.t - t).max() < 1e-12
    err = np.abs(transient[probe] - ref[probe]).max() / np.abs(ref[probe]).max()
    assert err < 1e-7, f"{probe}: {err:.3g} of peak"


def test_excitations_closed_form(transient):
    """v(rail_front) = ẏ(t) and v(rail_rear) = ẏ(t − d) (0 before d): 1e-12 of the peak."""
    _yf, vf, _yr, vr = rails(transient.t, DELAY)
    peak = np.abs(vf).max()
    assert np.abs(transient["v(rail_front)"] - vf).max() <= 1e-12 * peak
    assert np.abs(transient["v(rail_rear)"] - vr).max() <= 1e-12 * peak
    assert np.all(transient["v(rail_rear)"][transient.t < DELAY] == 0.0)


def test_rear_is_the_front_delayed():
    """With the delay set to 0.5 s (500 samples): v(rail_rear)[i] = v(rail_front)[i − 500]
    (1e-12 of the peak) and 0 before."""
    res = netsim.simulate(netsim.load(str(NETLIST), overrides={"rear_delay": "0.5 s"}))
    front, rear = res["v(rail_front)"], res["v(rail_rear)"]
    assert res.t[500] == pytest.approx(0.5, abs=1e-12)
    peak = np.abs(front).max()
    assert np.abs(rear[500:] - front[:-500]).max() <= 1e-12 * peak
    assert np.all(rear[:500] == 0.0)


def test_no_delay_no_pitch():
    """Both rails in phase (delay 0): the body only bounces (pitch below 1e-9 of the bounce's
    a·θ scale), and the bounce is the paper's 2-DOF response (solve_ivp above with d = 0)."""
    res = netsim.simulate(netsim.load(str(NETLIST), overrides={"rear_delay": "0 s"}))
    t, ref = simulate_reference(0.0)
    bounce = np.abs(ref["x(body)"]).max()
    assert np.abs(res["phi(body_pitch)"]).max() * A_ <= 1e-9 * bounce
    assert np.abs(ref["phi(body_pitch)"]).max() * A_ <= 1e-12 * bounce
    assert np.abs(res["x(body)"] - ref["x(body)"]).max() <= 1e-7 * bounce
