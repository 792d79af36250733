"""Command line of the studies: `netsim sweep`, `netsim fit`, and the options that `netsim compare`
takes with a measured CSV (`add_measured_arguments`); the parsers of their option values.

`register(sub)` adds ``sweep`` and ``fit`` to the main parser's subparsers. Only argparse is
imported here: numpy, scipy, dask and matplotlib load inside the commands.
"""
from __future__ import annotations

import json
import math
import os
import re
import sys
import time

from ..errors import InputError, Pos
from ..tables import table_lines

CLI = Pos("<command line>")
_NUMBER = re.compile(r"^\s*[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?\s*$")
_LEADING = re.compile(r"^\s*[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?\s*(.*?)\s*$")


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


def overrides(pairs) -> dict:
    """`--set NAME=VALUE` items -> {NAME: VALUE} (the command line's own parser)."""
    from .common import overrides as _parse

    return _parse(pairs)


def param_unit(net, name: str) -> str:
    """The SI unit of a parameter, in which a bare number is taken (as `--set` takes it):
    ``N/m`` for ``k: 0.8 kN/m``, ``N*s/m`` for ``c: 2*zeta*sqrt(k*m)``, ``rad/s`` for
    ``speed: 74 rpm``; "" for a plain number."""
    from ..read.units import si_unit

    return si_unit(net.parameters[name])


def value_in(text: str, unit: str, what: str) -> float:
    """A value text in a parameter's SI unit `unit`: a bare number is SI already, a value
    with a unit is converted (``0.8 kN/m`` -> 800 for ``N/m``)."""
    from ..read.expr import evaluate
    from ..read.units import DimensionError, RangeError, to_si

    text = text.strip()
    if _NUMBER.match(text):
        return float(text)
    try:
        q = evaluate(text, {})
    except Exception:
        raise InputError(f"{what}: cannot read {text!r}", CLI, "write a number, or a number"
                         " with a unit such as 45 N*s/m") from None
    try:
        if not unit:
            return float(q.to_base_units().magnitude) if hasattr(q, "units") else float(q)
        return to_si(q, unit)
    except DimensionError as exc:
        raise InputError(f"{what}: {text} does not fit the parameter's unit {exc.expected}", CLI) from None
    except (RangeError, OverflowError) as exc:
        raise InputError(f"{what}: {text}: {exc}", CLI) from None


def split_items(items) -> list:
    """Split repeated/comma-separated CLI items, keeping commas inside parentheses."""
    out = []
    for item in items or []:
        depth, cur = 0, ""
        for ch in item:
            depth += ch == "("
            depth -= ch == ")"
            if ch == "," and depth == 0:
                out.append(cur.strip())
                cur = ""
            else:
                cur += ch
        if cur.strip():
            out.append(cur.strip())
    return out


def parse_map(items) -> list:
    """`["a(body)=acc_z", ...]` -> [("a(body)", "acc_z"), ...]."""
    pairs = []
    for item in split_items(items):
        probe, sep, col = item.partition("=")
        if not sep or not probe.strip() or not col.strip():
            raise InputError(f"--map {item!r}: write PROBE=COLUMN, e.g. --map \"a(body)=acc_z\"", CLI)
        pairs.append((probe.strip(), col.strip()))
    return pairs


def parse_units(items) -> dict:
    """`["acc_z=g_n"]` -> {"acc_z": "g_n"}."""
    out = {}
    for item in split_items(items):
        col, sep, unit = item.partition("=")
        if not sep or not col.strip():
            raise InputError(f"--unit {item!r}: write COLUMN=UNIT, e.g. --unit acc_z=m/s^2", CLI)
        out[col.strip()] = unit.strip()
    return out


def time_value(text, what: str) -> float | None:
    """A time in s from `1.5` or `1500 ms` (None for empty text)."""
    from ..read.expr import evaluate
    from ..read.units import DimensionError, to_si

    text = str(text).strip() if text is not None else ""
    if not text:
        return None
    try:
        return float(text)
    except ValueError:
        pass
    try:
        return to_si(evaluate(text, {}), "s")
    except DimensionError:
        raise InputError(f"{what}: {text!r} is not a time", CLI) from None
    except Exception:
        raise InputError(f"{what}: cannot read {text!r}", CLI, "write e.g. 1.5 or 1500 ms") from None


def parse_window(text) -> tuple:
    """`"T0:T1"` (s, or with time units; either side may be empty) -> (t0 or None, t1 or None)."""
    if not text:
        return (None, None)
    lo, sep, hi = text.partition(":")
    if not sep:
        raise InputError(f"--window {text!r}: write T0:T1, e.g. --window 1:6", CLI)
    a, b = time_value(lo, "--window"), time_value(hi, "--window")
    if a is not None and b is not None and b <= a:
        raise InputError(f"--window {text!r}: T1 must be after T0", CLI)
    return (a, b)


