"""`netsim sweep`: parameter studies, one full simulation per point, on local cores or Dask.

A bare number of `--vary NAME=...` is in the parameter's SI unit, as a bare number of
`--set` is (`k: 0.8 kN/m` makes `k=800:1200:3` mean 800 .. 1200 N/m; an expression
parameter `c: 2*zeta*sqrt(k*m)` is in N*s/m; `speed: 74 rpm` in rad/s); a value may carry its
own unit (`k1=0.3 kN/m,400 N/m`, `speed=60 rpm,74 rpm`), converted to that SI unit, which
heads the results column and is printed when the sweep starts. `START:STOP:COUNT` is COUNT evenly spaced points, both ends
included; a comma list is taken as given; the points are the grid of all combinations, or
with `samples` a Latin hypercube (`lhs`) or uniform random sample within the ranges (a list
is sampled by index). Each point is a full simulation with `--set` semantics.

Results go to `DIR/NAME_sweep.csv`, one row per finished point, written and flushed as each
point finishes, in finishing order; the plan of the sweep is in `DIR/NAME_sweep.json`, so
`--resume` runs only the points without a row. When the sweep completes, the CSV is rewritten
in point order (and `NAME_sweep.parquet` written when pyarrow is importable).

Starting anew writes the CSV's header (atomically) before the plan, so a plan never vouches
for rows of an earlier sweep. `--resume` reads the CSV before changing anything: a file of
other columns is refused as it is; a header cut short holds nothing and the sweep starts
anew; rows to keep need the plan beside them, the same as this sweep's (else exit 2, nothing
changed). A line that is not UTF-8, not a row of this sweep (cells, point number, the plan's
values of that point, numbers, status) or a second row of a point is skipped with a warning
`CSV:LINE: warning: ...`, kept byte for byte in `NAME_sweep.skipped`, and its point run
again; a last line cut short by a kill is dropped with a note. Pool workers die with the
sweep's process, even when it is killed with SIGKILL (`die_with_parent`).
"""
from __future__ import annotations

import hashlib
import json
import os
import time
from dataclasses import dataclass, field

from ..errors import InputError
from .options import CLI
from .sweep_file import TAIL, Results, one_line, write_parquet, read_plan, write_rows
from .sweep_pool import cores, local, on_dask, run_point

FUNCS = ("rms", "min", "max", "peak", "mean", "std", "p2p", "sperling", "iso2631")
COMFORT = ("sperling", "iso2631")


@dataclass
class Vary:
    """One varied parameter: its SI unit and its values or range (in that unit)."""

    name: str
    unit: str
    values: list                 # grid values, in `unit`
    lo: float
    hi: float
    discrete: bool               # a comma list (sampled by index)
    text: str = ""

    @property
    def column(self) -> str:
        """The results column: `NAME [unit]`."""
        return f"{self.name} [{self.unit}]" if self.unit else self.name

    def override(self, v: float) -> str:
        """The `--set` text of a value: the bare number, which `--set` takes in the
        parameter's SI unit (`unit`), so a point is exactly `--set NAME=v`."""
        return repr(float(v))

    def describe(self, sampled: bool = False) -> str:
        """What the values mean, as the sweep says when it starts: `k in N/m: 800 … 1200
        (3 values)`, `zeta (no unit): 0.1, 0.2`."""
        head = f"{self.name} in {self.unit}" if self.unit else f"{self.name} (no unit)"
        if self.discrete:
            shown = ", ".join(f"{x:g}" for x in self.values)
        else:
            ends = (self.values[0], self.values[-1]) if self.values else (self.lo, self.hi)
            shown = f"{ends[0]:g} … {ends[1]:g}"
            shown += " (sampled)" if sampled else f" ({len(self.values)} values)"
        return f"{head}: {shown}"


@dataclass
class Metric:
    """`FUNCTION PROBE`, e.g. `rms a(body)`."""

    func: str
    probe: str
    unit: str

    @property
    def column(self) -> str:
        """The results column: `FUNC PROBE [unit]` (Sperling's Wz has none)."""
        u = "" if self.func == "sperling" else self.unit
        return f"{self.func} {self.probe}" + (f" [{u}]" if u else "")


