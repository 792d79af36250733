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

import csv
import hashlib
import json
import os
import re
import sys
import time
from dataclasses import dataclass, field

from ..errors import InputError, Pos, SimulationError

CLI = Pos("<command line>")
FUNCS = ("rms", "min", "max", "peak", "mean", "std", "p2p", "sperling", "iso2631")
COMFORT = ("sperling", "iso2631")
TAIL = ["status", "error", "seconds", "finished", "worker"]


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
    import netsim

    with open(netlist, encoding="utf-8") as fh:
        text = fh.read()
    net = netsim.load(netlist, overrides=fixed or None)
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


def run_point(task: dict) -> dict:
    """Simulate one point and compute its metrics; never raises: errors go into the row."""
    import socket

    import numpy as np

    import netsim
    from .comfort import metric_value
    from ..errors import NetsimError

    t0 = time.perf_counter()
    row = {"point": task["point"], "status": "ok", "error": ""}
    try:
        net = netsim.loads(task["text"], file=task["file"], overrides=task["overrides"],
                           probes=list(dict.fromkeys(p for _, p, _ in task["metrics"])))
        res = netsim.simulate(net)
        w0, w1 = task["window"]
        sel = (res.t >= (-np.inf if w0 is None else w0) - 1e-12) & (res.t <= (np.inf if w1 is None else w1) + 1e-12)
        if sel.sum() < 2:
            raise InputError("the --window holds fewer than 2 output samples", CLI)
        for func, probe, col in task["metrics"]:
            row[col] = metric_value(func, res.t[sel], res[probe][sel])
    except NetsimError as exc:
        row.update(status="error", error=" ".join(exc.lines()))
    except Exception as exc:  # a failed point is recorded, never fatal
        row.update(status="error", error=f"{type(exc).__name__}: {exc}")
    row.update(seconds=time.perf_counter() - t0, finished=time.time(),
               worker=f"{socket.gethostname()}:{os.getpid()}")
    return row


@dataclass
class Line:
    """A line of the results file that resume does not keep: its number (1-based), its
    bytes as they are in the file, why, and the point it seems to be of (None: unknown)."""

    number: int
    raw: bytes
    reason: str
    point: int | None = None


@dataclass
class Scan:
    """What `Results.scan` found in a results file, without changing it."""

    state: str                    # "missing", "empty", "torn header", "header" or "other"
    rows: dict = field(default_factory=dict)      # point -> row (str cells), the rows kept
    good: list = field(default_factory=list)      # bytes of each kept record, in file order
    bad: list = field(default_factory=list)       # Line: malformed or undecodable, skipped
    torn: Line | None = None      # the last line, cut short by a kill while it was written
    reason: str = ""              # with "other": why the first line is not the header
    where: dict = field(default_factory=dict)     # point -> the line number of its row

    @property
    def keeps(self) -> bool:
        """Whether the file holds anything that may be a result (a row, even a bad one)."""
        return bool(self.rows or self.bad)


_POINT = re.compile(r"[0-9]{1,15}")
_LEAD = re.compile(rb"([0-9]{1,15}),")


def _decode_torn(data: bytes) -> str | None:
    """Text of bytes that may end inside a UTF-8 character (cut there); None if undecodable."""
    import codecs

    try:
        return codecs.getincrementaldecoder("utf-8")().decode(data, final=False)
    except UnicodeDecodeError:
        return None


def _not_utf8(raw: bytes) -> str | None:
    """Why a line is not UTF-8 text (the byte and its column), or None if it is."""
    try:
        raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        return f"not UTF-8 text (byte 0x{raw[exc.start]:02x} at column {exc.start + 1})"
    return None


def _one_line(text) -> str:
    """An error message as one line of the results file (a row is always one line)."""
    return re.sub(r"\s*[\r\n]+\s*", " ", str(text or "")).strip()


