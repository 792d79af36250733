"""The benchmark families, each written three ways from the same numbers:

- a netsim netlist (YAML, one flow mapping per element, plain SI numbers),
- an ngspice deck, `netsim spice`'s of that netlist (`.tran TSTEP TSTOP`, default tolerances,
  `wrdata` of the same probes),
- a hand-derived state-space ODE  y' = A·y + b·u(t)  for the reference solution
  (written here from the circuit laws, not from netsim's assembly).

RLC ladder (electrical): pulse source V1 at node `in`; section k = series R_k = 1 ohm
(in/n(k-1) -> a_k), series L_k = 1 uH (a_k -> n_k), shunt C_k = 100 nF (n_k -> 0); load
RL = 3.16 ohm at n_N. 10 ms, output every 1 us (10,000 steps).

Mass chain (translational, mobility analog): velocity source V1 = sin(2*pi*5 Hz*t) m/s at
node `base`; section k = spring K_k = 1e8 N/m parallel to damper B_k = 5e3 N*s/m from
m(k-1) (m0 = base) to m_k, mass M_k = 1 kg at m_k. 1 s, output every 100 us. In ngspice
its electrical mobility analog (scale 1): C = m = 1 F, L = 1/k = 1e-8 H, R = 1/b = 2e-4 ohm,
1 V per m/s.

Motor chain (couplers): benchmarks/motors.py.

Probes (identical on both sides): across variable of the first section's node, of the
middle section's node (N//2, at least 1) and of the far end (N).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

import motors

# ---- the numbers (SI) ----
LADDER = dict(R=1.0, L=1e-6, C=100e-9, RL=3.16, stop=10e-3, step=1e-6,
              # SPICE PULSE(low high delay rise fall width period): corners at 100, 102.5,
              # 2102.5, 2105 us, then every 4 ms: half of them between output samples, so a
              # stepper that does not land on them steps over them.
              pulse=dict(low=0.0, high=1.0, delay=100e-6, rise=2.5e-6, fall=2.5e-6,
                         width=2e-3, period=4e-3))
CHAIN = dict(k=1e8, b=5e3, m=1.0, stop=1.0, step=100e-6, amp=1.0, freq=5.0)

FAMILIES = ("ladder", "chain", "motors")


def probe_sections(n: int) -> list[int]:
    """The sections probed: first, middle, last (deduplicated, in order)."""
    out = []
    for k in (1, max(1, n // 2), n):
        if k not in out:
            out.append(k)
    return out


def _num(x: float) -> str:
    """A YAML-1.2 / SPICE friendly number: repr keeps every digit, '1e-06' style exponents."""
    return repr(float(x))


@dataclass
class Circuit:
    family: str
    n: int
    stop: float
    step: float
    probes: list            # netsim probe texts, e.g. 'v(n1)'

    @property
    def name(self) -> str:
        return f"{self.family}_{self.n}"


def circuit(family: str, n: int) -> Circuit:
    secs = probe_sections(n)
    if family == "ladder":
        nodes = [f"n{k}" for k in secs]
        return Circuit(family, n, LADDER["stop"], LADDER["step"], [f"v({x})" for x in nodes])
    if family == "chain":
        nodes = [f"m{k}" for k in secs]
        return Circuit(family, n, CHAIN["stop"], CHAIN["step"], [f"v({x})" for x in nodes])
    if family == "motors":       # motors.py: DC motors on gears, a chain of inertias
        nodes = [f"w{k}" for k in secs]
        return Circuit(family, n, motors.MOTORS["stop"], motors.MOTORS["step"],
                       [f"w({x})" for x in nodes])
    raise ValueError(f"unknown family {family!r} (known: {', '.join(FAMILIES)})")


# ---------------------------------------------------------------- netsim netlists
def netsim_netlist(c: Circuit, rtol: float, method: str | None = None) -> str:
    """The YAML netlist text; `method` (e.g. 'auto', 'trapezoid') only when given."""
    n = c.n
    lines = ["netsim: 1", f"name: {c.name}"]
    if c.family == "ladder":
        p = LADDER["pulse"]
        R, L, C = _num(LADDER["R"]), _num(LADDER["L"]), _num(LADDER["C"])
        lines += [f"title: RLC ladder, {n} sections", "domain: electrical", "elements:",
                  "  V1: {type: voltage_source, nodes: [in, 0], waveform: {shape: pulse, "
                  + ", ".join(f"{k}: {_num(v)}" for k, v in p.items()) + "}}"]
        prev = "in"
        for k in range(1, n + 1):
            lines.append(f"  R{k}: {{type: resistor, nodes: [{prev}, a{k}], R: {R}}}")
            lines.append(f"  L{k}: {{type: inductor, nodes: [a{k}, n{k}], L: {L}}}")
            lines.append(f"  C{k}: {{type: capacitor, nodes: [n{k}, 0], C: {C}}}")
            prev = f"n{k}"
        lines.append(f"  RL: {{type: resistor, nodes: [n{n}, 0], R: {_num(LADDER['RL'])}}}")
    elif c.family == "motors":
        lines += motors.netlist_lines(n)
    else:
        k_, b_, m_ = _num(CHAIN["k"]), _num(CHAIN["b"]), _num(CHAIN["m"])
        lines += [f"title: mass-spring-damper chain, {n} sections", "domain: translational",
                  "elements:",
                  "  V1: {type: velocity_source, nodes: [base, ground], waveform: {shape: sine, "
                  f"amplitude: {_num(CHAIN['amp'])}, frequency: {_num(CHAIN['freq'])}}}}}"]
        prev = "base"
        for k in range(1, n + 1):
            lines.append(f"  K{k}: {{type: spring, nodes: [{prev}, m{k}], k: {k_}}}")
            lines.append(f"  B{k}: {{type: damper, nodes: [{prev}, m{k}], b: {b_}}}")
            lines.append(f"  M{k}: {{type: mass, nodes: [m{k}], m: {m_}}}")
            prev = f"m{k}"
    tr = f"stop: {_num(c.stop)}, step: {_num(c.step)}, rtol: {_num(rtol)}"
    if method:
        tr += f", method: {method}"
    lines += ["analyses:", f"  transient: {{{tr}}}", "probes: [" + ", ".join(c.probes) + "]", ""]
    return "\n".join(lines)


# ---------------------------------------------------------------- ngspice decks
def spice_deck(c: Circuit, stem: str, save_probes: bool = True) -> str:
    """The ngspice deck, written by `netsim spice` from the netsim netlist (the chain and the
    motors through their mobility analog at scale 1): ngspice's default tolerances (no
    `.options`), `.tran TSTEP TSTOP` (its own TMAX, from its operating point: no `uic`), and
    `wrdata` of the probes, in their order, to ``STEM_tran.txt``. `save_probes`: a `.save`
    line keeps only the probed vectors, as netsim records only its probes (ngspice's default
    keeps every node voltage and branch current of every point)."""
    import netsim
    from netsim.report.spice import deck, electrical

    net = electrical(netsim.loads(netsim_netlist(c, 1e-6), file=f"{c.name}.yaml"))
    return deck(net, tmax=0, options=False, uic=False, save=save_probes, data=stem)


# ---------------------------------------------------------------- reference ODE
def state_space(c: Circuit):
    """(A, b, u, du, probe_index, breakpoints): y' = A y + b u(t) for the reference, with
    y = [currents/forces of the N series T-kind elements, across variables of the N nodes]."""
    n = c.n
    if c.family == "motors":
        return motors.state_space(n, probe_sections(n))
    rows, cols, vals = [], [], []

    def add(i, j, v):
        rows.append(i)
        cols.append(j)
        vals.append(v)

    I = lambda k: k - 1          # noqa: E731  through variable of section k (1-based)
    V = lambda k: n + k - 1      # noqa: E731  across variable of node k
    b = np.zeros(2 * n)
    if c.family == "ladder":
        R, L, C, RL = (LADDER[x] for x in ("R", "L", "C", "RL"))
        for k in range(1, n + 1):
            # L i_k' = v_{k-1} - R i_k - v_k   (v_0 = u)
            if k > 1:
                add(I(k), V(k - 1), 1 / L)
            else:
                b[I(1)] = 1 / L
            add(I(k), I(k), -R / L)
            add(I(k), V(k), -1 / L)
            # C v_k' = i_k - i_{k+1}   (i_{N+1} = v_N / RL)
            add(V(k), I(k), 1 / C)
            if k < n:
                add(V(k), I(k + 1), -1 / C)
            else:
                add(V(k), V(k), -1 / (RL * C))
        p = LADDER["pulse"]

        def u(t):
            return pulse(t, **p)
        bps = pulse_corners(c.stop, **p)
    else:
        K, Bd, M = CHAIN["k"], CHAIN["b"], CHAIN["m"]
        for k in range(1, n + 1):
            # f_k' = K (v_{k-1} - v_k)        (v_0 = u)
            if k > 1:
                add(I(k), V(k - 1), K)
            else:
                b[I(1)] = K
            add(I(k), V(k), -K)
            # M v_k' = f_k + B (v_{k-1} - v_k) - f_{k+1} - B (v_k - v_{k+1})
            add(V(k), I(k), 1 / M)
            if k > 1:
                add(V(k), V(k - 1), Bd / M)
            else:
                b[V(1)] = Bd / M
            add(V(k), V(k), -Bd / M)
            if k < n:
                add(V(k), I(k + 1), -1 / M)
                add(V(k), V(k), -Bd / M)
                add(V(k), V(k + 1), Bd / M)
        w = 2 * math.pi * CHAIN["freq"]
        amp = CHAIN["amp"]

        def u(t):
            return amp * np.sin(w * np.asarray(t, float))
        bps = []
    A = sp.csr_matrix((vals, (rows, cols)), shape=(2 * n, 2 * n))
    probe_ix = [V(k) for k in probe_sections(n)]
    return A, b, u, probe_ix, bps


def pulse(t, low, high, delay, rise, fall, width, period):
    """SPICE's PULSE, vectorised over t."""
    t = np.asarray(t, float)
    tau = np.where(t < delay, -1.0, np.mod(t - delay, period))
    out = np.full(t.shape, low)
    r = (tau >= 0) & (tau < rise)
    out = np.where(r, low + (high - low) * tau / max(rise, 1e-300), out)
    f = (tau >= rise) & (tau < rise + width)
    out = np.where(f, high, out)
    g = (tau >= rise + width) & (tau < rise + width + fall)
    out = np.where(g, high - (high - low) * (tau - rise - width) / max(fall, 1e-300), out)
    return out


def pulse_corners(stop, low, high, delay, rise, fall, width, period):
    out = []
    t0 = delay
    while t0 < stop:
        for d in (0.0, rise, rise + width, rise + width + fall):
            if 0 < t0 + d < stop:
                out.append(t0 + d)
        t0 += period
    return sorted(set(out))
