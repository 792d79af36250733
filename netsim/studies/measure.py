"""Simulation against measurement: `netsim compare NETLIST MEASURED.csv`, the paper's Tables IV/V.

A measured CSV has a header row; `name [unit]` headers (netsim's own style) give units,
otherwise a column is in the SI unit of the probe it is paired with (or a `--unit` says).
Comment lines start with `#`. The time column is the one named `t` or `time` (any case),
else the first column whose unit is a time, else the first column if it increases.

The comparison, step by step (each step stated in the report):

1. the simulation runs on the netlist's own output grid (`--set` overrides apply);
2. the time shift between the two clocks is estimated by cross-correlation
   (the Pearson coefficient at every lag, averaged over the pairs, refined between samples),
   unless `--shift` gives it: measured time + shift = simulation time;
3. the measured signals are interpolated linearly onto the simulation's grid inside the
   overlap of the two records (never extrapolated), then `--window T0:T1` (simulation
   time) trims both;
4. the optional band-pass (zero-phase Butterworth, order 4, on the whole overlap) and detrend
   (`constant` or `linear`, on the window) are applied to both signals alike;
5. per pair: RMS measured, RMS simulated, error % = 100·|RMS_m − RMS_s| / RMS_s (as in the
   paper's Tables IV/V), Pearson correlation, and with `--comfort` Sperling's Wz and ISO 2631-1
   a_w of acceleration pairs.

Steps 2 to 4 are netsim.studies.align's (`estimate_shift`, `Aligner`), which the fit shares.
"""
from __future__ import annotations

import csv
import os
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, Pos
from ..read import csvio
from ..tables import table_lines
from .align import Aligner, unit_factor
from .options import CLI

TIME_NAMES = ("t", "time", "times", "timestamp", "zeit", "seconds", "sec")


@dataclass
class Measured:
    """A measured record: time in s, data columns as read with their units."""

    file: str
    t: np.ndarray
    columns: dict                              # base name -> ndarray, as read (unit in `units`)
    units: dict                                # base name -> unit text ("" when none)
    time_column: str = "t"
    headers: dict = field(default_factory=dict)  # base name -> header as written

    def column(self, name: str) -> str:
        """The base name of a column given by base name or full header (any case)."""
        if name in self.columns:
            return name
        for base, head in self.headers.items():
            if name == head or name.replace(" ", "") == head.replace(" ", ""):
                return base
        low = {k.lower(): k for k in self.columns}
        if name.lower() in low:
            return low[name.lower()]
        from ..read.spelling import suggest

        raise InputError(f"{self.file}: no column '{name}'", Pos(self.file, 1, 1),
                         suggest(name, list(self.columns)) or "columns: " + ", ".join(self.columns))

    @property
    def rate(self) -> float:
        """Median sampling rate in Hz."""
        return 1.0 / float(np.median(np.diff(self.t))) if self.t.size > 1 else float("nan")


def _number(cell: str, decimal_comma: bool) -> float:
    """A cell as a float (empty: NaN; a decimal comma where the separator is not a comma)."""
    cell = cell.strip()
    if not cell:
        return float("nan")
    try:
        return float(cell)
    except ValueError:
        if decimal_comma:
            return float(cell.replace(",", "."))
        raise


MAX_MEASURED_BYTES = csvio.MAX_BYTES    # a measured CSV is read up to this size (100 MiB)


def read_measured(path, time_column: str | None = None, units: dict | None = None) -> Measured:
    """Read a measured CSV into a `Measured` (time converted to s; data left as read).

    Only a regular file of at most MAX_MEASURED_BYTES is read (a device, a pipe, a folder or
    a larger file is an InputError), and its numbers go straight into one float array
    (netsim.read.csvio), so the memory is about that of the numbers.

    Parameters
    ----------
    path : str
        The CSV file: header row, `#` comment lines, `,` `;` or tab separated.
    time_column : str, optional
        The time column (base name or full header); default: auto-detected.
    units : dict, optional
        Column base name -> unit text, overriding the header's unit.
    """
    path = os.fspath(path)
    pos = Pos(path, 1, 1)
    try:
        header, bases, hunits, data = csvio.read_csv(path, lambda lines: _read_rows(lines, path),
                                                     MAX_MEASURED_BYTES, "newline", InputError)
    except csvio.ReadError as e:
        if e.kind == "special":
            msg = f"cannot read measured data: it is {e.detail}, not a regular file"
        elif e.kind == "big":
            msg = (f"measured data is larger than {e.detail}, the most netsim reads"
                   " (netsim.studies.measure.MAX_MEASURED_BYTES)")
        elif e.kind == "decode":
            msg = f"cannot read measured data: not UTF-8 text ({e.detail})"
        else:
            msg = f"cannot read measured data: {e.strerror}"
        raise InputError(msg, Pos(path)) from None
    meas = Measured(path, np.empty(0), {}, {}, headers=dict(zip(bases, header)))
    for b, u, col in zip(bases, hunits, data.T):
        meas.columns[b], meas.units[b] = col, u
    for name, u in (units or {}).items():
        meas.units[meas.column(name)] = u
    tname = meas.column(time_column) if time_column else _detect_time(meas)
    t = meas.columns.pop(tname)
    tunit = meas.units.pop(tname)
    meas.headers.pop(tname)
    meas.time_column = tname
    ok = np.isfinite(t)
    t = t[ok] * (unit_factor(tunit, "s", f"time column '{tname}'", pos) if tunit else 1.0)
    if not ok.all():               # else the columns stay views of the one array read
        meas.columns = {k: v[ok] for k, v in meas.columns.items()}
    if t.size < 2 or np.any(np.diff(t) <= 0):
        raise InputError(f"time column '{tname}' must increase from row to row", pos,
                         None if time_column else "name the time column with --time-column")
    meas.t = t
    if not meas.columns:
        raise InputError("the measured CSV has no data column besides time", pos)
    return meas


