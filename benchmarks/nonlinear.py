"""The nonlinear benchmark families (extension B), each written three ways from the same numbers.

Cubic chain (`cubic`, translational): a force source F(t) = F0·sin(2π·f·t) on mass 1; N
masses m; spring K_k with the hardening law f = k·x + k3·x³ and damper B_k = b in parallel,
from mass k to mass k+1 (the last, K_N ∥ B_N, from mass N to ground). The source is
`nodes: [ground, m1]`: a through source pushes into its second node. 1 s, output every
100 µs (10,000 steps). Probes: the velocities of the first, middle and last masses.

Diode–RC ladder (`diodes`, electrical): a sine source V1 = A·sin(2π·f·t) at node `in`;
section k = a Shockley diode D_k (i = is·(exp(v/(n·vt)) − 1)) from n(k−1) (n0 = in) to n_k,
and R ∥ C from n_k to ground. A = 2 V + 1 V·N so that the far sections conduct too. 10 ms,
output every 1 µs (10,000 steps). Probes: v at the first, middle and last sections.

The three ways:

- the netsim netlist: `force: k*x + k3*x^3` on the springs, `type: diode, model: shockley`;
- the ngspice deck, written here (`netsim spice` writes no laws):
  * cubic chain by the mobility analog (velocity = voltage, force = current: mass = a
    capacitor m to ground, damper = a resistor 1/b). ngspice's inductor has no flux-controlled
    form (its `L` is an inductance value or a model; the behavioural form is an inductance as a
    function of the branch current), so each spring is i = g(λ) written directly: the flux
    λ = ∫(v(p) − v(n))dt is the voltage of an extra node `x_K` fed by a G source
    (gm = 1 S) into a 1 F capacitor, and a B source `I = k*v(x_K) + k3*v(x_K)^3` (as
    products) carries the force from p to n. The integrator nodes have no DC path, so the
    deck starts from rest with `uic` (netsim starts from rest too);
  * the diode ladder with ngspice's diode `D(IS, N, RS=0, CJO=0, TT=0)`. ngspice computes vt
    from its temperature: at its default 27 °C vt = 25.865 mV, not netsim's 25.85 mV, so the
    deck sets `.options temp = tnom = 26.825325` (IS does not scale when temp = tnom), found
    so that ngspice's diode at 1 mA and IS = 1e-14, N = 1.5 gives vt = 25.85 mV to 1e-9
    (tests/others/test_benchmarks_nonlinear.py checks it). What stays different: ngspice
    puts its GMIN (1e-12 S) across every junction (1e-8 of the 10 kΩ loads), and below
    −3·n·vt it writes the reverse current as −is·(1 + (3·n·vt/(e·v))³) instead of
    is·(exp(v/(n·vt)) − 1) (both about −is there);
- the reference: the hand-derived ODE below, integrated by scipy's Radau (solve_ivp's
  implicit Runge–Kutta of order 5, with the analytic sparse Jacobian) at rtol 1e-11 and an
  absolute tolerance 1e-13 of each state's scale, stepped by hand so that only the probes
  are kept (its dense output at the requested times). Written from the element laws, not
  from netsim's assembly; `validate()` checks it against DOP853 at rtol 1e-12.

  Cubic chain, y = [x_1..x_N, v_1..v_N] (x_k spring k's deflection, v_(N+1) = 0, f_0 = 0):
      x_k' = v_k − v_(k+1),   f_k = k·x_k + k3·x_k³ + b·(v_k − v_(k+1)),
      m·v_k' = f_(k−1) − f_k + F(t)·[k = 1]
  Diode ladder, y = [v_1..v_N] (v_0 = A·sin(2π·f·t), i_(N+1) = 0):
      i_k = is·(exp((v_(k−1) − v_k)/(n·vt)) − 1),   C·v_k' = i_k − i_(k+1) − v_k/R
"""
from __future__ import annotations

import hashlib
import json
import math
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from circuits import Circuit, _num, probe_sections

