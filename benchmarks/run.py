#!/usr/bin/env python
"""netsim vs ngspice on RLC ladders, mass-spring-damper chains and motor chains (couplers:
DC motors on gears, benchmarks/motors.py) — one command.

    python benchmarks/run.py                       # default: N = 10,100,1000,10000,100000, 3 repeats
    python benchmarks/run.py --quick               # N <= 1000, 1 repeat (about a minute)
    python benchmarks/run.py --sizes 10,1000,10000 --repeat 3 --families ladder,chain
    python benchmarks/run.py --families motors --sizes 10,100,1000 --step-cost ''
    python benchmarks/run.py --families cubic,diodes --sizes 10,100,1000 --step-cost ''
    python benchmarks/run.py --families cubic --sizes 10000 --no-match --step-cost ''

Nonlinear families (extension B, benchmarks/nonlinear.py; not run by default): `cubic`, a
chain of masses with cubic springs (ngspice: B sources on flux integrators), and `diodes`, a
diode-RC ladder (ngspice's diode model); their reference is scipy's Radau at rtol 1e-11.

For each family and N it writes the same circuit as a netsim netlist and an ngspice deck
(`netsim spice`'s of that netlist, benchmarks/out/), runs both as whole processes (`python -m netsim run X.yaml --out DIR
--json`, `ngspice -b X.cir`), takes wall-clock medians of --repeat runs and the peak
resident memory of each process (os.wait4), checks both against an independent reference
(reference.py: DOP853 at rtol 1e-11 on a hand-derived ODE), and prints the table. Above
--ngspice-max sections ngspice is not run: its time is extrapolated from the two largest
measured N. The per-step cost section (solvers.py) compares netsim's steps with one sparse
triangular solve pair of the same matrix. Everything is written to benchmarks/out/results.json
and benchmarks/out/table.md.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import numpy as np  # noqa: E402

import circuits  # noqa: E402
import nonlinear  # noqa: E402
import reference  # noqa: E402

OUT = HERE / "out"
NOISY = 0.20        # (max - min) / median above this marks a row as noisy


def log(msg):
    print(msg, file=sys.stderr, flush=True)


# ---------------------------------------------------------------- families
class _Linear:
    """The linear families (circuits.py, motors.py; reference.py: DOP853)."""
    circuit = staticmethod(circuits.circuit)
    netsim_netlist = staticmethod(circuits.netsim_netlist)
    spice_deck = staticmethod(circuits.spice_deck)
    cached = staticmethod(reference.cached)
    grid = staticmethod(reference.grid)


def family_module(family):
    """Where a family's circuit, netlist, deck and reference come from: nonlinear.py for the
    nonlinear families (cubic, diodes: Radau reference), circuits.py/reference.py otherwise."""
    return nonlinear if family in nonlinear.FAMILIES else _Linear


# ---------------------------------------------------------------- processes
def run_process(cmd, cwd, tag, timeout=7200):
    """Run one process; (wall s, peak RSS MiB, exit code, stdout text)."""
    out_p, err_p = OUT / f"{tag}.stdout", OUT / f"{tag}.stderr"
    with open(out_p, "wb") as fo, open(err_p, "wb") as fe:
        t0 = time.perf_counter()
        p = subprocess.Popen(cmd, cwd=cwd, stdout=fo, stderr=fe, stdin=subprocess.DEVNULL)
        deadline = t0 + timeout
        while True:   # os.wait4 gives this child's own rusage (ru_maxrss in KiB on Linux)
            pid, status, ru = os.wait4(p.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() > deadline:
                p.kill()
                pid, status, ru = os.wait4(p.pid, 0)
                break
            time.sleep(0.002)
        wall = time.perf_counter() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    return wall, ru.ru_maxrss / 1024.0, p.returncode, out_p.read_text(errors="replace")


def netsim_cmd(yaml_path, out_dir):
    return [sys.executable, "-m", "netsim", "run", str(yaml_path), "--out", str(out_dir), "--json"]


def read_netsim_csv(path, n_probes):
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return data[:, 0], data[:, 1:1 + n_probes].T


def read_wrdata(path, n_probes):
    with open(path) as fh:
        fh.readline()
        data = np.loadtxt(fh, ndmin=2)
    return data[:, 0], data[:, 1:1 + n_probes].T


def spread(xs):
    if len(xs) < 2:
        return None
    med = statistics.median(xs)
    return (max(xs) - min(xs)) / med if med > 0 else 0.0


# ---------------------------------------------------------------- one size
def bench_netsim(c, rtol, repeat, ref, grid):
    tag = f"{c.name}_rtol{rtol:g}"
    yaml_path = OUT / f"{tag}.yaml"
    yaml_path.write_text(family_module(c.family).netsim_netlist(c, rtol))
    res_dir = OUT / f"res_{tag}"
    res_dir.mkdir(exist_ok=True)
    walls, mems = [], []
    values = None
    for r in range(repeat):
        wall, mem, rc, out = run_process(netsim_cmd(yaml_path, res_dir), ROOT, f"netsim_{tag}_{r}")
        if rc != 0:
            err = (OUT / f"netsim_{tag}_{r}.stderr").read_text(errors="replace")
            raise RuntimeError(f"netsim failed on {yaml_path} (exit {rc}):\n{err[-3000:]}")
        walls.append(wall)
        mems.append(mem)
        if values is None:
            info = json.loads(out)["analyses"]["transient"]
            t, values = read_netsim_csv(info["csv"], len(c.probes))
            if t.size != grid.size or np.abs(t - grid).max() > 1e-9 * c.stop:
                raise RuntimeError(f"netsim's output grid differs from the benchmark's ({t.size} points)")
            method = info.get("method")
        log(f"    netsim  {c.name} rtol {rtol:g} run {r + 1}/{repeat}: {wall:.2f} s, {mem:.0f} MiB")
    row = dict(netsim_s=statistics.median(walls), netsim_runs=walls, netsim_mib=max(mems),
               netsim_spread=spread(walls), netsim_method=method)
    if ref is not None:
        row["netsim_err"] = reference.max_error(values, ref)
        row["netsim_err_per_probe"] = reference.per_probe(values, ref)
    return row


NGSPICE_SAVE = [True]


def bench_ngspice(c, repeat):
    """Run the deck --repeat times; timings plus ngspice's own (t, values) of the first run."""
    tag = f"{c.name}_ngspice"
    data = OUT / f"{tag}_tran.txt"        # the deck's wrdata file: STEM_tran.txt
    cir = OUT / f"{tag}.cir"
    cir.write_text(family_module(c.family).spice_deck(c, str(OUT / tag), NGSPICE_SAVE[0]))
    walls, mems = [], []
    raw = None
    for r in range(repeat):
        if data.exists():
            data.unlink()
        wall, mem, rc, out = run_process([NGSPICE, "-b", str(cir)], OUT, f"ngspice_{c.name}_{r}")
        log_txt = out + (OUT / f"ngspice_{c.name}_{r}.stderr").read_text(errors="replace")
        # ngspice -b exits 1 after a .control run ("no simulations run" note): judge by output
        if not data.exists() or "error" in log_txt.lower():
            raise RuntimeError(f"ngspice failed on {cir} (exit {rc}):\n{log_txt[-3000:]}")
        walls.append(wall)
        mems.append(mem)
        if raw is None:
            raw = read_wrdata(data, len(c.probes))
        log(f"    ngspice {c.name} run {r + 1}/{repeat}: {wall:.2f} s, {mem:.0f} MiB")
    row = dict(ngspice_s=statistics.median(walls), ngspice_runs=walls, ngspice_mib=max(mems),
               ngspice_spread=spread(walls), ngspice_points=int(raw[0].size))
    return row, raw