def _read_rows(lines, path):
    """Header, base names, header units and the (rows × columns) data of a measured CSV,
    with the errors of the row-by-row reader, in its order (too few rows first)."""
    few = InputError("a measured CSV needs a header row and at least two data rows", Pos(path, 1, 1))

    def not_csv(lineno, exc):
        return InputError(f"cannot read the line as CSV: {exc}", Pos(path, lineno, 1))

    first = csvio.header_row(lines, None, not_csv)
    if first is None:
        raise few
    hline, header, delim = first
    comma = delim != ","

    def fields(lineno, line):
        try:
            return csvio.csv_fields(line, delim)
        except csv.Error as exc:
            raise not_csv(lineno, exc) from None

    bases, hunits = zip(*((b, u or "") for b, u in map(csvio.split_header, header)))
    n = len(header)

    def exact(lineno, line):
        """One row as the row-by-row reader read it: its values, or its error."""
        row = fields(lineno, line)
        if len(row) != n:
            raise InputError(f"row has {len(row)} fields, the header {n}", Pos(path, lineno, 1))
        out = []
        for c, cell in enumerate(row):
            try:
                out.append(_number(cell, comma))
            except ValueError:
                raise InputError(f"column '{bases[c]}': not a number: {_shown(cell.strip())}",
                                 Pos(path, lineno, 1)) from None
        return out

    try:
        if len(set(bases)) != len(bases):
            raise InputError("the measured CSV has two columns of the same name", Pos(path, hline, 1))
        data, _ = csvio.read_rows(lines, delim, range(n), width=n, decimal_comma=comma, exact=exact)
    except InputError:
        lines.drain()                    # the error is owed only if the file has rows enough
        if lines.count < 3:
            raise few from None
        raise
    if data.shape[0] < 2:
        raise few
    return header, bases, hunits, data


def _shown(cell: str) -> str:
    """A cell as messages quote it: escaped, at most 40 characters of it."""
    from ..errors import excerpt

    return "'" + excerpt(cell) + "'"


def _detect_time(meas: Measured) -> str:
    """The time column: named t/time, else in a time unit, else an increasing first column."""
    for b in meas.columns:
        if b.lower() in TIME_NAMES:
            return b
    for b, u in meas.units.items():
        if u:
            try:
                unit_factor(u, "s", "", None)
                return b
            except InputError:
                pass
    first = next(iter(meas.columns))
    col = meas.columns[first]
    col = col[np.isfinite(col)]
    if col.size > 1 and np.all(np.diff(col) > 0):
        return first
    raise InputError(f"{meas.file}: cannot tell the time column", Pos(meas.file, 1, 1),
                     "name it with --time-column")


def pair_probes(net, measured: Measured, mapping) -> list:
    """The (probe, column base name) pairs: `--map`, else columns named like the netlist's probes."""
    from ..model.analyses import resolve_probe

    if mapping:
        pairs = [(resolve_probe(net, p, CLI).text, measured.column(c)) for p, c in mapping]
    else:
        pairs = []
        for col in measured.columns:
            try:
                pairs.append((resolve_probe(net, col, CLI).text, col))
            except InputError:
                continue
        if not pairs:
            raise InputError(f"no column of {measured.file} names a probe of {net.name}", CLI,
                             "pair them with --map PROBE=COLUMN; columns: " + ", ".join(measured.columns))
    return pairs


