"""`netsim fit`: estimate parameters of a netlist from measured signals by least squares.

The measured data is read, paired, shifted, windowed, detrended and band-passed as by
`netsim compare NETLIST MEASURED.csv`. The residuals are simulated − measured of every pair
at the measured sample times in the compared span (the dense, smooth simulation is
interpolated there), each pair divided by its measured RMS so that signals of different
units weigh alike. (Residuals on the simulation grid would weigh the interpolated noise
differently at each sub-sample shift and bias the fitted shift, and the parameters with it.)

`scipy.optimize.least_squares` (trust-region reflective) works on the ratios value/start
(kept positive for a positive start), with finite differences of relative step 1e-4 (well
above the simulation's accuracy). The time shift is estimated by cross-correlation with the
starting values (`align.estimate_shift`, also used by `compare`), then fitted with the parameters
(a damping also moves the phase) within ± 20 output steps; the set of samples is the
overlap less those 20 steps at each end, so it stays fixed, and trial shifts cost no
simulation. `--shift` fixes the shift.

Confidence intervals (95 %): cov = s²·(JᵀJ)⁻¹ from the Jacobian J at the solution, with
s² = Σr² / (n − p), n the residuals (measured samples), p the fitted values (the shift
included), and Student's t with n − p degrees of freedom. They assume white measurement
noise and a right model; a residual RMS well above the sensor noise says the model misses
something, and the intervals are then too narrow.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, SimulationError
from ..tables import table_lines
from .align import rms
from .options import CLI
DIFF_STEP = 1e-4
SHIFT_MARGIN = 20       # the fitted shift stays within ± this many output steps of its estimate


@dataclass
class FitResult:
    """Estimates with 95 % confidence intervals, residuals, and how they were found."""

    netlist: str
    names: list
    units: list
    start: list
    values: list
    ci95: list                     # [(lo, hi)] or None where not identifiable
    residual_rms: float            # in the signal's unit for one pair, relative (÷ RMS) for several
    signals: list                  # per pair: probe, column, unit, residual_rms, rms_measured
    shift: float
    shift_method: str              # "fitted" (with the parameters) or "given"
    shift_ci95: tuple | None
    points: int                    # residuals: measured samples in the compared span, all pairs
    evaluations: int
    correlation: list = field(default_factory=list)
    message: str = ""
    aligned: list = field(default_factory=list)

    def as_dict(self) -> dict:
        """`{"parameters": {NAME: {"value", "ci95", "unit", "start"}}, "residual_rms": .., ...}`."""
        params = {n: {"value": v, "ci95": list(ci) if ci else None, "unit": u, "start": s}
                  for n, v, ci, u, s in zip(self.names, self.values, self.ci95, self.units, self.start)}
        return {"netlist": self.netlist, "parameters": params, "residual_rms": self.residual_rms,
                "signals": self.signals, "shift": {"value": self.shift, "method": self.shift_method,
                                                   "ci95": list(self.shift_ci95) if self.shift_ci95 else None},
                "points": self.points, "simulations": self.evaluations,
                "correlation": self.correlation, "message": self.message}

    def table(self) -> str:
        """The estimates as a table, then the residuals."""
        rows = [("parameter", "unit", "start", "estimate", "95 % CI low", "95 % CI high", "± %")]
        for n, u, s, v, ci in zip(self.names, self.units, self.start, self.values, self.ci95):
            lo, hi = (f"{ci[0]:.6g}", f"{ci[1]:.6g}") if ci else ("n/a", "n/a")
            pm = f"{100 * (ci[1] - v) / abs(v):.2g}" if ci and v else "n/a"
            rows.append((n, u or "-", f"{s:.6g}", f"{v:.6g}", lo, hi, pm))
        out = table_lines(rows, left=2)
        for sg in self.signals:
            out.append(f"residual RMS {sg['probe']} <- {sg['column']}: {sg['residual_rms']:.4g} {sg['unit']}"
                       f" ({100 * sg['residual_rms'] / sg['rms_measured']:.2f} % of the measured RMS)")
        sci = (f" ± {(self.shift_ci95[1] - self.shift_ci95[0]) / 2:.2g}" if self.shift_ci95 else "")
        out.append(f"{self.points} measured samples, time shift {self.shift:+.6g}{sci} s"
                   f" ({self.shift_method}), {self.evaluations} simulations")
        return "\n".join(out)


def parse_free(net, items) -> list:
    """`["b1,k1=350"]` -> [(name, unit, start)] with start in the parameter's unit."""
    from .options import param_unit, split_items, value_in
    from ..read.units import to_si
    from ..read.spelling import suggest

    out = []
    for item in split_items(items):
        name, sep, start = item.partition("=")
        name = name.strip()
        if name not in net.parameters:
            raise InputError(f"--free {name}: the netlist has no parameter '{name}'", CLI,
                             suggest(name, list(net.parameters)) or "parameters: " + ", ".join(net.parameters))
        if any(n == name for n, _, _ in out):
            raise InputError(f"--free {name}: given twice", CLI)
        unit = param_unit(net, name)
        q = net.parameters[name]
        v0 = value_in(start, unit, f"--free {name}") if sep else \
            (to_si(q, unit) if unit else float(q.to_base_units().magnitude))
        out.append((name, unit, float(v0)))
    if not out:
        raise InputError("--free: name at least one parameter", CLI)
    return out