class Results:
    """The results CSV, appended one flushed row per finished point (resumable).

    `points` (the plan's points) lets `scan` check each row against the plan: its point
    number in range, its parameter values those of that point."""

    def __init__(self, path: str, header: list, points: list | None = None):
        self.path, self.header, self.points = path, header, points

    # ---- reading
    def scan(self) -> Scan:
        """Read the file and sort its lines into rows kept, lines skipped (with the reason)
        and a torn last line; nothing is changed. The first line must be the header, or a
        start of it (a sweep killed while writing it: "torn header")."""
        import stat

        try:
            if not stat.S_ISREG(os.stat(self.path).st_mode):
                raise InputError(f"the results file {self.path} is not a regular file", None,
                                 "choose another --out")
            with open(self.path, "rb") as fh:
                data = fh.read()
        except FileNotFoundError:
            return Scan("missing")
        except OSError as exc:
            raise InputError(f"cannot read the results file {self.path}: {exc.strerror or exc}", None,
                             "drop --resume to start anew, or choose another --out") from None
        if not data:
            return Scan("empty")
        head = _header_line(self.header)
        nl = data.find(b"\n")
        if nl < 0:                                  # one line, cut short: a torn header?
            text = _decode_torn(data)
            if text is not None and head.startswith(text.lstrip("\ufeff")):
                return Scan("torn header")
            return Scan("other", reason="its first line is not the header of a sweep's results")
        first = data[:nl + 1]
        why = _not_utf8(first)
        if why:
            return Scan("other", reason=f"its first line is {why}")
        cells = _cells_of(first.decode("utf-8").lstrip("\ufeff"))
        if cells != self.header:
            return Scan("other", reason="other columns")
        parts = data[nl + 1:].split(b"\n")
        lines = [x + b"\n" for x in parts[:-1]]
        sc = Scan("header")
        i = 0
        while i < len(lines):
            number = i + 2
            raw = lines[i]
            if not raw.strip():                     # an empty line holds no result
                i += 1
                continue
            lead = _LEAD.match(raw)
            guess = int(lead.group(1)) if lead else None
            why = _not_utf8(raw)
            span = 1
            if why is None:
                cells, span = _record(lines, i)
                why = "not a row of CSV cells" if cells is None else self._check(cells, sc.where)
                err = len(self.header) - len(TAIL) + 1
                if why is None and span > 1 and any("\n" in c or "\r" in c for j, c in enumerate(cells) if j != err):
                    why = "a quoted cell other than the error runs over several lines"
            if why is None:
                p = int(cells[0])
                sc.rows[p] = dict(zip(self.header, cells))
                sc.good.append(b"".join(lines[i:i + span]))
                sc.where[p] = number
                i += span
            else:
                sc.bad.append(Line(number, raw, why, guess if self._in_plan(guess) else None))
                i += 1
        tail = parts[-1]
        if tail:
            number = len(lines) + 2
            text = _decode_torn(tail)
            cells = _cells_of(text, strict=False) if text is not None else None
            if cells is not None and len(cells) <= len(self.header) and re.fullmatch(r"[0-9]*", cells[0]):
                p = int(cells[0]) if len(cells) > 1 and cells[0] else None
                sc.torn = Line(number, tail, "cut short", p if self._in_plan(p) else None)
            else:
                why = _not_utf8(tail) or "not a row of CSV cells"
                lead = _LEAD.match(tail)
                guess = int(lead.group(1)) if lead else None
                sc.bad.append(Line(number, tail, why + ", and not ended by a new line",
                                   guess if self._in_plan(guess) else None))
        return sc

    def _in_plan(self, p) -> bool:
        return p is not None and (self.points is None or p < len(self.points))

    def _check(self, cells: list, seen: dict) -> str | None:
        """Why a record is not a row of this sweep, or None if it is."""
        h = self.header
        if len(cells) != len(h):
            return f"{len(cells)} cells where the header has {len(h)}"
        if not _POINT.fullmatch(cells[0]):
            return f"the point {cells[0]!r} is not a point number"
        p = int(cells[0])
        if self.points is not None and p >= len(self.points):
            return f"point {p} is not in this sweep of {len(self.points)} points (0 to {len(self.points) - 1})"
        t = len(h) - len(TAIL)                      # status, error, seconds, finished, worker
        for j in [*range(1, t), t + 2, t + 3]:      # the numbers: parameters, metrics, times
            if cells[j] != "":
                try:
                    float(cells[j])
                except ValueError:
                    return f"its {h[j]} is {cells[j]!r}, not a number"
        if self.points is not None:
            for j, x in enumerate(self.points[p]):
                c = cells[1 + j]
                if c == "" or float(c) != float(x):
                    return f"its {h[1 + j]} is {c!r}, where point {p} of the plan has {float(x)!r}"
        if cells[t] not in ("ok", "error"):
            return f"its status is {cells[t]!r}, not ok or error"
        if p in seen:
            return f"a second row of point {p} (the first is on line {seen[p]}, and is kept)"
        return None

    def finished(self) -> dict:
        """Rows already in the file, by point; a torn last line is dropped from the file and
        malformed lines are moved to `skipped_path` (see `repair`)."""
        sc = self.scan()
        if sc.state == "other":
            raise self.other(sc)
        self.repair(sc)
        return sc.rows

    def other(self, sc: Scan) -> InputError:
        """The error for a file that is not this sweep's results (it is left as it is)."""
        return InputError(f"{self.path} holds the results of another sweep ({sc.reason})", CLI,
                          "drop --resume to start anew (this replaces the file), or choose another --out")

    # ---- repairing
    @property
    def skipped_path(self) -> str:
        """Where the lines that resume skips are kept, byte for byte: NAME_sweep.skipped."""
        root, ext = os.path.splitext(self.path)
        return root + ".skipped"

    def repair(self, sc: Scan) -> list:
        """Make the file hold the header and the rows kept, ending with a new line: the
        lines skipped are first added to `skipped_path` (never lost), the torn last line is
        dropped. Returns the warnings and notes to show (`FILE:LINE: warning: ...`)."""
        from ..model.results import atomic_write

        said = []
        if sc.bad:
            old = b""
            try:
                with open(self.skipped_path, "rb") as fh:
                    old = fh.read()
            except FileNotFoundError:
                pass
            except OSError as exc:
                raise InputError(f"cannot read {self.skipped_path}: {exc.strerror or exc}", None) from None
            have = set(old.split(b"\n"))
            add = [ln.raw.rstrip(b"\n") for ln in sc.bad if ln.raw.rstrip(b"\n") not in have]
            if add:
                blob = old + (b"" if not old or old.endswith(b"\n") else b"\n") + b"\n".join(add) + b"\n"
                atomic_write(self.skipped_path, lambda fh: fh.write(blob), mode="wb",
                             what="the skipped lines of the results")
            for ln in sc.bad[:MAX_SAID]:
                if ln.point is not None and ln.point in sc.rows:
                    then = f"point {ln.point} keeps its row of line {sc.where[ln.point]}"
                elif ln.point is not None:
                    then = f"point {ln.point} runs again"
                else:
                    then = "the points without a row run again"
                said.append(f"{self.path}:{ln.number}: warning: {ln.reason}: the line is skipped"
                            f" (kept in {self.skipped_path}); {then}")
            if len(sc.bad) > MAX_SAID:
                said.append(f"{self.path}: warning: {len(sc.bad) - MAX_SAID} more lines skipped"
                            f" (all kept in {self.skipped_path}); the points without a row run again")
        if sc.torn is not None:
            p = sc.torn.point
            said.append(f"{self.path}:{sc.torn.number}: note: the last line is cut short (the sweep was"
                        " stopped while writing it) and is dropped; "
                        + (f"point {p} runs again" if p is not None and p not in sc.rows
                           else "the points without a row run again"))
        if sc.bad or sc.torn is not None:
            body = _header_line(self.header).encode("utf-8") + b"".join(sc.good)
            atomic_write(self.path, lambda fh: fh.write(body), mode="wb", what="results")
        return said

    # ---- writing
    def start(self):
        """Begin the file anew: the header alone, written atomically; then open to append."""
        from ..model.results import atomic_write

        atomic_write(self.path, lambda fh: fh.write(_header_line(self.header)), what="results")
        self.open(fresh=False)

    def open(self, fresh: bool):
        """Open for appending (a fresh file gets the header)."""
        try:
            os.makedirs(os.path.dirname(os.path.abspath(self.path)), exist_ok=True)
            self.fh = open(self.path, "w" if fresh else "a", newline="", encoding="utf-8")
        except OSError as exc:
            raise InputError(f"cannot write results to '{self.path}': {exc.strerror or exc}", None) from None
        self.w = csv.writer(self.fh, lineterminator="\n")
        if fresh:
            self.w.writerow(self.header)
            self._sync()

    def write(self, row: dict):
        """Append one row and push it to the disk."""
        try:
            self.w.writerow(_cells(row, self.header))
            self._sync()
        except OSError as exc:       # a full disk: the rows before are kept, a torn one is dropped
            raise InputError(f"cannot write results to '{self.path}': {exc.strerror or exc}", None,
                             "the rows written are kept; --resume runs the rest") from None

    def _sync(self):
        """Flush the row to the file and the file to the disk."""
        self.fh.flush()
        os.fsync(self.fh.fileno())

    def close(self):
        """Close the file (kept rows stay)."""
        if getattr(self, "fh", None):
            self.fh.close()
            self.fh = None