@dataclass
class MeasuredComparison:
    """The report of `netsim compare NETLIST MEASURED.csv`."""

    netlist: str
    title: str
    measured: str
    aligned: list
    shift: float
    shift_method: str                 # "cross-correlation" or "given"
    shift_r: float
    processing: dict
    window: tuple
    comfort: bool = False
    max_error: float | None = None
    alternatives: list = field(default_factory=list)   # shifts that correlate as well (periodic)

    def rows(self) -> list:
        """One dict per pair (with comfort indices of acceleration pairs when asked)."""
        out = []
        for a in self.aligned:
            row = a.stats()
            if self.comfort and a.unit == "m/s^2":
                row["comfort"] = _comfort(a)
            out.append(row)
        return out

    @property
    def ok(self) -> bool:
        """Every error % within --max-error (always true without it)."""
        return self.max_error is None or all(r["error_pct"] <= self.max_error for r in self.rows())

    def as_dict(self) -> dict:
        """The `--json` object of the comparison."""
        t = self.aligned[0].t
        return {"netlist": self.netlist, "measured": self.measured, "points": int(t.size),
                "window": [float(t[0]), float(t[-1])],
                "shift": {"value": self.shift, "method": self.shift_method,
                          "correlation": None if np.isnan(self.shift_r) else self.shift_r,
                          "alternatives": self.alternatives},
                "processing": self.processing, "pairs": self.rows(), "max_error_pct": self.max_error,
                "ok": self.ok}

    def table(self) -> str:
        """The report: how the records were aligned and processed, then the paper's Tables
        IV/V (RMS measured, RMS simulated, error %) plus the correlation of each pair."""
        t = self.aligned[0].t
        p = self.processing
        how = (f"estimated by cross-correlation (r = {self.shift_r:.4f})"
               if self.shift_method == "cross-correlation" else "given")
        bp = "none" if not p["bandpass"] else (f"{p['bandpass'][0]:g}..{p['bandpass'][1]:g} Hz"
                                               if p["bandpass"][1] else f"high-pass {p['bandpass'][0]:g} Hz")
        lines = [f"{self.title} (simulated) vs {os.path.basename(self.measured)} (measured):"
                 f" {t.size} points, t = {t[0]:.6g} .. {t[-1]:.6g} s (simulation time)",
                 f"time shift {self.shift:+.6g} s, {how}: measured t {self.shift:+.6g} s = simulation t"
                 + (f"\n  (periodic: {', '.join(f'{s:+.4g}' for s in self.alternatives)} s correlate as well;"
                    " the longest overlap is taken; --shift or --max-shift decides)" if self.alternatives else ""),
                 f"processing (both signals): detrend {p['detrend']}, band-pass {bp}; measured at"
                 f" {p['measured_rate_hz']:.6g} Hz, interpolated linearly onto the"
                 f" {1 / float(np.median(np.diff(t))):.6g} Hz simulation grid, never extrapolated"]
        rows = [("signal", "unit", "RMS measured", "RMS simulated", "error %", "correlation")]
        for r in self.rows():
            rows.append((f"{r['probe']} <- {r['column']}", r["unit"], f"{r['rms_measured']:.6g}",
                         f"{r['rms_simulated']:.6g}", f"{r['error_pct']:.2f}", f"{r['correlation']:.4f}"))
            for k, c in r.get("comfort", {}).items():
                rows.append((f"  {k}", c["unit"], f"{c['measured']:.4g}", f"{c['simulated']:.4g}",
                             f"{c['error_pct']:.2f}", ""))
        return "\n".join(lines + [""] + table_lines(rows, left=2))


def _comfort(a: Aligned) -> dict:
    """Sperling's Wz and ISO 2631-1 a_w of both signals of an acceleration pair."""
    from .comfort import iso2631_aw, sampling_rate, sperling_wz

    fs = sampling_rate(a.t)
    out = {}
    for name, fn, unit in (("Sperling Wz", sperling_wz, ""), ("ISO 2631-1 a_w", iso2631_aw, "m/s^2")):
        m, s = fn(a.meas, fs), fn(a.sim, fs)
        out[name] = {"measured": m, "simulated": s, "unit": unit,
                     "error_pct": 100.0 * abs(m - s) / s if s > 0 else float("nan")}
    return out


def compare_with_measured(net, measured: Measured, mapping=None, shift=None, max_shift=None,
                          window=(None, None), detrend="none", bandpass=None, comfort=False,
                          max_error=None, progress=None) -> MeasuredComparison:
    """Simulate a network and compare its probes with measured columns (see the module text)."""
    from ..engine.transient import simulate

    pairs = pair_probes(net, measured, mapping)
    probes = list(dict.fromkeys(p for p, _ in pairs))
    res = simulate(net, probes=probes, progress=progress)
    units = {p: res.unit(p) for p in probes}
    al = Aligner(measured, pairs, units, window, detrend, bandpass)
    if shift is None:
        al.estimate(res, max_shift)
    else:
        al.set_shift(shift)
    return MeasuredComparison(net.name, net.title, measured.file, al.align(res), al.shift,
                              "given" if al.shift_given else "cross-correlation", al.shift_r,
                              al.processing(), window, comfort, max_error, al.alternatives)
