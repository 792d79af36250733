"""The motor-chain benchmark family (couplers): N DC motors on gears driving a chain of inertias.

Section k = 1..N: from the shared supply node `in` (voltage source V1 = 12 V·sin(2π·20 Hz·t)),
series R_k = 1 ohm·(1 + 0.5·((k-1) mod 4)) (in -> m_k) and L_k = 0.5 mH (m_k -> e_k), a dc_motor M_k (K = 0.05 V·s/rad,
port a e_k -> ground, port b r_k -> ground), a gear G_k (n = 5: w(r_k) = 5·w(w_k), port b
w_k -> ground), an inertia J_k = 4e-3 kg·m²·(1 + 0.25·((k-1) mod 3)) at w_k with a rotary damper b0 = 1e-3 N·m·s/rad
to ground (the sections differ, so the springs carry torque); neighbouring inertias joined by a torsion spring ks = 50 N·m/rad in parallel with a
rotary damper bc = 1e-2 N·m·s/rad (w_k -> w_k+1). The rotor has no inertia of its own, so the
network is index 1 (an inertia on both sides of a gear would be index 2). 0.5 s, output
every 50 us (10,000 steps).

Written three ways from the same numbers:

- the netsim netlist (four-node dc_motor and gear couplers);
- the ngspice deck, the mobility analog (w as a voltage, torque as a current: inertia = a
  capacitor J, spring = an inductor 1/ks, damper = a resistor 1/b), each ideal coupler as an
  E source (across(a) = p·across(b)) in series with a 0 V sensor and an F source (through(b)
  = -p·through(a), read from the sensor);
- the hand-derived ODE y' = A·y + b·u(t), y = [i_1..i_N, w_1..w_N, tau_1..tau_N-1]:

      L i_k' = u - R_k i_k - K n w_k                           (back-EMF K·w(r_k) = K·n·w_k)
      J_k w_k' = K n i_k - b0 w_k + tau_k-1 - tau_k - bc (2 w_k - w_k-1 - w_k+1)   (ends: one side)
      tau_k' = ks (w_k - w_k+1)

Probes: w at the inertias of the first, middle and last sections.
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp

MOTORS = dict(R=1.0, L=0.5e-3, K=0.05, n=5.0, J=4e-3, b0=1e-3, ks=50.0, bc=1e-2,
              amp=12.0, freq=20.0, stop=0.5, step=50e-6)


def _num(x: float) -> str:
    return repr(float(x))


def r_of(k: int) -> float:
    """Section k's series resistance (1-based k)."""
    return MOTORS["R"] * (1 + 0.5 * ((k - 1) % 4))


def j_of(k: int) -> float:
    """Section k's inertia."""
    return MOTORS["J"] * (1 + 0.25 * ((k - 1) % 3))


def netlist_lines(n: int) -> list:
    """The netlist's title, domain and elements lines (circuits.netsim_netlist adds the rest)."""
    p = {k: _num(v) for k, v in MOTORS.items()}
    lines = [f"title: DC motors on gears driving a chain of inertias, {n} sections",
             "domain: electrical", "elements:",
             "  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: sine, "
             f"amplitude: {p['amp']}, frequency: {p['freq']}}}}}"]
    for k in range(1, n + 1):
        lines += [f"  R{k}: {{type: resistor, nodes: [in, m{k}], R: {_num(r_of(k))}}}",
                  f"  L{k}: {{type: inductor, nodes: [m{k}, e{k}], L: {p['L']}}}",
                  f"  M{k}: {{type: dc_motor, nodes: [e{k}, ground, r{k}, ground], K: {p['K']}}}",
                  f"  G{k}: {{type: gear, nodes: [r{k}, ground, w{k}, ground], n: {p['n']}}}",
                  f"  J{k}: {{type: inertia, nodes: [w{k}], J: {_num(j_of(k))}}}",
                  f"  B{k}: {{type: rotary_damper, nodes: [w{k}, ground], b: {p['b0']}}}"]
        if k < n:
            lines += [f"  S{k}: {{type: torsion_spring, nodes: [w{k}, w{k + 1}], k: {p['ks']}}}",
                      f"  D{k}: {{type: rotary_damper, nodes: [w{k}, w{k + 1}], b: {p['bc']}}}"]
    return lines


def state_space(n: int, probe_sections):
    """(A, b, u, probe_index, breakpoints) of the hand-derived ODE (module docstring)."""
    m = MOTORS
    L, K, g, b0, ks, bc = (m[x] for x in ("L", "K", "n", "b0", "ks", "bc"))
    rows, cols, vals = [], [], []

    def add(i, j, v):
        rows.append(i)
        cols.append(j)
        vals.append(v)

    I = lambda k: k - 1              # noqa: E731  motor current of section k (1-based)
    W = lambda k: n + k - 1          # noqa: E731  speed of inertia k
    S = lambda k: 2 * n + k - 1      # noqa: E731  torque of spring k (w_k -> w_k+1), k < N
    b = np.zeros(3 * n - 1)
    for k in range(1, n + 1):
        R, J = r_of(k), j_of(k)
        b[I(k)] = 1 / L
        add(I(k), I(k), -R / L)
        add(I(k), W(k), -K * g / L)
        add(W(k), I(k), K * g / J)
        add(W(k), W(k), -b0 / J)
        for j in (k - 1, k + 1):            # the coupling dampers on either side
            if 1 <= j <= n:
                add(W(k), W(k), -bc / J)
                add(W(k), W(j), bc / J)
        if k > 1:
            add(W(k), S(k - 1), 1 / J)
        if k < n:
            add(W(k), S(k), -1 / J)
            add(S(k), W(k), ks)
            add(S(k), W(k + 1), -ks)
    A = sp.csr_matrix((vals, (rows, cols)), shape=(3 * n - 1, 3 * n - 1))
    w = 2 * math.pi * m["freq"]

    def u(t):
        return m["amp"] * np.sin(w * np.asarray(t, float))
    return A, b, u, [W(k) for k in probe_sections], []
