"""Reference solutions, independent of netsim: the hand-derived state-space ODE of
circuits.state_space (y' = A·y + b·u(t), no algebraic unknowns) integrated with scipy's
DOP853 (explicit Runge-Kutta of order 8, dense output of order 7) at rtol 1e-11 and an
absolute tolerance 1e-13 of the drive amplitude per state, segment by segment between the
pulse corners (so no step straddles a kink of the input).

Both families are only mildly stiff at these tolerances (the fastest modes: |lambda| about
6e6 1/s for the ladder, 2e4 1/s for the chain), so the explicit method is accuracy-bound,
not stability-bound, and costs roughly as much as a fine fixed-step run. Its own error is
checked in `validate()` against a run at 100x tighter tolerance and against netsim's exact
dense path (rtol 1e-10) at small N; results are cached in benchmarks/.cache/.
"""
from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path

import numpy as np

import circuits

HERE = Path(__file__).resolve().parent
CACHE = HERE / ".cache"
RTOL, ATOL = 1e-11, 1e-13
VERSION = 3   # bump when the circuits or the method change (invalidates the cache)


def grid(c: circuits.Circuit) -> np.ndarray:
    """netsim's output grid: 0, step, ..., stop."""
    m = int(round(c.stop / c.step))
    return c.step * np.arange(m + 1)


def solve(c: circuits.Circuit, rtol=RTOL, atol=ATOL, extra_times=None) -> np.ndarray:
    """Probe values (n_probes x n_grid) on the output grid; with `extra_times` also
    (n_probes x len(extra_times)) at those times (e.g. ngspice's own time points)."""
    from scipy.integrate import DOP853

    A, b, u, pix, bps = circuits.state_space(c)
    t_out = grid(c)
    want = t_out if extra_times is None else np.concatenate([t_out, np.asarray(extra_times, float)])
    order = np.argsort(want, kind="stable")
    tq = want[order]
    vals = np.empty((len(pix), tq.size))
    edges = [0.0] + list(bps) + [c.stop]
    y = np.zeros(A.shape[0])
    pix = np.asarray(pix)
    gi = 0

    def rhs(t, yy):
        return A @ yy + b * float(u(t))

    for i in range(len(edges) - 1):
        a, bb = edges[i], edges[i + 1]
        last = i == len(edges) - 2
        while gi < tq.size and tq[gi] <= a:     # samples on a corner: the state there
            vals[:, gi] = y[pix]
            gi += 1
        # only the probes are kept: step DOP853 by hand and evaluate its dense output (order
        # 7) at the requested times inside each step
        solver = DOP853(rhs, a, y, bb, rtol=rtol, atol=atol)
        while solver.status == "running":
            t_old = solver.t
            msg = solver.step()
            if solver.status == "failed":
                raise RuntimeError(f"reference failed at t = {t_old}: {msg}")
            t_new = solver.t
            j = gi
            while j < tq.size and (tq[j] < t_new or (tq[j] <= t_new and (last or t_new < bb))):
                j += 1
            if j > gi:
                dense = solver.dense_output()
                for k in range(gi, j):
                    vals[:, k] = dense(tq[k])[pix] if tq[k] < t_new else solver.y[pix]
                gi = j
        y = solver.y
    while gi < tq.size:
        vals[:, gi] = y[pix]
        gi += 1
    return unsorted(vals, order, t_out.size, extra_times is not None)


def unsorted(vals, order, n_out: int, extra: bool):
    """The values at the sorted query times `vals` put back in the order asked (`order`: the
    sorting's permutation); with `extra`, the pair (the output grid's n_out, the rest)."""
    out = np.empty_like(vals)
    out[:, order] = vals
    return (out[:, :n_out], out[:, n_out:]) if extra else out


