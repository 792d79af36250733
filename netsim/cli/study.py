"""Command line of the studies: `netsim sweep`, `netsim fit`, and `netsim compare NETLIST
MEASURED.csv` (with the options `add_measured_arguments` adds): they parse argv, call the
studies (netsim.studies; the option values are read by netsim.studies.options) and print.

`register(sub)` adds ``sweep`` and ``fit`` to the main parser's subparsers. Only argparse is
imported here: numpy, scipy, dask and matplotlib load inside the commands.
"""
from __future__ import annotations

import json
import math
import os
import sys

from ..errors import InputError
from .common import CLI, overrides


def add_measured_arguments(p, compare: bool = True) -> None:
    """Options for simulation against measured data (`compare NETLIST MEASURED.csv`, `fit`)."""
    p.add_argument("--map", action="append", metavar="PROBE=COLUMN",
                   help="pair a probe with a measured column, e.g. \"a(body)=acc_z\" (repeatable;"
                   " default: columns named like the netlist's probes)")
    p.add_argument("--window", metavar="T0:T1", help="compare only this span of simulation time (s)")
    p.add_argument("--time-column", metavar="NAME", help="the measured time column (default: t/time,"
                   " else a column in a time unit, else the first column)")
    p.add_argument("--unit", action="append", metavar="COLUMN=UNIT",
                   help="unit of a measured column (default: from its 'name [unit]' header, else SI)")
    p.add_argument("--detrend", choices=("none", "constant", "linear"), default="none",
                   help="remove the mean or a linear trend from both signals (default none)")
    p.add_argument("--bandpass", metavar="F1:F2", help="zero-phase band-pass of both signals, Hz"
                   " (0:F2 low-pass, F1: high-pass)")
    p.add_argument("--shift", metavar="S", help="time shift, measured t + S = simulation t"
                   " (default: estimated by cross-correlation)")
    p.add_argument("--max-shift", metavar="S", help="largest |shift| the estimation considers")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a parameter"
                   + (" (with a measured CSV)" if compare else ""))
    if compare:
        p.add_argument("--max-error", type=float, metavar="PCT",
                       help="with a measured CSV: exit 1 when an error %% exceeds PCT")
        p.add_argument("--comfort", action="store_true", help="with a measured CSV: also compare"
                       " Sperling's Wz and ISO 2631-1 a_w of acceleration pairs")


def register(sub) -> None:
    """Add ``netsim sweep`` and ``netsim fit`` to an argparse subparsers object."""
    s = sub.add_parser("sweep", help="parameter study: one simulation per point, on local cores or Dask")
    s.add_argument("netlist", help="the netlist file (YAML) or name")
    s.add_argument("--vary", action="append", required=True, metavar="NAME=SPEC",
                   help="START:STOP:COUNT (COUNT points, ends included) or V1,V2,...; a bare number"
                   " is in the parameter's SI unit (as with --set), or give a unit (repeatable)")
    s.add_argument("--metric", action="append", metavar="\"FUNC PROBE\"",
                   help="rms, min, max, peak, mean, std, p2p, sperling or iso2631 of a probe, e.g."
                   " \"rms a(body)\" (repeatable; default: rms of every probe)")
    s.add_argument("--samples", type=int, metavar="N", help="N sampled points instead of the grid")
    s.add_argument("--method", choices=("lhs", "random"), default="lhs",
                   help="sampling with --samples: Latin hypercube (default) or uniform random")
    s.add_argument("--seed", type=int, default=0, help="seed of the sampling (default 0)")
    s.add_argument("--window", metavar="T0:T1", help="metrics over this span of time only (s)")
    s.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a parameter at every point")
    s.add_argument("--out", default="results", metavar="DIR", help="output directory (default results/)")
    s.add_argument("--jobs", type=int, metavar="N", help="worker processes (default: the cores; 1: serial)")
    g = s.add_mutually_exclusive_group()
    g.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run on this Dask distributed scheduler")
    g.add_argument("--dask", action="store_true", help="run on a Dask LocalCluster started for the sweep")
    s.add_argument("--resume", action="store_true", help="keep the finished rows in DIR, run the rest")
    s.add_argument("--plot", nargs="?", const="", default=None, metavar="PNG",
                   help="line (one parameter) or heat map (two) of the metrics (default DIR/NAME_sweep.png)")
    s.add_argument("--json", action="store_true", help="print one JSON object instead of the summary")
    s.add_argument("--quiet", action="store_true", help="no progress on stderr")
    s.set_defaults(func=cmd_sweep)

    # --plot, --out and --json are declared per command, as in every command module: alike
    # in shape (argparse calls), each with its own help text and default file name
    f = sub.add_parser("fit", help="estimate parameters from measured data by least squares")
    f.add_argument("netlist", help="the netlist file (YAML) or name")
    f.add_argument("measured", metavar="MEASURED.csv", help="the measured data")
    f.add_argument("--free", action="append", required=True, metavar="NAME[=START],...",
                   help="parameters to estimate, starting from the netlist's value or START")
    add_measured_arguments(f, compare=False)
    f.add_argument("--max-evals", type=int, default=60, metavar="N",
                   help="at most N simulations per round (default 60)")
    f.add_argument("--plot", nargs="?", const="", default=None, metavar="PNG",
                   help="overlay of the fitted simulation and the measurement (default DIR/NAME_fit.png)")
    f.add_argument("--out", default="results", metavar="DIR", help="output directory (default results/)")
    f.add_argument("--json", action="store_true",
                   help='print {"parameters": {NAME: {"value", "ci95"}}, "residual_rms", ...}')
    f.set_defaults(func=cmd_fit)