CUBIC = dict(m=1.0, k=1e8, k3=1e15, b=5e3, F0=1e4, freq=5.0, stop=1.0, step=100e-6)
DIODES = dict(i_s=1e-14, n=1.5, vt=25.85e-3, R=1e4, C=100e-9, amp0=2.0, amp1=1.0, freq=1e3,
              stop=10e-3, step=1e-6)
SPICE_TEMP = 26.825325      # °C: ngspice's vt = 25.85 mV there (module docstring)
FAMILIES = ("cubic", "diodes")
RTOL, ATOL = 1e-11, 1e-13
VERSION = 1                 # bump when the circuits or the reference method change (cache)
CACHE = Path(__file__).resolve().parent / ".cache"


def amplitude(n: int) -> float:
    """The diode ladder's drive amplitude (V): enough for every section to conduct."""
    return DIODES["amp0"] + DIODES["amp1"] * n


def circuit(family: str, n: int) -> Circuit:
    """The benchmark circuit of `family` with N sections (probes: first, middle, last)."""
    secs = probe_sections(n)
    if family == "cubic":
        return Circuit(family, n, CUBIC["stop"], CUBIC["step"], [f"v(m{k})" for k in secs])
    if family == "diodes":
        return Circuit(family, n, DIODES["stop"], DIODES["step"], [f"v(n{k})" for k in secs])
    raise ValueError(f"unknown nonlinear family {family!r} (known: {', '.join(FAMILIES)})")


# ---------------------------------------------------------------- netsim netlists
def netsim_netlist(c: Circuit, rtol: float, method: str | None = None) -> str:
    """The YAML netlist text; `method` only when given."""
    n = c.n
    lines = ["netsim: 1", f"name: {c.name}"]
    if c.family == "cubic":
        p = {k: _num(v) for k, v in CUBIC.items()}
        lines += [f"title: chain of {n} masses with cubic springs", "domain: translational",
                  f"parameters: {{k: {p['k']} N/m, k3: {p['k3']} N/m^3}}", "elements:",
                  "  F1: {type: force_source, nodes: [ground, m1], waveform: {shape: sine, "
                  f"amplitude: {p['F0']}, frequency: {p['freq']}}}}}"]
        for k in range(1, n + 1):
            nxt = f"m{k + 1}" if k < n else "ground"
            lines += [f"  M{k}: {{type: mass, nodes: [m{k}], m: {p['m']}}}",
                      f"  K{k}: {{type: spring, nodes: [m{k}, {nxt}], force: k*x + k3*x^3}}",
                      f"  B{k}: {{type: damper, nodes: [m{k}, {nxt}], b: {p['b']}}}"]
    elif c.family == "diodes":
        d = {k: _num(v) for k, v in DIODES.items()}
        lines += [f"title: diode-RC ladder, {n} sections", "domain: electrical", "elements:",
                  "  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: sine, "
                  f"amplitude: {_num(amplitude(n))}, frequency: {d['freq']}}}}}"]
        prev = "in"
        for k in range(1, n + 1):
            lines += [f"  D{k}: {{type: diode, nodes: [{prev}, n{k}], model: shockley, "
                      f"is: {d['i_s']}, n: {d['n']}, vt: {d['vt']}}}",
                      f"  R{k}: {{type: resistor, nodes: [n{k}, ground], R: {d['R']}}}",
                      f"  C{k}: {{type: capacitor, nodes: [n{k}, ground], C: {d['C']}}}"]
            prev = f"n{k}"
    else:
        raise ValueError(f"unknown nonlinear family {c.family!r}")
    tr = f"stop: {_num(c.stop)}, step: {_num(c.step)}, rtol: {_num(rtol)}"
    if method:
        tr += f", method: {method}"
    lines += ["analyses:", f"  transient: {{{tr}}}", "probes: [" + ", ".join(c.probes) + "]", ""]
    return "\n".join(lines)