def _key(c, rtol, atol):
    txt = json.dumps([VERSION, c.family, c.n, c.stop, c.step, circuits.LADDER, circuits.CHAIN,
                      circuits.motors.MOTORS,
                      rtol, atol], sort_keys=True, default=str)
    return hashlib.sha1(txt.encode()).hexdigest()[:12]


def cached(c: circuits.Circuit, extra_times=None, rtol=RTOL, atol=ATOL, log=print):
    """The reference on the output grid (and at `extra_times`, if given: then a pair), from
    the cache (benchmarks/.cache/), computing and storing it when missing."""
    return cached_by(c, solve, f"ref_{c.name}_{_key(c, rtol, atol)}", f"DOP853 rtol {rtol:g}",
                     extra_times, rtol, atol, log)


def cached_by(c, solver, base, label, extra_times=None, rtol=RTOL, atol=ATOL, log=print):
    """`solver(c, rtol, atol, extra_times)` on the output grid (and at `extra_times`: then a
    pair), cached in benchmarks/.cache/ under `base` (the circuit and its tolerances); the
    linear families' reference and the nonlinear ones' (benchmarks/nonlinear.py) share it."""
    CACHE.mkdir(exist_ok=True)
    if extra_times is None:
        hits = sorted(CACHE.glob(base + "*.npz"))
        if hits:
            return np.load(hits[0])["grid"]
        path = CACHE / f"{base}.npz"
    else:
        h = hashlib.sha1(np.ascontiguousarray(extra_times, dtype=float).tobytes()).hexdigest()[:10]
        path = CACHE / f"{base}_{h}.npz"
        if path.exists():
            z = np.load(path)
            return z["grid"], z["extra"]
    t0 = time.perf_counter()
    log(f"  reference {c.name} ({label}) ...")
    res = solver(c, rtol, atol, extra_times)
    if extra_times is None:
        np.savez(path, grid=res)
    else:
        np.savez(path, grid=res[0], extra=res[1])
    log(f"  reference {c.name}: {time.perf_counter() - t0:.1f} s")
    return res


def max_error(values: np.ndarray, ref: np.ndarray) -> float:
    """The benchmark's error: max over probes and output times of |y - y_ref|, divided by the
    largest peak of the reference probes (for both families the drive amplitude scale, 1 V or
    1 m/s). Per-probe errors relative to each probe's own peak are in `per_probe`."""
    scale = float(np.abs(ref).max())
    return float(np.abs(values - ref).max() / scale)


def per_probe(values: np.ndarray, ref: np.ndarray) -> list:
    """Max |error| of each probe relative to its own peak (inf-safe)."""
    out = []
    for v, r in zip(values, ref):
        pk = float(np.abs(r).max())
        out.append(float(np.abs(v - r).max() / pk) if pk > 0 else float(np.abs(v - r).max()))
    return out


def validate(sizes=(10, 100), log=print) -> list:
    """The reference's own error: vs a 100x tighter DOP853 run and vs netsim's dense path."""
    import netsim

    rows = []
    for fam in circuits.FAMILIES:
        for n in sizes:
            c = circuits.circuit(fam, n)
            t0 = time.perf_counter()
            ref = solve(c)
            t_ref = time.perf_counter() - t0
            tight = solve(c, RTOL / 100, ATOL / 100)
            net = netsim.loads(circuits.netsim_netlist(c, 1e-10, "auto"), file=f"{c.name}.yaml")
            res = netsim.simulate(net)
            rows.append(dict(family=fam, n=n, ref_seconds=t_ref,
                             vs_tighter=max_error(ref, tight),
                             vs_netsim_dense=max_error(res.values, ref), netsim_method=res.method))
            log(f"  {fam:6s} N={n:<6d} reference {t_ref:6.2f} s; vs 100x tighter "
                f"{rows[-1]['vs_tighter']:.1e}; vs netsim dense ({res.method}, rtol 1e-10) "
                f"{rows[-1]['vs_netsim_dense']:.1e}")
    return rows


if __name__ == "__main__":
    os.chdir(HERE)
    validate()