def cmd_sweep(args) -> int:
    """`netsim sweep`: run (or resume) a sweep; print its summary (or JSON); exit 0, 3 if all failed."""
    from ..analogies.compare import resolve_name
    from ..studies import sweep as sw
    from ..studies.options import parse_window
    from .progress import sweep_progress

    plan = sw.build(resolve_name(args.netlist), args.vary, args.metric, args.samples, args.method,
                    args.seed, overrides(args.set), parse_window(args.window))
    if args.jobs is not None and args.jobs < 1:
        raise InputError("--jobs must be at least 1", CLI)
    if not args.quiet:        # what a bare number meant: the parameter's SI unit
        for v in plan.varies:
            print(f"sweep: {v.describe(sampled=bool(args.samples))}", file=sys.stderr)
    try:
        out = sw.run(plan, args.out, args.jobs, args.scheduler, args.dask, args.resume,
                     sweep_progress(len(plan.points), not args.quiet),
                     lambda line: print(line, file=sys.stderr))
    except sw.Interrupted as exc:
        print(f"\nnetsim: interrupted: {exc.kept} of {len(plan.points)} points are in {exc.csv};"
              " the same command with --resume completes the sweep", file=sys.stderr)
        return 128 + exc.signum
    png = None
    if args.plot is not None:
        png = plot_sweep(plan, out, args.plot or os.path.join(args.out, f"{plan.name}_sweep.png"))
    best = _best(plan, out)
    for i in sorted(out.rows):
        r = out.rows[i]
        if r.get("status") == "error":
            vals = ", ".join(f"{v.name} = {x:g}" for v, x in zip(plan.varies, plan.points[i]))
            print(f"netsim: warning: point {i} ({vals}) failed: {r.get('error')}", file=sys.stderr)
    if args.json:
        print(json.dumps({"netlist": plan.name, "points": len(plan.points), "ran": out.ran,
                          "skipped": out.skipped, "failed": out.failed, "seconds": out.seconds,
                          "backend": out.backend, "workers": out.workers, "csv": out.csv,
                          "parquet": out.parquet, "plot": png, "best": best,
                          "warnings": out.warnings}, indent=2))
    else:
        shape = " × ".join(f"{v.name} {len(v.values)}" for v in plan.varies) if not args.samples \
            else f"{args.samples} {args.method} samples of {', '.join(v.name for v in plan.varies)}"
        where = {"local": f"{out.workers} local workers", "serial": "1 process",
                 "dask": "Dask " + (args.scheduler or f"LocalCluster of {out.workers} workers")}[out.backend]
        print(f"{plan.name}: {len(plan.points)} points ({shape}) on {where}: {out.ran} ran,"
              f" {out.skipped} kept from before, {out.failed} failed; {out.seconds:.1f} s")
        print("wrote " + ", ".join(p for p in (out.csv, out.parquet, png) if p))
        units = {v.name: v.unit for v in plan.varies}
        for col, b in best.items():
            at = ", ".join(f"{k} = {x:.6g} {units[k]}".rstrip() for k, x in b["at"].items())
            print(f"lowest {col}: {b['value']:.6g} at {at}")
    return 3 if out.failed == len(plan.points) else 0