def parse_vary(net, text: str, need_count: bool = True) -> Vary:
    """`NAME=START:STOP:COUNT` or `NAME=V1,V2,...` -> Vary (values in the parameter's SI unit)."""
    from .options import param_unit, value_in
    from ..read.spelling import suggest

    name, sep, spec = text.partition("=")
    name = name.strip()
    if not sep or not name or not spec.strip():
        raise InputError(f"--vary {text!r}: write NAME=START:STOP:COUNT or NAME=V1,V2,...", CLI)
    if name not in net.parameters:
        raise InputError(f"--vary {name}: the netlist has no parameter '{name}'", CLI,
                         suggest(name, list(net.parameters)) or "parameters: " + ", ".join(net.parameters))
    unit, what = param_unit(net, name), f"--vary {name}"
    if ":" in spec:
        parts = spec.split(":")
        if len(parts) not in (2, 3) or (need_count and len(parts) != 3):
            raise InputError(f"{what}: write START:STOP:COUNT (COUNT points, both ends included)", CLI)
        lo, hi = value_in(parts[0], unit, what), value_in(parts[1], unit, what)
        count = 2
        if len(parts) == 3:
            try:
                count = int(parts[2])
            except ValueError:
                raise InputError(f"{what}: COUNT must be a whole number, got {parts[2]!r}", CLI) from None
            if count < 1 or (count == 1 and lo != hi):
                raise InputError(f"{what}: COUNT must be at least 2 (or START = STOP)", CLI)
        vals = [lo + (hi - lo) * i / (count - 1) for i in range(count)] if count > 1 else [lo]
        if count > 1:
            vals[-1] = hi
        return Vary(name, unit, vals, min(lo, hi), max(lo, hi), False, text)
    vals = [value_in(v, unit, what) for v in spec.split(",") if v.strip()]
    if not vals:
        raise InputError(f"{what}: no values", CLI)
    return Vary(name, unit, vals, min(vals), max(vals), True, text)


def parse_metric(net, text: str) -> Metric:
    """`FUNCTION PROBE` -> Metric, checked against the network."""
    from ..model.analyses import resolve_probe
    from ..read.spelling import suggest

    func, _, probe = text.strip().partition(" ")
    func = func.lower()
    if func not in FUNCS or not probe.strip():
        raise InputError(f"--metric {text!r}: write FUNCTION PROBE, e.g. \"rms a(body)\"", CLI,
                         (suggest(func, FUNCS) if func not in FUNCS else None) or "functions: " + ", ".join(FUNCS))
    p = resolve_probe(net, probe.strip(), CLI)
    if func in COMFORT and p.unit != "m/s^2":
        raise InputError(f"--metric {text!r}: {func} needs a vertical acceleration probe a(NODE) in m/s^2", CLI)
    return Metric(func, p.text, p.unit)


def plan_points(varies: list, samples: int | None = None, method: str = "grid", seed: int = 0) -> list:
    """The points (tuples of values, one per Vary): the grid, or `samples` LHS/random points."""
    import itertools

    import numpy as np

    if not samples:
        return [tuple(p) for p in itertools.product(*(v.values for v in varies))]
    d = len(varies)
    if method == "lhs":
        from scipy.stats import qmc

        u = qmc.LatinHypercube(d=d, seed=seed).random(samples)
    else:
        u = np.random.default_rng(seed).random((samples, d))
    pts = []
    for row in u:
        pts.append(tuple(float(v.values[min(int(x * len(v.values)), len(v.values) - 1)] if v.discrete
                               else v.lo + x * (v.hi - v.lo)) for v, x in zip(varies, row)))
    return pts