def ngspice_errors(raw, ref_grid, ref_own, grid):
    """ngspice's error at its own time points (its solution), and on the output grid after
    linear interpolation of its points (what a user comparing on the common grid sees)."""
    t, vals = raw
    scale = float(np.abs(ref_grid).max())
    on_grid = np.array([np.interp(grid, t, v) for v in vals])
    return dict(ngspice_err=float(np.abs(vals - ref_own).max() / scale),
                ngspice_err_per_probe=reference.per_probe(vals, ref_own),
                ngspice_err_grid=reference.max_error(on_grid, ref_grid))


def ngspice_errors_on_grid(raw, ref_grid, grid):
    """ngspice's error when the reference exists only on the output grid (a netsim run): its
    points linearly interpolated onto the grid, used as its error too."""
    t, vals = raw
    on_grid = np.array([np.interp(grid, t, v) for v in vals])
    err = reference.max_error(on_grid, ref_grid)
    return dict(ngspice_err=err, ngspice_err_grid=err, ngspice_err_per_probe=reference.per_probe(on_grid, ref_grid))


MATCH_RTOLS = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8)


def match(c, srow, done, repeat, ref, grid, report):
    """netsim at equal accuracy: the loosest rtol of MATCH_RTOLS whose max error is no worse
    than ngspice's (probed with single runs), then timed with --repeat runs."""
    target = srow["ngspice_err"]
    probes = {r: row["netsim_err"] for r, row in done.items()}
    chosen = None
    for rtol in MATCH_RTOLS:
        if rtol not in probes:
            probes[rtol] = bench_netsim(c, rtol, 1, ref, grid)["netsim_err"]
            log(f"    (equal-accuracy search: rtol {rtol:g} -> err {probes[rtol]:.1e}, ngspice {target:.1e})")
        if probes[rtol] <= target:
            chosen = rtol
            break
    report.setdefault("match_search", []).append(dict(family=c.family, n=c.n, ngspice_err=target,
                                                      netsim_err_by_rtol={f"{k:g}": v for k, v in probes.items()}))
    if chosen is None:
        log(f"  no rtol down to {MATCH_RTOLS[-1]:g} reaches ngspice's error {target:.1e}")
        return
    if chosen in done:
        done[chosen]["matched"] = True
        return
    row = dict(family=c.family, n=c.n, rtol=chosen, repeat=repeat, matched=True, **srow)
    row.update(bench_netsim(c, chosen, repeat, ref, grid))
    report["rows"].append(row)
    show(row)


