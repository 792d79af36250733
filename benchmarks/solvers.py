"""Per-step cost of netsim's stepper versus one triangular solve pair of the same matrix,
and the sparse-solver comparison behind netsim's choice.

    python benchmarks/solvers.py [--sizes 1000,10000,100000] [--families ladder,chain]

The matrix is the one netsim's trapezoid factors, M = E/h + G/2, from netsim's own
assembly (`netsim.load`, `netsim.engine.assemble.assemble`), at h = the output step. Timed
(medians of batches, in-process, one core busy):
- SuperLU (scipy.sparse.linalg.splu, COLAMD column order): `lu.solve(b)`;
- SuperLU on the RCM-reordered matrix with its natural order;
- banded LAPACK after RCM as netsim does it: `netsim.engine.integrators.linsolve.Factored(...).solve(b)` (dgbtrs
  plus the permutation gather and scatter), and the bare `dgbtrs` call;
- KLU (PyPI wheel `pyklu`, module PyKLU) when it is importable.
netsim's per-step cost is its Stepper's run time (pilot march included) divided by the
number of steps it took (accepted + rejected, pilot included).
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import scipy.sparse as sp

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import circuits  # noqa: E402


def _timeit(fn, min_time=0.3, batches=7):
    """Median seconds per call of fn(), over `batches` batches sized to ~min_time/batches."""
    fn()
    t0 = time.perf_counter()
    fn()
    one = max(time.perf_counter() - t0, 1e-7)
    k = max(1, int(min_time / batches / one))
    res = []
    for _ in range(batches):
        t0 = time.perf_counter()
        for _ in range(k):
            fn()
        res.append((time.perf_counter() - t0) / k)
    return statistics.median(res)


def load_system(family, n, rtol, out_dir):
    import netsim
    from netsim.engine.assemble import assemble

    c = circuits.circuit(family, n)
    path = Path(out_dir) / f"{c.name}_rtol{rtol:g}.yaml"
    path.write_text(circuits.netsim_netlist(c, rtol))
    t0 = time.perf_counter()
    net = netsim.load(str(path))
    t_load = time.perf_counter() - t0
    tr = net.analyses["transient"]
    t0 = time.perf_counter()
    try:
        from netsim.engine.topology import check

        check(net)
    except ImportError:
        pass
    system = assemble(net, None, tr.initial)
    t_asm = time.perf_counter() - t0
    return c, net, tr, system, t_load, t_asm


_NB = {}
NETSIM_KEY = [None]


def _numba_gbtrs():
    """A compiled dgbtrs (numba, if importable): what a compiled loop costs per solve."""
    if "f" in _NB:
        return _NB["f"]
    try:
        import numba
    except ImportError:
        _NB["f"] = None
        return None

    @numba.njit(cache=False, nogil=True)
    def gbtrs(ab, kl, ku, piv, b):
        n = b.shape[0]
        kd = kl + ku
        for j in range(n - 1):          # L: row interchanges and unit lower band
            l = piv[j]          # scipy returns 0-based pivots
            if l != j:
                tmp = b[l]
                b[l] = b[j]
                b[j] = tmp
            bj = b[j]
            lm = min(kl, n - j - 1)
            for i in range(1, lm + 1):
                b[j + i] -= ab[kd + i, j] * bj
        for j in range(n - 1, -1, -1):  # U: upper band with kl+ku superdiagonals
            xj = b[j] / ab[kd, j]
            b[j] = xj
            for i in range(max(0, j - kd), j):
                b[i] -= ab[kd + i - j, j] * xj

    @numba.njit(cache=False, nogil=True)
    def gbtrs_inv(ab, kl, ku, piv, inv, b):
        """The same with stored reciprocals of U's diagonal: no division on the critical path."""
        n = b.shape[0]
        kd = kl + ku
        for j in range(n - 1):
            l = piv[j]
            if l != j:
                tmp = b[l]
                b[l] = b[j]
                b[j] = tmp
            bj = b[j]
            lm = min(kl, n - j - 1)
            for i in range(1, lm + 1):
                b[j + i] -= ab[kd + i, j] * bj
        for j in range(n - 1, -1, -1):
            xj = b[j] * inv[j]
            b[j] = xj
            for i in range(max(0, j - kd), j):
                b[i] -= ab[kd + i - j, j] * xj
    _NB["f"] = gbtrs
    _NB["inv"] = gbtrs_inv
    return gbtrs