@dataclass
class Sweep:
    """A planned sweep: the netlist, what varies, what is measured, the points."""

    file: str
    text: str
    name: str
    varies: list
    metrics: list
    points: list
    fixed: dict = field(default_factory=dict)      # --set overrides of every point
    window: tuple = (None, None)

    @property
    def header(self) -> list:
        """The results CSV's columns."""
        return ["point"] + [v.column for v in self.varies] + [m.column for m in self.metrics] + TAIL

    def plan(self) -> dict:
        """The manifest written beside the results, compared on --resume."""
        return {"netlist": os.path.abspath(self.file), "sha256": hashlib.sha256(self.text.encode()).hexdigest(),
                "vary": [[v.name, v.unit] for v in self.varies], "metrics": [m.column for m in self.metrics],
                "set": self.fixed, "window": list(self.window), "points": [list(p) for p in self.points]}

    def task(self, i: int) -> dict:
        """What a worker needs to run point i (plain data: picklable, sent to Dask workers)."""
        ov = dict(self.fixed)
        ov.update({v.name: v.override(x) for v, x in zip(self.varies, self.points[i])})
        return {"point": i, "file": os.path.abspath(self.file), "text": self.text, "overrides": ov,
                "metrics": [(m.func, m.probe, m.column) for m in self.metrics], "window": self.window}


def build(netlist: str, vary: list, metrics: list | None = None, samples: int | None = None,
          method: str = "grid", seed: int = 0, fixed: dict | None = None, window=(None, None)) -> Sweep:
    """Plan a sweep of a netlist (see the module text for the value syntax)."""
    from ..model.netlist import load

    with open(netlist, encoding="utf-8") as fh:
        text = fh.read()
    net = load(netlist, overrides=fixed or None)
    if not vary:
        raise InputError("nothing to sweep", CLI, "give --vary NAME=START:STOP:COUNT")
    varies = [parse_vary(net, v, need_count=not samples) for v in vary]
    names = [v.name for v in varies]
    for n in names:
        if names.count(n) > 1 or n in (fixed or {}):
            raise InputError(f"--vary {n}: given twice (or also with --set)", CLI)
    if "transient" not in net.analyses:
        raise InputError("the netlist has no transient analysis to sweep", net.where())
    ms = [parse_metric(net, m) for m in metrics] if metrics else \
        [Metric("rms", p.text, p.unit) for p in net.probes]
    if samples is not None and samples < 1:
        raise InputError("--samples must be at least 1", CLI)
    pts = plan_points(varies, samples, method, seed)
    return Sweep(netlist, text, net.name, varies, ms, pts, dict(fixed or {}), tuple(window))