def fit(netlist: str, measured, free: list, mapping=None, fixed=None, shift=None, max_shift=None,
        window=(None, None), detrend="none", bandpass=None, max_evals: int = 60) -> FitResult:
    """Least-squares estimates of the free parameters of a netlist from a `Measured` record.

    Parameters
    ----------
    netlist : str
        Netlist path.
    measured : netsim.studies.measure.Measured
        From `read_measured`.
    free : list of str
        `--free` items: names, optionally `NAME=START` (the parameter's unit, or with units).
    mapping : list of (probe, column), optional
        The `--map` pairs (default: columns named like probes).
    fixed : dict, optional
        `--set` overrides that stay fixed.
    shift : float, optional
        A given time shift (s) instead of the estimated one.
    max_evals : int
        At most this many simulations per round.
    """
    from scipy.optimize import least_squares

    from ..model.netlist import load
    from .align import Aligner
    from .measure import pair_probes
    from ..engine.transient import simulate as run

    fixed = dict(fixed or {})
    net0 = load(netlist, overrides=fixed or None)
    spec = parse_free(net0, free)
    for n, _, _ in spec:
        if n in fixed:
            raise InputError(f"--free {n}: also given with --set", CLI)
    pairs = pair_probes(net0, measured, mapping)
    probes = list(dict.fromkeys(p for p, _ in pairs))
    scale = np.array([v0 if v0 != 0 else 1.0 for _, _, v0 in spec])
    x0 = np.array([v0 for _, _, v0 in spec]) / scale
    lower = np.array([1e-6 if v0 > 0 else -np.inf for _, _, v0 in spec])
    evals = [0]

    def simulate(x):
        """Simulate at the ratios x (one simulation counted)."""
        ov = dict(fixed)
        # a bare number is the parameter's SI unit (as --set); a unit text would clash with a
        # parameter named like a unit word (N*s/m beside a parameter s)
        ov.update({n: repr(float(v)) for (n, _u, _), v in zip(spec, x * scale)})
        evals[0] += 1
        try:
            return run(load(netlist, overrides=ov, probes=probes))
        except SimulationError as exc:
            vals = ", ".join(f"{n} = {v:.6g}" for (n, _, _), v in zip(spec, x * scale))
            raise SimulationError(f"the simulation failed at {vals}: {exc.message}") from None

    res0 = simulate(x0)
    al = Aligner(measured, pairs, {p: res0.unit(p) for p in probes}, window, detrend, bandpass)
    if shift is None:
        al.estimate(res0, max_shift)
    else:
        al.set_shift(shift)
    dt = float(res0.t[1] - res0.t[0])
    margin = SHIFT_MARGIN * dt if shift is None else 0.0
    weights = [1.0 / max(rms(a.meas), 1e-300) for a in al.at_samples(res0, margin=margin)]
    cache = {tuple(x0): res0}
    free_shift = shift is None

    def residuals(xx):
        """Weighted residuals at parameter ratios and a shift offset (in output steps)."""
        key = tuple(xx[:len(spec)])
        if key not in cache:
            cache[key] = simulate(np.asarray(key))
        s = al.shift + xx[-1] * dt if free_shift else None
        return np.concatenate([(a.sim - a.meas) * w
                               for a, w in zip(al.at_samples(cache[key], s, margin), weights)])

    xs0 = np.append(x0, 0.0) if free_shift else x0
    lo = np.append(lower, -SHIFT_MARGIN) if free_shift else lower
    hi = np.append(np.full(len(spec), np.inf), SHIFT_MARGIN) if free_shift else np.full(len(spec), np.inf)
    sol = least_squares(residuals, xs0, bounds=(lo, hi), diff_step=DIFF_STEP, x_scale=1.0,
                        max_nfev=max_evals, method="trf")
    best = cache[tuple(sol.x[:len(spec)])]
    shift_hat = al.shift + float(sol.x[-1]) * dt if free_shift else al.shift
    return _result(net0, spec, scale, sol, al, best, margin, dt, evals[0], shift_hat)


def _result(net, spec, scale, sol, al, best, margin, dt, evals, shift) -> FitResult:
    """Estimates, covariance and confidence intervals at the solution."""
    from scipy.stats import t as student

    free_shift = not al.shift_given
    aligned = al.at_samples(best, shift, margin)             # the samples the fit was made on
    r = sol.fun
    n, p = r.size, sol.x.size
    J = sol.jac / np.append(scale, dt if free_shift else [])[: p]      # d r / d value (s for the shift)
    dof = n - p
    vals = np.append(sol.x[: len(spec)] * scale, [shift] if free_shift else [])
    ci, corr = [None] * p, []
    if dof > 0:
        s2 = float(r @ r) / dof
        JtJ = J.T @ J
        if np.linalg.matrix_rank(JtJ) == p:
            cov = np.linalg.inv(JtJ) * s2
            sd = np.sqrt(np.maximum(np.diag(cov), 0))
            q = float(student.ppf(0.975, dof))
            ci = [(float(v - q * s), float(v + q * s)) for v, s in zip(vals, sd)]
            with np.errstate(invalid="ignore", divide="ignore"):
                corr = (cov / np.outer(sd, sd)).round(6).tolist()
    signals = [{"probe": a.probe, "column": a.column, "unit": a.unit,
                "residual_rms": rms(a.sim - a.meas), "rms_measured": rms(a.meas)} for a in aligned]
    rr = signals[0]["residual_rms"] if len(signals) == 1 else rms(r)
    if not math.isfinite(rr):
        raise SimulationError("the fit produced no finite residual")
    k = len(spec)
    return FitResult(net.name, [s[0] for s in spec], [s[1] for s in spec], [s[2] for s in spec],
                     [float(v) for v in vals[:k]], ci[:k], rr, signals, shift,
                     "fitted" if free_shift else "given", ci[k] if free_shift else None,
                     n, evals, corr, sol.message, aligned)