def solve_costs(E, G, h, with_klu=True):
    """{solver: (factor s, solve s, nnz of the factors)} for M = E/h + G/2."""
    from scipy.sparse.linalg import splu

    M = (E / h + 0.5 * G).tocsr()
    n = M.shape[0]
    b = np.random.default_rng(0).standard_normal(n)
    out = {}

    t0 = time.perf_counter()
    lu = splu(M.tocsc(), permc_spec="COLAMD")
    tf = time.perf_counter() - t0
    out["SuperLU (COLAMD)"] = (tf, _timeit(lambda: lu.solve(b)), lu.L.nnz + lu.U.nnz)

    try:
        from netsim.engine.integrators.linsolve import Factored, rcm_ordering as _ordering

        perm, band = _ordering(E.tocsr(), G.tocsr())
    except ImportError:
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        Factored, band = None, None
        pat = (abs(E) + abs(G)).tocsr()
        perm = reverse_cuthill_mckee((pat + pat.T).tocsr(), symmetric_mode=True)
    Mp = M[perm][:, perm].tocsc()
    t0 = time.perf_counter()
    lu2 = splu(Mp, permc_spec="NATURAL")
    tf = time.perf_counter() - t0
    out["SuperLU (RCM, natural)"] = (tf, _timeit(lambda: lu2.solve(b)), lu2.L.nnz + lu2.U.nnz)

    if Factored is not None and band is not None:
        from scipy.linalg import lapack

        t0 = time.perf_counter()
        f = Factored(M[perm][:, perm].tocsr(), band)     # netsim permutes the unknowns once
        tf = time.perf_counter() - t0
        kl, ku = band
        out[f"netsim Factored: {f.kind} after RCM (kl={kl}, ku={ku})"] = (
            tf, _timeit(lambda: f.solve(b)), n * (2 * kl + ku + 1))
        NETSIM_KEY[0] = next(k for k in out if k.startswith("netsim Factored"))
        # the bare dgbtrs call, without the permutation gather/scatter
        P = M[perm][:, perm].tocoo()
        ab = np.zeros((2 * kl + ku + 1, n))
        ab[kl + ku + P.row - P.col, P.col] = P.data
        luab, piv, info = lapack.dgbtrf(ab, kl, ku)
        bp = b[perm].copy()
        out["  bare dgbtrs (no permutation)"] = (None, _timeit(lambda: lapack.dgbtrs(luab, kl, ku, bp, piv)), None)
        if kl == 1 and ku == 1:   # tridiagonal after RCM: LAPACK's dedicated dgttrf/dgttrs
            Pd = M[perm][:, perm]
            dl, d, du = Pd.diagonal(-1).copy(), Pd.diagonal(0).copy(), Pd.diagonal(1).copy()
            t0 = time.perf_counter()
            tri = lapack.dgttrf(dl, d, du)
            tf = time.perf_counter() - t0
            out["  tridiagonal dgttrs (no permutation)"] = (
                tf, _timeit(lambda: lapack.dgttrs(*tri[:4], tri[4], bp)), None)
        gbtrs = _numba_gbtrs()
        if gbtrs is not None:
            lu_f = np.asfortranarray(luab)
            piv32 = np.asarray(piv, np.int64)
            x = bp.copy()
            gbtrs(lu_f, kl, ku, piv32, x)
            ref = lapack.dgbtrs(luab, kl, ku, bp, piv)[0]
            assert np.allclose(x, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())

            def nb_solve():
                y = bp.copy()
                gbtrs(lu_f, kl, ku, piv32, y)
                return y
            out["  compiled banded solve (numba loop on dgbtrf's factors)"] = (None, _timeit(nb_solve), None)
            inv = 1.0 / lu_f[kl + ku]
            gi = _NB["inv"]
            y = bp.copy()
            gi(lu_f, kl, ku, piv32, inv, y)
            assert np.allclose(y, ref, rtol=1e-9, atol=1e-12 * np.abs(ref).max())

            def nb_solve_inv():
                y = bp.copy()
                gi(lu_f, kl, ku, piv32, inv, y)
                return y
            out["  compiled banded solve, reciprocal pivots (numba)"] = (None, _timeit(nb_solve_inv), None)
    if with_klu:
        try:
            import PyKLU

            Mc = sp.csc_matrix(M)
            t0 = time.perf_counter()
            k = PyKLU.Klu(Mc)
            tf = time.perf_counter() - t0
            out["KLU (pyklu wheel)"] = (tf, _timeit(lambda: k.solve(b)), None)
        except ImportError:
            pass
    # a sparse matrix-vector product of the same size, for scale (the stepper does ~3 per step)
    out["  one sparse matvec E@x (scale)"] = (None, _timeit(lambda: E @ b), E.nnz)
    return out