def show(r):
    log(f"  -> netsim rtol {r['rtol']:g}: {r['netsim_s']:.2f} s (err {fmt_e(r.get('netsim_err'))}), ngspice "
        f"{fmt_s(r.get('ngspice_s') or r.get('ngspice_est'))} s (err {fmt_e(r.get('ngspice_err'))})")


def extrapolate(measured, n):
    """ngspice seconds at n from a power law through the two largest measured sizes."""
    pts = sorted((k, v) for k, v in measured.items() if k >= 100)
    if len(pts) < 2:
        return None, None
    (n1, t1), (n2, t2) = pts[-2], pts[-1]
    p = math.log(t2 / t1) / math.log(n2 / n1)
    return t2 * (n / n2) ** p, p


# ---------------------------------------------------------------- table
def fmt_s(x):
    if x is None:
        return "—"
    return f"{x:.3g}" if x < 100 else f"{x:.0f}"


def fmt_e(x):
    return "—" if x is None else f"{x:.1e}"


def table(rows):
    head = ["family", "N", "rtol", "netsim s", "ngspice s", "ratio", "netsim err", "ngspice err",
            "ngspice err on grid", "netsim MiB", "ngspice MiB"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    fam_order = {f: i for i, f in enumerate(dict.fromkeys(r["family"] for r in rows))}
    for r in sorted(rows, key=lambda r: (fam_order[r["family"]], r["n"], -r["rtol"])):
        ns = fmt_s(r["netsim_s"]) + (" ~" if (r.get("netsim_spread") or 0) > NOISY else "")
        if r.get("ngspice_s") is not None:
            gs = fmt_s(r["ngspice_s"]) + (" ~" if (r.get("ngspice_spread") or 0) > NOISY else "")
            q = r['ngspice_s'] / r['netsim_s']
            ratio = f"{q:.1f}×" if q >= 0.05 else f"1/{1 / q:.0f}×"    # below 0.05 "0.0×" says nothing: 1/55×
        elif r.get("ngspice_est") is not None:
            gs = f"≈ {fmt_s(r['ngspice_est'])} (est.)"
            ratio = f"≈ {r['ngspice_est'] / r['netsim_s']:.0f}×"
        else:
            gs, ratio = "—", "—"
        lines.append("| " + " | ".join([
            r["family"] + (f" (ref: {r['reference']})" if r.get("reference") else ""), f"{r['n']:,}",
            f"{r['rtol']:g}" + (" =" if r.get("matched") else ""), ns, gs, ratio,
            fmt_e(r.get("netsim_err")), fmt_e(r.get("ngspice_err")), fmt_e(r.get("ngspice_err_grid")),
            f"{r['netsim_mib']:.0f}", "—" if r.get("ngspice_mib") is None else f"{r['ngspice_mib']:.0f}",
        ]) + " |")
    return "\n".join(lines)


# ---------------------------------------------------------------- main
def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="10,100,1000,10000,100000",
                    help="comma-separated section counts N (default %(default)s)")
    ap.add_argument("--families", default="ladder,chain",
                    help="ladder,chain,motors,cubic,diodes (default ladder,chain; motors: ngspice takes\n"
                         " about 3 minutes at N = 1000 and grows faster than N; cubic, diodes: the\n"
                         " nonlinear families, benchmarks/nonlinear.py)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per measurement; medians (default 3)")
    ap.add_argument("--rtol", default="1e-4,1e-3", help="netsim rtol values, one row each (default %(default)s)")
    ap.add_argument("--quick", action="store_true", help="N <= 1000, --repeat 1, no per-step section")
    ap.add_argument("--ngspice-max", type=int, default=10000,
                    help="largest N ngspice is run at; above it its time is extrapolated (default %(default)s)")
    ap.add_argument("--no-ngspice", action="store_true", help="netsim alone")
    ap.add_argument("--ngspice-save-all", action="store_true",
                    help="no `.save` line: ngspice keeps every vector (its default; slower, more memory). "
                         "Default: `.save` of the probes only, like netsim")
    ap.add_argument("--ref-max", type=int, default=10000,
                    help="largest N checked against the reference (default %(default)s; the reference "
                         "costs about as much as ngspice at 10^4 and 10x that at 10^5; cached)")
    ap.add_argument("--nl-ref-max", type=int, default=1000,
                    help="largest N of a nonlinear family checked against scipy's Radau (default "
                         "%(default)s); above it the reference is netsim at rtol 1e-9, marked 'ref netsim'")
    ap.add_argument("--step-cost", default="10000",
                    help="N for the per-step cost vs triangular solves section ('' to skip; default %(default)s)")
    ap.add_argument("--no-match", dest="match", action="store_false",
                    help="skip the equal-accuracy row (the loosest rtol in 1e-3..1e-8 whose error is no "
                         "worse than ngspice's)")
    ap.add_argument("--validate-reference", action="store_true",
                    help="also check the reference against a 100x tighter run and netsim's dense path (N=10,100)")
    args = ap.parse_args(argv)

    sizes = [int(s) for s in args.sizes.split(",") if s.strip()]
    repeat = args.repeat
    step_cost = [int(s) for s in args.step_cost.split(",") if s.strip()]
    if args.quick:
        sizes = [n for n in sizes if n <= 1000] or [10, 1000]
        repeat = 1
        step_cost = []
    families = [f.strip() for f in args.families.split(",") if f.strip()]
    rtols = [float(x) for x in args.rtol.split(",") if x.strip()]
    OUT.mkdir(exist_ok=True)

    global NGSPICE
    NGSPICE_SAVE[0] = not args.ngspice_save_all
    NGSPICE = shutil.which("ngspice") or "/usr/bin/ngspice"
    run_spice = not args.no_ngspice and Path(NGSPICE).exists()
    if not run_spice and not args.no_ngspice:
        log("ngspice not found: netsim alone")

    info = machine_info()
    log(f"machine: {info['cpu']}, {info['cores']} cores; python {info['python']}; {info['ngspice']}")
    report = {"machine": info, "args": vars(args), "rows": [], "step_cost": [], "reference_validation": []}
    if args.validate_reference:
        report["reference_validation"] = reference.validate(log=log)
        if any(f in nonlinear.FAMILIES for f in families):
            report["reference_validation"] += nonlinear.validate(log=log)

    for fam in families:
        spice_times = {}
        for n in sizes:
            fm = family_module(fam)
            c = fm.circuit(fam, n)
            grid = fm.grid(c)
            log(f"{fam} N={n}:")
            srow, raw = {}, None
            if run_spice and n <= args.ngspice_max:
                srow, raw = bench_ngspice(c, repeat)
                spice_times[n] = srow["ngspice_s"]
            elif run_spice:
                est, p = extrapolate(spice_times, n)
                srow = {"ngspice_est": est, "ngspice_est_exponent": p}
            ref = None
            if fm is nonlinear and n > args.nl_ref_max and n <= args.ref_max:
                ref = nonlinear.netsim_reference(c, log=log)      # grid only: ngspice's error on the grid
                srow["reference"] = "netsim rtol 1e-9"
                if raw is not None:
                    srow.update(ngspice_errors_on_grid(raw, ref, grid))
            elif n <= args.ref_max:
                if raw is not None:
                    ref, ref_own = fm.cached(c, raw[0], log=log)
                    srow.update(ngspice_errors(raw, ref, ref_own, grid))
                else:
                    ref = fm.cached(c, log=log)
            done = {}
            for rtol in rtols:
                row = dict(family=fam, n=n, rtol=rtol, repeat=repeat, **srow)
                row.update(bench_netsim(c, rtol, repeat, ref, grid))
                report["rows"].append(row)
                done[rtol] = row
                show(row)
                save(report)
            if args.match and ref is not None and srow.get("ngspice_err") is not None:
                match(c, srow, done, repeat, ref, grid, report)
                save(report)

    if step_cost:
        import solvers

        for fam in (f for f in families if f not in nonlinear.FAMILIES):   # linear schemes only
            for n in step_cost:
                report["step_cost"].append(solvers.step_cost(fam, n, rtols[0], OUT, log=log))
                save(report)

    text = render(report)
    (OUT / "table.md").write_text(text + "\n")
    save(report)
    print(text)
    return 0