MAX_SAID = 20      # skipped lines named one by one; the rest are counted


def _cells_of(text: str, strict: bool = True) -> list | None:
    """The cells of one line of CSV ([""] for an empty one); None if it is not CSV.
    Not `strict`: the start of a line, which may end inside a quoted cell."""
    try:
        return next(csv.reader([text], strict=strict), None) or [""]
    except csv.Error:
        return None


def _header_line(header: list) -> str:
    """The header as the CSV writer writes it, with its new line."""
    import io

    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(header)
    return buf.getvalue()


def _record(lines: list, i: int):
    """The CSV record starting at lines[i] -> (cells, lines it spans); (None, 1) if none."""
    def feed():
        for raw in lines[i:]:
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError:
                return
            yield text

    reader = csv.reader(feed(), strict=True)
    try:
        cells = next(reader)
    except (csv.Error, StopIteration):
        return None, 1
    return cells, max(reader.line_num, 1)


class Interrupted(KeyboardInterrupt):
    """The sweep was stopped by SIGINT or SIGTERM; what finished is in the results file."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


#: one BLAS thread per worker: the networks are small, and threads per worker oversubscribe the
#: cores (on 2 cores the rail model runs ~4x slower with OpenBLAS's default threads)
WORKER_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def _worker_init(parent: int | None = None):
    """Set up a pool worker: interrupts are the parent's business; it dies with the parent
    (`parent`, its pid); the engine loaded."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)   # the parent decides what an interrupt does
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if parent is not None:
        die_with_parent(parent)
    import netsim.engine.transient  # noqa: F401  (loads the engine before the first point)