def _scheme_cost(system, tr, scheme):
    """One in-process run of netsim's sparse stepper with `scheme`; its per-step cost and the
    cost of one solve with each matrix it factored at its longest step."""
    from netsim.engine.integrators.sparse import Stepper

    st = Stepper(system, scheme=scheme)
    st.run(tr.grid(), tr.stop, tr.rtol, tr.atol)
    tm = st.timing
    steps = st.steps + st.rejected
    row = dict(scheme=scheme, method=st.used, steps=st.steps, rejected=st.rejected,
               pilot_s=tm["pilot_s"], march_s=tm["march_s"], per_step_s=tm["march_s"] / max(steps, 1))
    rng = np.random.default_rng(1)
    b = rng.uniform(-1, 1, st.E.shape[0])
    if scheme == "radau":
        h = max(st.radau.cache)
        real, cplx = st.radau.cache[h]
        bc = b + 1j * rng.uniform(-1, 1, b.size)
        row.update(h=h, real_solve_s=_timeit(lambda: real.solve(b)),
                   complex_solve_s=_timeit(lambda: cplx.solve(bc)), solver=real.kind)
        row["step_solves_s"] = 2 * row["real_solve_s"] + row["complex_solve_s"]   # 1 real, 1 complex, 1 real (error)
    else:
        h = max(k[0] for k in st.cache if k[1] == 0.5)
        f = st.cache[(h, 0.5)]
        row.update(h=h, real_solve_s=_timeit(lambda: f.solve(b)), solver=f.kind)
        row["step_solves_s"] = row["real_solve_s"]
    row["per_step_over_solve_pair"] = row["per_step_s"] / row["real_solve_s"]
    row["per_step_over_own_solves"] = row["per_step_s"] / row["step_solves_s"]
    return row