def parse_bandpass(text) -> tuple | None:
    """`"F1:F2"` in Hz (F1 empty or 0: low-pass; F2 empty: high-pass) -> (f1, f2) or None."""
    if not text:
        return None
    lo, sep, hi = text.partition(":")
    try:
        f1 = float(lo) if lo.strip() else 0.0
        f2 = float(hi) if hi.strip() else None
    except ValueError:
        raise InputError(f"--bandpass {text!r}: write F1:F2 in Hz, e.g. 0.2:30", CLI) from None
    if not sep or f1 < 0 or (f2 is not None and f2 <= f1) or (f1 == 0 and f2 is None):
        raise InputError(f"--bandpass {text!r}: write F1:F2 in Hz with 0 <= F1 < F2", CLI)
    return (f1, f2)




def cmd_sweep(args) -> int:
    """`netsim sweep`: run (or resume) a sweep; print its summary (or JSON); exit 0, 3 if all failed."""
    from ..studies import sweep as sw
    from ..analogies.compare import resolve_name

    plan = sw.build(resolve_name(args.netlist), args.vary, args.metric, args.samples, args.method,
                    args.seed, overrides(args.set), parse_window(args.window))
    if args.jobs is not None and args.jobs < 1:
        raise InputError("--jobs must be at least 1", CLI)
    if not args.quiet:        # what a bare number meant: the parameter's SI unit
        for v in plan.varies:
            print(f"sweep: {v.describe(sampled=bool(args.samples))}", file=sys.stderr)
    try:
        out = sw.run(plan, args.out, args.jobs, args.scheduler, args.dask, args.resume, not args.quiet)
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

    from ..report.plotting import _pyplot, save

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
    """`netsim fit`: estimate the free parameters; print the estimates (or JSON)."""
    from ..studies.fit import cli

    return cli(args)


class Progress:
    """Progress of a sweep on stderr: a live line on a terminal, a line per 10 % otherwise."""

    def __init__(self, total: int, done: int, enabled: bool = True, stream=None):
        self.total, self.done, self.failed = total, done, 0
        self.stream = stream or sys.stderr
        self.enabled, self.tty = enabled, self.stream.isatty()
        self.t0, self.start_done, self.last = time.monotonic(), done, -1

    def __call__(self, row: dict):
        """Count one finished point and show the progress."""
        self.done += 1
        self.failed += row.get("status") == "error"
        if not self.enabled:
            return
        el = time.monotonic() - self.t0
        rate = (self.done - self.start_done) / el if el > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else float("nan")
        text = (f"sweep: {self.done}/{self.total} points" + (f", {self.failed} failed" if self.failed else "")
                + f", {el:.0f} s" + (f", ~{eta:.0f} s left" if self.done < self.total else ""))
        if self.tty:
            self.stream.write("\r" + text.ljust(70) + ("\n" if self.done >= self.total else ""))
        elif (10 * self.done) // self.total != self.last:
            self.last = (10 * self.done) // self.total
            self.stream.write(text + "\n")
        self.stream.flush()


def measured_table(cmp) -> str:
    """The report of a `MeasuredComparison`: the paper's Tables IV/V plus correlation."""
    import numpy as np

    t = cmp.aligned[0].t
    p = cmp.processing
    how = (f"estimated by cross-correlation (r = {cmp.shift_r:.4f})"
           if cmp.shift_method == "cross-correlation" else "given")
    bp = "none" if not p["bandpass"] else (f"{p['bandpass'][0]:g}..{p['bandpass'][1]:g} Hz"
                                           if p["bandpass"][1] else f"high-pass {p['bandpass'][0]:g} Hz")
    lines = [f"{cmp.title} (simulated) vs {os.path.basename(cmp.measured)} (measured):"
             f" {t.size} points, t = {t[0]:.6g} .. {t[-1]:.6g} s (simulation time)",
             f"time shift {cmp.shift:+.6g} s, {how}: measured t {cmp.shift:+.6g} s = simulation t"
             + (f"\n  (periodic: {', '.join(f'{s:+.4g}' for s in cmp.alternatives)} s correlate as well;"
                " the longest overlap is taken; --shift or --max-shift decides)" if cmp.alternatives else ""),
             f"processing (both signals): detrend {p['detrend']}, band-pass {bp}; measured at"
             f" {p['measured_rate_hz']:.6g} Hz, interpolated linearly onto the"
             f" {1 / float(np.median(np.diff(t))):.6g} Hz simulation grid, never extrapolated"]
    rows = [("signal", "unit", "RMS measured", "RMS simulated", "error %", "correlation")]
    for r in cmp.rows():
        rows.append((f"{r['probe']} <- {r['column']}", r["unit"], f"{r['rms_measured']:.6g}",
                     f"{r['rms_simulated']:.6g}", f"{r['error_pct']:.2f}", f"{r['correlation']:.4f}"))
        for k, c in r.get("comfort", {}).items():
            rows.append((f"  {k}", c["unit"], f"{c['measured']:.4g}", f"{c['simulated']:.4g}",
                         f"{c['error_pct']:.2f}", ""))
    return "\n".join(lines + [""] + table_lines(rows, left=2))


def plot_measured(cmp, path) -> str:
    """Overlay of measured (dots) and simulated (line) per pair, the difference beneath."""
    from ..report.plotting import _pyplot, save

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