class Interrupted(KeyboardInterrupt):
    """The sweep was stopped by SIGINT or SIGTERM; what finished is in the results file."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


@dataclass
class Outcome:
    """What a sweep run did."""

    csv: str
    parquet: str | None
    rows: dict                      # point -> row (str values as in the CSV)
    ran: int
    skipped: int
    failed: int
    seconds: float
    backend: str
    workers: int
    warnings: list = field(default_factory=list)   # about the results file, on --resume


def run(sweep: Sweep, out_dir: str = "results", jobs: int | None = None, scheduler: str | None = None,
        dask: bool = False, resume: bool = False, progress=None, note=None) -> Outcome:
    """Run a planned sweep; returns the Outcome. Raises `Interrupted` on SIGINT/SIGTERM.

    Parameters
    ----------
    sweep : Sweep
        From `build`.
    out_dir : str
        Where `NAME_sweep.csv` and `NAME_sweep.json` go.
    jobs : int, optional
        Local worker processes (default: the usable cores; 1 runs in this process), or the
        number of workers of a `--dask` LocalCluster.
    scheduler : str, optional
        A Dask scheduler address (tcp://HOST:PORT): run there.
    dask : bool
        Start a Dask LocalCluster and run there.
    resume : bool
        Keep the rows already in the results file and run only the missing points.
    progress : callable, optional
        Called as ``progress(done, failed)`` after each point finishes: the points finished
        so far (those kept from before included) and how many of this run's failed.
    note : callable, optional
        Called with each warning or note about the results file (``FILE:LINE: warning: ...``)
        as soon as it is known, before any point runs; they are also in `Outcome.warnings`.
    """
    import signal
    import threading

    from ..model.results import atomic_write, check_writable

    jobs = jobs or cores()
    base = os.path.join(out_dir, f"{sweep.name}_sweep")
    res = Results(base + ".csv", sweep.header, sweep.points)
    plan, plan_path = sweep.plan(), base + ".json"
    said = []
    done = {}
    keep = False
    if resume:
        sc = res.scan()                  # nothing is changed before the plan is checked
        if sc.state == "other":
            raise res.other(sc)
        keep = sc.keeps
        if keep:
            old = read_plan(plan_path)
            if old is None:
                n = len(sc.rows) + len(sc.bad)
                raise InputError(f"--resume: the plan of the sweep, {plan_path}, is missing, so the"
                                 f" {n} row{'s' if n != 1 else ''} in {res.path} cannot be checked"
                                 " against this sweep (netlist, parameters, metrics, points);"
                                 " nothing was changed", CLI,
                                 f"restore {os.path.basename(plan_path)} from where the rows were"
                                 f" made; or, to start anew, move {os.path.basename(res.path)} away or"
                                 " drop --resume, which replaces it")
            diff = [k for k in plan if old.get(k) != plan[k]]
            if diff:
                raise InputError(f"--resume: the sweep in {out_dir} was planned differently ({', '.join(diff)})",
                                 CLI, "run the same command as before, or drop --resume to start anew")
            said = res.repair(sc)
            done = sc.rows
        elif sc.state == "torn header":
            said.append(f"{res.path}:1: note: the header is cut short (the sweep was stopped while"
                        " writing it) and holds no rows: the sweep starts anew")
        elif sc.torn is not None:
            said.append(f"{res.path}:{sc.torn.number}: note: the only row is cut short (the sweep was"
                        " stopped while writing it) and is dropped: the sweep starts anew")
    for line in said if note else ():
        note(line)
    if keep:
        res.open(fresh=False)
    else:
        # the results first, then the plan: a plan never vouches for rows of another sweep
        check_writable(plan_path, what="the sweep plan")
        res.start()
        atomic_write(plan_path, lambda fh: json.dump(plan, fh), what="the sweep plan")
    todo = [i for i in range(len(sweep.points)) if i not in done]
    rows = dict(done)
    failed = before = sum(r.get("status") == "error" for r in done.values())

    def on_row(row):
        """Record one finished point: its row on disk, the count, the progress."""
        nonlocal failed
        row.update({v.column: x for v, x in zip(sweep.varies, sweep.points[row["point"]])})
        row["error"] = one_line(row.get("error"))
        res.write(row)
        rows[row["point"]] = row
        failed += row["status"] == "error"
        if progress:
            progress(len(rows), failed - before)

    def on_signal(signum, frame):
        """Turn SIGINT/SIGTERM into `Interrupted` in the main thread."""
        raise Interrupted(signum)

    main = threading.current_thread() is threading.main_thread()    # handlers only work there
    old_term = signal.signal(signal.SIGTERM, on_signal) if main else None
    old_int = signal.signal(signal.SIGINT, on_signal) if main else None
    t0 = time.perf_counter()
    backend = "dask" if (scheduler or dask) else ("local" if jobs > 1 and len(todo) > 1 else "serial")
    try:
        tasks = [sweep.task(i) for i in todo]
        if backend == "dask":
            on_dask(tasks, jobs, scheduler, on_row)
        elif backend == "local":
            local(tasks, min(jobs, len(tasks)), on_row)
        else:
            for t in tasks:
                on_row(run_point(t))
    except Interrupted as exc:
        exc.kept, exc.csv = len(rows), res.path
        raise
    finally:
        res.close()
        if old_term is not None:
            signal.signal(signal.SIGTERM, old_term)
            signal.signal(signal.SIGINT, old_int)
    seconds = time.perf_counter() - t0
    ordered = [rows[i] for i in sorted(rows)]
    atomic_write(res.path, lambda fh: write_rows(fh, sweep.header, ordered))
    return Outcome(res.path, write_parquet(res.path, base + ".parquet"), rows, len(todo), len(done),
                   failed, seconds, backend, jobs if backend != "serial" else 1, said)