# ---------------------------------------------------------------- ngspice decks
def spice_deck(c: Circuit, stem: str, save_probes: bool = True, reltol: float | None = None,
               tmax: float | None = None) -> str:
    """The ngspice deck (module docstring): default tolerances, `.tran TSTEP TSTOP` (`uic`
    for the chain), `wrdata` of the probes in their order to ``STEM_tran.txt``; `save_probes`
    keeps only the probed vectors (as netsim records only its probes). `reltol` and `tmax`
    (tests only: the benchmark uses ngspice's defaults) tighten RELTOL, with ABSTOL, VNTOL and
    CHGTOL scaled to it, and bound ngspice's step, to check that the deck is the circuit."""
    limit = f" 0 {_num(tmax)}" if tmax else ""
    n = c.n
    vecs = " ".join(c.probes)
    if c.family == "cubic":
        p = {k: _num(v) for k, v in CUBIC.items()}
        lines = [f"* {c.name}: chain of {n} masses with cubic springs, mobility analog "
                 "(v = velocity, i = force)",
                 f"I_F1 0 m1 SIN(0 {p['F0']} {p['freq']} 0 0 0)"]
        for k in range(1, n + 1):
            nxt = f"m{k + 1}" if k < n else "0"
            lines += [f"C_M{k} m{k} 0 {p['m']}",
                      f"R_B{k} m{k} {nxt} {_num(1 / CUBIC['b'])}",
                      f"G_X{k} 0 x{k} m{k} {nxt} 1",          # flux: C = 1 F integrates v(p) - v(n)
                      f"C_X{k} x{k} 0 1",
                      f"B_K{k} m{k} {nxt} I = {p['k']}*v(x{k}) + {p['k3']}*v(x{k})*v(x{k})*v(x{k})"]
        tran = f".tran {_num(c.step)} {_num(c.stop)}{limit} uic"
        opts = []
    elif c.family == "diodes":
        d = DIODES
        lines = [f"* {c.name}: diode-RC ladder, {n} sections",
                 f"V_V1 in 0 SIN(0 {_num(amplitude(n))} {_num(d['freq'])} 0 0 0)"]
        prev = "in"
        for k in range(1, n + 1):
            lines += [f"D_D{k} {prev} n{k} dmod",
                      f"R_R{k} n{k} 0 {_num(d['R'])}",
                      f"C_C{k} n{k} 0 {_num(d['C'])}"]
            prev = f"n{k}"
        lines.append(f".model dmod D(IS={_num(d['i_s'])} N={_num(d['n'])} RS=0 CJO=0 TT=0)")
        tran = f".tran {_num(c.step)} {_num(c.stop)}{limit}"
        opts = [f".options temp={SPICE_TEMP} tnom={SPICE_TEMP}"]
    else:
        raise ValueError(f"unknown nonlinear family {c.family!r}")
    if save_probes:
        lines.append(f".save {vecs}")
    if reltol:
        lines.append(f".options reltol={reltol:g} abstol={reltol * 1e-6:g} vntol={reltol * 1e-3:g} "
                     f"chgtol={reltol * 1e-11:g}")
    lines += opts + [tran, ".control", "set wr_singlescale", "set wr_vecnames", "set numdgt=15",
                     "run", "setplot tran1", f"wrdata {stem}_tran.txt {vecs}", ".endc", ".end", ""]
    return "\n".join(lines)


# ---------------------------------------------------------------- reference ODE
def _matrix(data, rows, cols, size):
    """The Jacobian: sparse (scipy's Radau then factors it with splu), dense below 64 states
    (where LAPACK is faster)."""
    m = sp.csc_matrix((data, (rows, cols)), shape=(size, size))
    return m.toarray() if size < 64 else m