#: how often a worker looks whether its parent is still there (s), where the kernel cannot tell it
WATCH_SECONDS = 0.5


def die_with_parent(parent: int) -> None:
    """End this process when process `parent` ends, even by SIGKILL (which no handler sees).

    On Linux the kernel kills it (`prctl(PR_SET_PDEATHSIG, SIGKILL)`); everywhere a daemon
    thread also watches the parent pid change (an orphan is adopted by init or a subreaper)
    and ends the process. A parent already gone when this runs ends it at once."""
    import threading

    if sys.platform.startswith("linux"):
        try:
            import ctypes
            import signal

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)      # 1 = PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:           # the parent died before the kernel was told
        os._exit(1)

    def watch():
        while True:
            time.sleep(WATCH_SECONDS)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, name="netsim-watch-parent", daemon=True).start()


def _local(tasks, jobs, on_row):
    """Run tasks on a local process pool; on_row(row) for each as it finishes."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool

    # spawned workers start their BLAS with the environment below (a forked one inherits the
    # parent's threads); the parent's environment is restored once they run
    saved = {k: os.environ.get(k) for k in WORKER_ENV}
    os.environ.update(WORKER_ENV)
    ex = ProcessPoolExecutor(max_workers=jobs, initializer=_worker_init, initargs=(os.getpid(),),
                             mp_context=multiprocessing.get_context("spawn"))
    try:
        try:
            futs = [ex.submit(run_point, t) for t in tasks]
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
        for f in as_completed(futs):
            try:
                on_row(f.result())
            except BrokenProcessPool:
                raise SimulationError("a worker process died; the finished points are kept,"
                                      " --resume runs the rest") from None
        ex.shutdown(wait=True)
    finally:
        procs = list((getattr(ex, "_processes", None) or {}).values())   # shutdown() forgets them
        ex.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            if p.is_alive():
                p.terminate()      # a point in progress is lost, never half-written: --resume reruns it
        for p in procs:
            p.join(timeout=5)


def _dask(tasks, jobs, scheduler, on_row):
    """Run tasks on a Dask distributed cluster (`scheduler` address, or a LocalCluster)."""
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise InputError("--scheduler/--dask need Dask: pip install \"dask[distributed]\"", CLI) from None
    cluster = None
    if scheduler:
        client = Client(scheduler, timeout="30s")
    else:
        cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=40)
        client = Client(cluster)
    try:
        futs = client.map(run_point, tasks, pure=False)
        index = {f.key: t["point"] for f, t in zip(futs, tasks)}
        for f in as_completed(futs):
            try:
                row = f.result()
            except Exception as exc:     # the worker itself failed
                row = {"point": index[f.key], "status": "error", "error": f"{type(exc).__name__}: {exc}",
                       "finished": time.time(), "worker": "dask"}
            on_row(row)
    finally:
        try:
            client.cancel(futs)
        except Exception:
            pass
        client.close()
        if cluster is not None:
            cluster.close()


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
            old = _read_plan(plan_path)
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
        row["error"] = _one_line(row.get("error"))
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
            _dask(tasks, jobs, scheduler, on_row)
        elif backend == "local":
            _local(tasks, min(jobs, len(tasks)), on_row)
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
    atomic_write(res.path, lambda fh: _write_rows(fh, sweep.header, ordered))
    return Outcome(res.path, _parquet(res.path, base + ".parquet"), rows, len(todo), len(done),
                   failed, seconds, backend, jobs if backend != "serial" else 1, said)


def _read_plan(path: str) -> dict | None:
    """The plan written beside the results (None when there is none); one that cannot be
    read as a plan is an InputError naming it."""
    hint = ("restore it from where the results were made; or, to start anew, move it and the"
            " results away or drop --resume, which replaces them")
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise InputError(f"cannot read the sweep plan {path}: {exc.strerror or exc}", None, hint) from None
    try:
        old = json.loads(data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise InputError(f"{path} is not a sweep plan: byte 0x{data[exc.start]:02x} at offset {exc.start}"
                         " is not UTF-8 text", Pos(path), hint) from None
    except json.JSONDecodeError as exc:
        raise InputError(f"{path} is not a sweep plan: {exc.msg}", Pos(path, exc.lineno, exc.colno),
                         hint) from None
    if not isinstance(old, dict) or not isinstance(old.get("points"), list):
        raise InputError(f"{path} is not a sweep plan (no list of points)", Pos(path), hint)
    return old


def cores() -> int:
    """The cores this process may use."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def _cells(row: dict, header: list) -> list:
    """A row's CSV cells: floats in full precision (repr), missing values empty."""
    return ["" if row.get(k) is None else (repr(row[k]) if isinstance(row[k], float) else row[k]) for k in header]


def _write_rows(fh, header, rows):
    """Write the header and the rows as CSV."""
    w = csv.writer(fh, lineterminator="\n")
    w.writerow(header)
    w.writerows(_cells(r, header) for r in rows)


def _parquet(csv_path: str, path: str) -> str | None:
    """Write the Parquet copy of the results when pyarrow is importable."""
    try:
        import pyarrow.csv as pcsv
        import pyarrow.parquet as pq
    except ImportError:
        return None
    from ..model.results import atomic_write

    table = pcsv.read_csv(csv_path)
    return atomic_write(path, lambda fh: pq.write_table(table, fh), mode="wb", what="the Parquet copy")