def _best(plan, out) -> dict:
    """Per metric column: the lowest value and the point where it is reached."""
    import math


    cols = numbers(out, plan)
    best = {}
    for m in plan.metrics:
        vals = cols[m.column]
        ok = [i for i, x in enumerate(vals) if not math.isnan(x)]
        if ok:
            i = min(ok, key=vals.__getitem__)
            best[m.column] = {"value": vals[i], "point": i,
                              "at": {v.name: x for v, x in zip(plan.varies, plan.points[i])}}
    return best


def plot_sweep(plan, out, path) -> str:
    """A line per metric for one varied parameter; a heat map per metric for two."""
    import numpy as np

    from ..report.plotting import pyplot as _pyplot, save

    if len(plan.varies) > 2:
        raise InputError("--plot draws one or two varied parameters", CLI, "the CSV has every point")
    plt = _pyplot()
    cols = numbers(out, plan)
    n = len(plan.metrics)
    fig, axes = plt.subplots(n, 1, figsize=(7, 0.6 + 3.2 * n), squeeze=False)
    x = np.array(cols[plan.varies[0].column])
    for ax, m in zip(axes[:, 0], plan.metrics):
        z = np.array(cols[m.column])
        if len(plan.varies) == 1:
            o = np.argsort(x)
            ax.plot(x[o], z[o], "o-", ms=3)
            ax.set_ylabel(m.column)
            ax.grid(True, alpha=0.3)
        else:
            y = np.array(cols[plan.varies[1].column])
            xs, ys = np.unique(x), np.unique(y)
            if xs.size * ys.size == x.size and xs.size > 1 and ys.size > 1:    # a full grid
                grid = np.full((ys.size, xs.size), np.nan)
                grid[np.searchsorted(ys, y), np.searchsorted(xs, x)] = z
                im = ax.pcolormesh(_edges(xs), _edges(ys), grid, shading="flat", cmap="viridis")
            else:
                im = ax.scatter(x, y, c=z, cmap="viridis", s=30)
            fig.colorbar(im, ax=ax, label=m.column)
            ax.set_ylabel(plan.varies[1].column)
        ax.set_xlabel(plan.varies[0].column)
    fig.suptitle(f"{plan.name}: sweep of " + " × ".join(v.name for v in plan.varies), fontsize=10)
    fig.tight_layout()
    return save(fig, path)


def _edges(c):
    """Cell edges around sorted centres, for pcolormesh."""
    import numpy as np

    mid = (c[1:] + c[:-1]) / 2
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def cmd_fit(args) -> int:
    """`netsim fit NETLIST MEASURED.csv --free ...`: print the estimates table (or JSON); exit 0."""
    from ..analogies.compare import resolve_name
    from ..studies.fit import fit
    from ..studies.measure import MeasuredComparison, read_measured
    from ..studies.options import parse_bandpass, parse_map, parse_units, parse_window, time_value

    netlist = resolve_name(args.netlist)
    meas = read_measured(args.measured, args.time_column, parse_units(args.unit))
    res = fit(netlist, meas, args.free, parse_map(args.map), overrides(args.set),
              time_value(args.shift, "--shift"), time_value(args.max_shift, "--max-shift"),
              parse_window(args.window), args.detrend, parse_bandpass(args.bandpass), args.max_evals)
    png = None
    if args.plot is not None:
        cmp = MeasuredComparison(res.netlist, f"{res.netlist} fitted: " + ", ".join(
            f"{n} = {v:.4g}" for n, v in zip(res.names, res.values)), meas.file, res.aligned,
            res.shift, res.shift_method, float("nan"), {}, (None, None))
        png = plot_measured(cmp, args.plot or os.path.join(args.out, f"{res.netlist}_fit.png"))
    if args.json:
        d = res.as_dict()
        d["plot"] = png
        print(json.dumps(d, indent=2))
    else:
        print(f"{res.netlist}: least-squares fit of {', '.join(res.names)} to {os.path.basename(meas.file)}")
        print(res.table())
        if png:
            print(f"wrote {png}")
    return 0