class ChainODE:
    """The cubic chain's ODE (module docstring) with its analytic sparse Jacobian."""

    def __init__(self, n: int):
        self.n = n
        c = CUBIC
        self.m, self.k, self.k3, self.b = c["m"], c["k"], c["k3"], c["b"]
        self.w, self.F0 = 2 * math.pi * c["freq"], c["F0"]
        # the Jacobian's pattern: x rows (v_k, v_k+1), v rows (x_k-1, x_k, v_k-1, v_k, v_k+1)
        N = n
        k = np.arange(N)
        rows = [k, k[:-1]]
        cols = [N + k, N + k[:-1] + 1]
        self._xv = (np.ones(N), -np.ones(N - 1))
        rows += [N + k[1:], N + k, N + k[1:], N + k, N + k[:-1]]
        cols += [k[1:] - 1, k, N + k[1:] - 1, N + k, N + k[:-1] + 1]
        self.rows, self.cols = np.concatenate(rows), np.concatenate(cols)
        vv = np.full(N, -2 * self.b / self.m)
        vv[0] = -self.b / self.m
        self._vv = vv

    def scales(self) -> np.ndarray:
        """Each state's magnitude scale (for the absolute tolerance): F0/k, F0/sqrt(k·m)."""
        return np.concatenate([np.full(self.n, self.F0 / self.k),
                               np.full(self.n, self.F0 / math.sqrt(self.k * self.m))])

    def rhs(self, t, y):
        N = self.n
        x, v = y[:N], y[N:]
        dv = v.copy()
        dv[:-1] -= v[1:]                      # v_k - v_k+1
        f = self.k * x + self.k3 * x ** 3 + self.b * dv
        acc = -f
        acc[1:] += f[:-1]
        acc[0] += self.F0 * math.sin(self.w * t)
        return np.concatenate([dv, acc / self.m])

    def jac(self, t, y):
        N = self.n
        x = y[:N]
        g = (self.k + 3 * self.k3 * x ** 2) / self.m
        bm = self.b / self.m
        data = np.concatenate([self._xv[0], self._xv[1], g[:-1], -g, np.full(N - 1, bm), self._vv,
                               np.full(N - 1, bm)])
        return _matrix(data, self.rows, self.cols, 2 * N)


class DiodeODE:
    """The diode ladder's ODE (module docstring) with its analytic sparse Jacobian."""

    def __init__(self, n: int):
        self.n = n
        d = DIODES
        self.i_s, self.nvt, self.R, self.C = d["i_s"], d["n"] * d["vt"], d["R"], d["C"]
        self.amp, self.w = amplitude(n), 2 * math.pi * d["freq"]
        k = np.arange(n)
        self.rows = np.concatenate([k, k[1:], k[:-1]])
        self.cols = np.concatenate([k, k[1:] - 1, k[:-1] + 1])

    def scales(self) -> np.ndarray:
        return np.full(self.n, self.amp)

    def _drops(self, t, y):
        prev = np.empty_like(y)
        prev[0] = self.amp * math.sin(self.w * t)
        prev[1:] = y[:-1]
        with np.errstate(over="ignore"):    # an explicit trial step may overshoot (DOP853)
            return np.exp((prev - y) / self.nvt)

    def rhs(self, t, y):
        e = self._drops(t, y)
        i = self.i_s * (e - 1.0)
        out = i - y / self.R
        with np.errstate(invalid="ignore"):
            out[:-1] -= i[1:]
        return out / self.C

    def jac(self, t, y):
        g = self.i_s / self.nvt * self._drops(t, y)
        diag = -g - 1.0 / self.R
        diag[:-1] -= g[1:]
        data = np.concatenate([diag, g[1:], g[1:]]) / self.C
        return _matrix(data, self.rows, self.cols, self.n)


def ode(c: Circuit):
    """The family's ODE object (rhs, jac, scales) and the probes' state indices."""
    secs = probe_sections(c.n)
    if c.family == "cubic":
        return ChainODE(c.n), [c.n + k - 1 for k in secs]
    if c.family == "diodes":
        return DiodeODE(c.n), [k - 1 for k in secs]
    raise ValueError(f"unknown nonlinear family {c.family!r}")


def grid(c: Circuit) -> np.ndarray:
    """netsim's output grid: 0, step, ..., stop."""
    return c.step * np.arange(int(round(c.stop / c.step)) + 1)