def step_cost(family, n, rtol, out_dir, log=print):
    """netsim's per-step cost at N (both sparse schemes) vs one triangular solve pair of the
    matrices it factored; plus the solver comparison on E/h + G/2; a dict for the report."""
    c, net, tr, system, t_load, t_asm = load_system(family, n, rtol, out_dir)
    E, G = system.E.tocsr(), system.G.tocsr()
    row = dict(family=family, n=n, rtol=rtol, unknowns=int(E.shape[0]), load_s=t_load, assemble_s=t_asm,
               schemes=[])
    for scheme in ("radau", "trapezoid"):
        try:
            r = _scheme_cost(system, tr, scheme)
        except Exception as exc:  # the stepper is netsim's internal API: report, don't crash
            r = dict(scheme=scheme, error=f"{type(exc).__name__}: {exc}")
        row["schemes"].append(r)
        if "per_step_s" in r:
            log(f"  {family} N={n} {r['method']}: {r['steps']} steps + {r['rejected']} rejected, "
                f"{r['per_step_s'] * 1e6:.0f} us/step = {r['per_step_over_solve_pair']:.2f} x one real "
                f"solve pair ({r['real_solve_s'] * 1e6:.0f} us), {r['per_step_over_own_solves']:.2f} x the "
                "solves a step makes")
    costs = solve_costs(E, G, c.step)
    row["solvers"] = {k: dict(factor_s=v[0], solve_s=v[1], nnz=v[2]) for k, v in costs.items()}
    return row


def render(rows):
    lines = ["Per-step cost vs one triangular solve pair of the matrix netsim factored at its longest "
             "step (in-process, medians; the pilot pass excluded). A radau5 step solves with the real "
             "matrix twice (stages, error estimate) and with the complex one once; a trapezoid step once.", "",
             "| family | N | rtol | unknowns | scheme (solver) | steps (+rej.) | run s | per step | "
             "one real solve pair | per step / real solve pair | the step's own solves | per step / own solves |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        for s in r.get("schemes", []):
            if "per_step_s" not in s:
                lines.append(f"| {r['family']} | {r['n']:,} | {r['rtol']:g} | {r['unknowns']:,} | {s['scheme']}: "
                             f"{s.get('error')} |")
                continue
            lines.append(f"| {r['family']} | {r['n']:,} | {r['rtol']:g} | {r['unknowns']:,} | {s['scheme']} "
                         f"({s['solver']}) | {s['steps']} (+{s['rejected']}) | {s['march_s']:.2f} | "
                         f"{s['per_step_s'] * 1e6:.0f} µs | {s['real_solve_s'] * 1e6:.0f} µs | "
                         f"{s['per_step_over_solve_pair']:.2f}× | {s['step_solves_s'] * 1e6:.0f} µs | "
                         f"{s['per_step_over_own_solves']:.2f}× |")
    lines += ["", "Solvers on the same matrix E/h + G/2 at h = the output step (factor once, then one "
              "solve = forward + back substitution):", "",
              "| family | N | solver | factor | solve | stored factor entries |", "|---|---|---|---|---|---|"]
    for r in rows:
        for name, s in r["solvers"].items():
            f = "—" if s["factor_s"] is None else f"{s['factor_s'] * 1e3:.1f} ms"
            nnz = "—" if s["nnz"] is None else f"{s['nnz']:,}"
            lines.append(f"| {r['family']} | {r['n']:,} | {name} | {f} | {s['solve_s'] * 1e6:.1f} µs | {nnz} |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="1000,10000,100000")
    ap.add_argument("--families", default="ladder,chain")
    ap.add_argument("--rtol", type=float, default=1e-4)
    ap.add_argument("--no-stepper", action="store_true", help="solvers only, no netsim run")
    args = ap.parse_args(argv)
    out = HERE / "out"
    out.mkdir(exist_ok=True)
    rows = []
    for fam in args.families.split(","):
        for n in (int(s) for s in args.sizes.split(",")):
            if args.no_stepper:
                c, net, tr, system, tl, ta = load_system(fam, n, args.rtol, out)
                costs = solve_costs(system.E.tocsr(), system.G.tocsr(), c.step)
                rows.append(dict(family=fam, n=n, unknowns=system.E.shape[0], stepper_error="not run",
                                 solvers={k: dict(factor_s=v[0], solve_s=v[1], nnz=v[2]) for k, v in costs.items()}))
            else:
                rows.append(step_cost(fam, n, args.rtol, out))
    print(render(rows))


if __name__ == "__main__":
    main()