def compare_measured(args) -> int:
    """`netsim compare NETLIST MEASURED.csv`: print the Tables IV/V report (or JSON); exit 0/1.

    Reads from `args`: ``a`` (netlist path or name), ``b`` (the CSV), and, each optional,
    ``map`` (list of PROBE=COLUMN), ``window`` (T0:T1), ``time_column``, ``unit`` (list of
    COLUMN=UNIT), ``detrend`` (none|constant|linear), ``bandpass`` (F1:F2), ``shift`` (s),
    ``max_shift`` (s), ``max_error`` (%), ``comfort``, ``set`` (list of NAME=VALUE),
    ``plot`` (None, "" or a PNG path), ``out`` (DIR), ``json``.
    Exit status 0, or 1 when an error % exceeds ``--max-error``.
    """
    from ..analogies.compare import resolve_name
    from ..model.netlist import load
    from ..studies.measure import compare_with_measured, read_measured
    from ..studies.options import parse_bandpass, parse_map, parse_units, parse_window, time_value

    g = lambda k, d=None: getattr(args, k, d)  # noqa: E731  (the caller may wire only some options)
    net = load(resolve_name(args.a), overrides=overrides(g("set")))
    meas = read_measured(args.b, g("time_column"), parse_units(g("unit")))
    shift = time_value(g("shift"), "--shift") if g("shift") not in (None, "") else None
    max_shift = time_value(g("max_shift"), "--max-shift") if g("max_shift") not in (None, "") else None
    cmp = compare_with_measured(net, meas, parse_map(g("map")), shift, max_shift,
                                parse_window(g("window")), g("detrend") or "none",
                                parse_bandpass(g("bandpass")), bool(g("comfort")), g("max_error"))
    png = None
    if g("plot") is not None:
        stem = os.path.splitext(os.path.basename(args.b))[0]
        png = plot_measured(cmp, g("plot") or os.path.join(g("out") or "results", f"{net.name}_vs_{stem}.png"))
    if g("json"):
        d = cmp.as_dict()
        if png:
            d["plot"] = png
        print(json.dumps(d, indent=2))
    else:
        print(cmp.table())
        if png:
            print(f"wrote {png}")
        if not cmp.ok:
            print(f"some error % above --max-error {cmp.max_error:g}")
    return 0 if cmp.ok else 1


def plot_measured(cmp, path) -> str:
    """Overlay of measured (dots) and simulated (line) per pair, the difference beneath."""
    from ..report.plotting import pyplot as _pyplot, save

    plt = _pyplot()
    n = len(cmp.aligned)
    fig, axes = plt.subplots(2 * n, 1, sharex=True, figsize=(8, 0.8 + 2.6 * n), squeeze=False,
                             gridspec_kw={"height_ratios": [3, 1] * n})
    for i, (a, r) in enumerate(zip(cmp.aligned, cmp.rows())):
        top, bot = axes[2 * i, 0], axes[2 * i + 1, 0]
        top.plot(a.t, a.meas, "-", lw=0.8, color="tab:orange", alpha=0.8,
                 label=f"measured {a.column} (RMS {r['rms_measured']:.4g})")
        top.plot(a.t, a.sim, "--", lw=1.2, color="tab:blue",
                 label=f"simulated {a.probe} (RMS {r['rms_simulated']:.4g})")
        top.set_ylabel(f"{a.probe} [{a.unit}]")
        top.set_title(f"error {r['error_pct']:.2f} %, correlation {r['correlation']:.4f}", fontsize=8)
        top.legend(loc="upper right", fontsize=7)
        top.grid(True, alpha=0.3)
        bot.plot(a.t, a.meas - a.sim, "-", lw=0.8, color="tab:red")
        bot.set_ylabel("meas − sim", fontsize=8)
        bot.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel(f"simulation time t [s] (measured t {cmp.shift:+.4g} s)")
    fig.suptitle(f"{cmp.title}\nvs {os.path.basename(cmp.measured)}", fontsize=10)
    fig.tight_layout()
    return save(fig, path)


def numbers(outcome, sweep) -> dict:
    """Column -> list of floats (NaN where a point failed), in point order."""
    cols = {}
    for col in [v.column for v in sweep.varies] + [m.column for m in sweep.metrics]:
        vals = []
        for i in range(len(sweep.points)):
            x = outcome.rows.get(i, {}).get(col, "")
            vals.append(float(x) if x not in ("", None) else math.nan)
        cols[col] = vals
    return cols