def solve(c: Circuit, rtol=RTOL, atol=ATOL, extra_times=None, method="Radau"):
    """Probe values (n_probes x n_grid) on the output grid; with `extra_times` also at those
    times (a pair). `method`: scipy's "Radau" (the reference) or "DOP853" (its check)."""
    from scipy.integrate import DOP853, Radau

    sys_, pix = ode(c)
    t_out = grid(c)
    want = t_out if extra_times is None else np.concatenate([t_out, np.asarray(extra_times, float)])
    order = np.argsort(want, kind="stable")
    tq = want[order]
    vals = np.empty((len(pix), tq.size))
    pix = np.asarray(pix)
    y0 = np.zeros(sys_.n * (2 if c.family == "cubic" else 1))
    tol = atol * sys_.scales()
    if method == "Radau":
        solver = Radau(sys_.rhs, 0.0, y0, c.stop, rtol=rtol, atol=tol, jac=sys_.jac)
    else:
        solver = DOP853(sys_.rhs, 0.0, y0, c.stop, rtol=rtol, atol=tol)
    gi = 0
    while gi < tq.size and tq[gi] <= 0.0:
        vals[:, gi] = y0[pix]
        gi += 1
    while solver.status == "running":
        t_old = solver.t
        msg = solver.step()
        if solver.status == "failed":
            raise RuntimeError(f"reference failed at t = {t_old}: {msg}")
        j = gi
        while j < tq.size and tq[j] <= solver.t:
            j += 1
        if j > gi:
            dense = solver.dense_output()
            for q in range(gi, j):
                vals[:, q] = solver.y[pix] if tq[q] == solver.t else dense(tq[q])[pix]
            gi = j
    vals[:, gi:] = solver.y[pix][:, None]
    from reference import unsorted

    return unsorted(vals, order, t_out.size, extra_times is not None)


def _key(c, rtol, atol):
    txt = json.dumps([VERSION, c.family, c.n, c.stop, c.step, CUBIC, DIODES, rtol, atol], sort_keys=True)
    return hashlib.sha1(txt.encode()).hexdigest()[:12]


def cached(c: Circuit, extra_times=None, rtol=RTOL, atol=ATOL, log=print):
    """The reference on the output grid (and at `extra_times`, then a pair), from
    benchmarks/.cache/, computed and stored when missing (reference.cached_by)."""
    from reference import cached_by

    return cached_by(c, solve, f"nlref_{c.name}_{_key(c, rtol, atol)}", f"Radau rtol {rtol:g}",
                     extra_times, rtol, atol, log)


def netsim_reference(c: Circuit, rtol: float = 1e-9, log=print) -> np.ndarray:
    """Where the Radau reference is unaffordable (scipy's Radau takes tens of minutes at
    N = 10^3 on a shared core): netsim itself at `rtol` (5 decades below the benchmarked
    1e-4), on the output grid, cached. Not independent: it only measures ngspice's error and
    netsim's at loose tolerances against netsim's converged solution; the table marks it."""
    import netsim

    CACHE.mkdir(exist_ok=True)
    path = CACHE / f"nlnetsim_{c.name}_{_key(c, rtol, 0.0)}.npz"
    if path.exists():
        return np.load(path)["grid"]
    t0 = time.perf_counter()
    log(f"  reference {c.name} (netsim rtol {rtol:g}) ...")
    res = netsim.simulate(netsim.loads(netsim_netlist(c, rtol), file=f"{c.name}.yaml"))
    vals = np.asarray(res.values, float)
    np.savez(path, grid=vals)
    log(f"  reference {c.name}: {time.perf_counter() - t0:.1f} s")
    return vals


def validate(sizes=(10,), log=print) -> list:
    """The reference's own error: Radau rtol 1e-11 against DOP853 at rtol 1e-12 (explicit,
    order 8: a different method), max |difference| / the largest probe peak."""
    rows = []
    for fam in FAMILIES:
        for n in sizes:
            c = circuit(fam, n)
            t0 = time.perf_counter()
            ref = solve(c)
            t_ref = time.perf_counter() - t0
            other = solve(c, RTOL / 10, ATOL / 10, method="DOP853")
            err = float(np.abs(ref - other).max() / np.abs(other).max())
            rows.append(dict(family=fam, n=n, ref_seconds=t_ref, vs_dop853=err))
            log(f"  {fam:6s} N={n:<6d} reference {t_ref:6.2f} s; vs DOP853 rtol 1e-12: {err:.1e}")
    return rows