def render(report):
    m = report["machine"]
    parts = [f"Machine: {m['cpu']}, {m['cores']} cores (shared); Python {m['python']}, numpy "
             f"{m['numpy']}, scipy {m['scipy']}; {m['ngspice']}; netsim {m.get('netsim', '?')}, "
             f"run started {m.get('started', '?')}; ngspice decks "
             + ("keep every vector (no .save)." if report["args"].get("ngspice_save_all")
                else "keep only the probes (.save), as netsim does."),
             f"Wall-clock medians of {report['rows'][0]['repeat'] if report['rows'] else '?'} whole-process "
             "runs; '~' marks a spread (max-min)/median above 20 %; '=' marks the equal-accuracy row "
             "(loosest rtol of 1e-3 ... 1e-8 with netsim err <= ngspice err); ratio = ngspice s / netsim s; "
             "errors: max |y - y_ref| over the probes / the largest probe peak, netsim's on its "
             "output grid, ngspice's at its own time points ('on grid': its points linearly "
             "interpolated onto the output grid); reference: DOP853 rtol 1e-11 on the hand-derived ODE "
             "(the nonlinear families cubic and diodes: scipy's Radau at rtol 1e-11).", "", table(report["rows"])]
    if report["step_cost"]:
        import solvers

        parts += ["", solvers.render(report["step_cost"])]
    return "\n".join(parts)


def save(report):
    (OUT / "results.json").write_text(json.dumps(report, indent=1, default=float))


def machine_info():
    import platform

    import scipy

    cpu = platform.processor() or platform.machine()
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        v = subprocess.run([shutil.which("ngspice") or "ngspice", "-v"], capture_output=True, text=True,
                           timeout=30).stdout
        ng = next((ln.strip("* ").strip() for ln in v.splitlines() if "ngspice-" in ln), "ngspice ?")
    except (OSError, subprocess.SubprocessError):
        ng = "no ngspice"
    try:   # which netsim was measured (it changes while the benchmark is developed)
        head = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, timeout=30).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "netsim"], capture_output=True,
                               text=True, timeout=30).stdout.strip()
        rev = head + (" + uncommitted changes in netsim/" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        rev = "?"
    return dict(cpu=cpu, cores=os.cpu_count(), python=platform.python_version(), numpy=np.__version__,
                scipy=scipy.__version__, ngspice=ng, netsim=rev, started=time.strftime("%Y-%m-%d %H:%M"))


NGSPICE = "/usr/bin/ngspice"

if __name__ == "__main__":
    sys.exit(main())
