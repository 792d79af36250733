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
starting values (`estimate_shift`, also used by `compare`), then fitted with the parameters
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

from ..errors import InputError, Pos, SimulationError
from ..tables import table_lines

CLI = Pos("<command line>")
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


def estimate_shift(t_sim, sims, meas, max_shift=None, min_overlap=0.5) -> tuple:
    """Time shift (measured t + shift = simulation t) maximising the Pearson correlation.

    Parameters
    ----------
    t_sim : ndarray
        Simulation times (uniform step; a shorter last step is left out).
    sims : list of ndarray
        Simulated signals on `t_sim`.
    meas : list of (ndarray, ndarray)
        The paired measured signals as (times, values), in the order of `sims`.
    max_shift : float, optional
        Largest |shift| considered (s).
    min_overlap : float
        Smallest overlap considered, as a fraction of the shorter record.

    Returns
    -------
    (shift, r, others)
        The shift in s (refined between grid steps), the mean correlation there, and the other
        shifts that correlate as well (one period of a periodic excitation apart); of those the
        one with the longest overlap is chosen.
    """
    dt = float(t_sim[1] - t_sim[0])
    S = t_sim.size - (abs((t_sim[-1] - t_sim[-2]) - dt) > 1e-9 * dt)
    t0, t1 = meas[0][0][0], meas[0][0][-1]
    tm = t0 + dt * np.arange(int(np.floor((t1 - t0) / dt + 1e-9)) + 1)
    M = tm.size
    if M < 8 or S < 8:
        raise InputError("the records are too short to estimate a time shift", CLI, "give --shift")
    nfft = 1 << int(np.ceil(np.log2(M + S)))
    lags = np.arange(-(M - 1), S)
    j0, j1 = np.maximum(0, -lags), np.minimum(M, S - lags)
    n = (j1 - j0).astype(float)
    total = np.zeros(lags.size)
    for s, (t_m, m) in zip(sims, meas):
        s = np.asarray(s[:S], float)
        mu = np.interp(tm, t_m, m)
        s, mu = s - s.mean(), mu - mu.mean()           # better conditioned sums
        c = np.fft.irfft(np.fft.rfft(s, nfft) * np.conj(np.fft.rfft(mu, nfft)), nfft)
        sms = c[lags % nfft]                           # Σ_j m[j]·s[j+lag]
        Pm, Pm2 = np.concatenate([[0], np.cumsum(mu)]), np.concatenate([[0], np.cumsum(mu * mu)])
        Ps, Ps2 = np.concatenate([[0], np.cumsum(s)]), np.concatenate([[0], np.cumsum(s * s)])
        sm, sm2 = Pm[j1] - Pm[j0], Pm2[j1] - Pm2[j0]
        ss, ss2 = Ps[j1 + lags] - Ps[j0 + lags], Ps2[j1 + lags] - Ps2[j0 + lags]
        den = np.sqrt(np.maximum(n * sm2 - sm * sm, 0) * np.maximum(n * ss2 - ss * ss, 0))
        with np.errstate(divide="ignore", invalid="ignore"):
            total += np.where(den > 0, (n * sms - sm * ss) / den, 0.0)
    r = total / len(sims)
    shifts = t_sim[0] + lags * dt - tm[0]
    ok = n >= min_overlap * min(M, S)
    if max_shift is not None:
        ok &= np.abs(shifts) <= max_shift + 0.5 * dt
    if not ok.any():
        raise InputError("no time shift gives enough overlap of the two records", CLI,
                         "check the time column, or give --shift")
    r = np.where(ok, r, -np.inf)
    peaks = np.flatnonzero((r >= np.roll(r, 1)) & (r >= np.roll(r, -1)) & np.isfinite(r))
    best = float(r[peaks].max()) if peaks.size else float(r.max())
    # a periodic excitation correlates alike one period apart: take the longest overlap of those
    ties = peaks[r[peaks] >= best - max(1e-3, 0.05 * (1.0 - best))] if peaks.size else [int(np.argmax(r))]
    k = int(max(ties, key=lambda i: (n[i], r[i])))
    others = sorted(float(shifts[i]) for i in ties if i != k)
    shift, rk = _refine(t_sim[:S], sims, meas, float(shifts[k]), dt, float(r[k]))
    return shift, rk, others


def _refine(t_sim, sims, meas, s0: float, dt: float, r0: float) -> tuple:
    """Refine a shift between grid steps: the mean correlation's maximum in [s0 − dt, s0 + dt].

    The simulation (dense, smooth) is interpolated at the measured sample times, so the noise
    in the measured samples weighs the same whatever the trial shift.
    """
    from scipy.optimize import minimize_scalar

    lo, hi = t_sim[0] - s0 + 1.01 * dt, t_sim[-1] - s0 - 1.01 * dt   # in measured time
    data = []
    for s, (tm, m) in zip(sims, meas):
        sel = (tm >= lo) & (tm <= hi)
        if sel.sum() < 8:
            return s0, r0
        data.append((np.asarray(s[: t_sim.size], float), tm[sel], m[sel]))

    def neg_r(shift):
        """Minus the mean correlation at a trial shift."""
        return -float(np.mean([np.corrcoef(np.interp(tm + shift, t_sim, s), m)[0, 1] for s, tm, m in data]))

    opt = minimize_scalar(neg_r, bounds=(s0 - dt, s0 + dt), method="bounded",
                          options={"xatol": 1e-4 * dt})
    if not opt.success or -opt.fun < -neg_r(s0):
        return s0, -neg_r(s0)
    return float(opt.x), float(-opt.fun)


def parse_free(net, items) -> list:
    """`["b1,k1=350"]` -> [(name, unit, start)] with start in the parameter's unit."""
    from ..cli.study import param_unit, split_items, value_in
    from ..read.units import to_si
    from ..read.values import suggest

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

    import netsim
    from .measure import Aligner, pair_probes

    fixed = dict(fixed or {})
    net0 = netsim.load(netlist, overrides=fixed or None)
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
            return netsim.simulate(netsim.load(netlist, overrides=ov, probes=probes))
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
    weights = [1.0 / max(_rms(a.meas), 1e-300) for a in al.at_samples(res0, margin=margin)]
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


def _rms(v) -> float:
    """Root mean square."""
    return float(np.sqrt(np.mean(np.square(v))))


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
                "residual_rms": _rms(a.sim - a.meas), "rms_measured": _rms(a.meas)} for a in aligned]
    rr = signals[0]["residual_rms"] if len(signals) == 1 else _rms(r)
    if not math.isfinite(rr):
        raise SimulationError("the fit produced no finite residual")
    k = len(spec)
    return FitResult(net.name, [s[0] for s in spec], [s[1] for s in spec], [s[2] for s in spec],
                     [float(v) for v in vals[:k]], ci[:k], rr, signals, shift,
                     "fitted" if free_shift else "given", ci[k] if free_shift else None,
                     n, evals, corr, sol.message, aligned)


def cli(args) -> int:
    """`netsim fit NETLIST MEASURED.csv --free ...`: the estimates table, or `--json`."""
    import json
    import os

    from ..cli.study import overrides, parse_bandpass, parse_map, parse_units, parse_window, plot_measured, time_value
    from ..analogies.compare import resolve_name
    from .measure import MeasuredComparison, read_measured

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
