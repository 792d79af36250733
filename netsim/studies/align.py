"""Measured signals on a simulation's clock and grid: the time shift between the two records
(`estimate_shift`), then per pair the overlap, window, band-pass and detrend (`Aligner`).

`netsim compare NETLIST MEASURED.csv` (netsim.studies.measure) aligns once; the
identification (netsim.studies.fit) aligns every simulation it makes, the same way.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError, Pos
from .options import CLI


def unit_factor(unit: str, expected: str, what: str, pos) -> float:
    """Factor from `unit` to `expected` (InputError when the dimensions differ)."""
    from ..read.units import DimensionError, Quantity, to_si

    try:
        return to_si(Quantity(1.0, unit), expected)
    except DimensionError as exc:
        raise InputError(f"{what}: unit {unit} does not fit {exc.expected}", pos) from None
    except ValueError as exc:
        raise InputError(f"{what}: {exc}", pos) from None


@dataclass
class Aligned:
    """One probe/column pair on the compared grid (simulation time), after processing."""

    probe: str
    column: str
    unit: str
    t: np.ndarray
    sim: np.ndarray
    meas: np.ndarray
    n_measured: int                  # measured samples inside the compared span

    def stats(self) -> dict:
        """RMS of each, error % (relative to the simulation, as in the paper), correlation."""
        rm, rs = rms(self.meas), rms(self.sim)
        d = self.meas - self.sim
        corr = float(np.corrcoef(self.meas, self.sim)[0, 1]) if self.t.size > 2 else float("nan")
        return {"probe": self.probe, "column": self.column, "unit": self.unit,
                "rms_measured": rm, "rms_simulated": rs,
                "error_pct": 100.0 * abs(rm - rs) / rs if rs > 0 else float("nan"),
                "correlation": corr, "residual_rms": rms(d),
                "max_abs_diff": float(np.max(np.abs(d))), "points": int(self.t.size)}


def rms(x) -> float:
    """Root mean square (NaN for no samples)."""
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else float("nan")


class Aligner:
    """Puts measured columns on a simulation's grid: shift, overlap, window, band-pass, detrend.

    `align(res)` processes any simulation on the same grid the same way; the identification
    calls it at every step, with trial shifts inside a `margin` (s) that keeps the grid fixed.
    """

    def __init__(self, measured, pairs, units: dict, window=(None, None),
                 detrend: str = "none", bandpass=None):
        self.m, self.pairs, self.units = measured, list(pairs), units
        self.window, self.detrend, self.bandpass = window, detrend or "none", bandpass
        self.shift, self.shift_r, self.shift_given, self.alternatives = 0.0, float("nan"), False, []
        self._sig, self._span = None, {}

    def signals(self) -> list:
        """The measured columns of the pairs, in the probes' SI units."""
        if self._sig is None:
            self._sig = []
            for probe, col in self.pairs:
                u = self.m.units.get(col, "")
                f = unit_factor(u, self.units[probe], f"column '{col}' for {probe}", Pos(self.m.file, 1, 1)) if u else 1.0
                x = self.m.columns[col] * f
                ok = np.isfinite(x)
                self._sig.append((self.m.t[ok], x[ok]))
        return self._sig

    def estimate(self, res, max_shift=None):
        """Estimate the shift from a simulation result (cross-correlation over all pairs)."""
        sims = [res[p] for p, _ in self.pairs]
        self.shift, self.shift_r, self.alternatives = estimate_shift(res.t, sims, self.signals(), max_shift)
        self.shift_given = False

    def set_shift(self, shift: float):
        """Use a given shift (s)."""
        self.shift, self.shift_given = float(shift), True

    def span(self, t_sim, margin: float = 0.0) -> tuple:
        """Masks of the compared grid: the overlap (less `margin` each side), then the window in it."""
        key = (t_sim.size, float(t_sim[-1]), self.shift, margin)
        if key not in self._span:
            lo = max([t_sim[0]] + [t[0] + self.shift + margin for t, _ in self.signals()])
            hi = min([t_sim[-1]] + [t[-1] + self.shift - margin for t, _ in self.signals()])
            span = (t_sim >= lo - 1e-12) & (t_sim <= hi + 1e-12)
            w0 = -np.inf if self.window[0] is None else self.window[0]
            w1 = np.inf if self.window[1] is None else self.window[1]
            ts = t_sim[span]
            win = (ts >= w0 - 1e-12) & (ts <= w1 + 1e-12)
            if win.sum() < 8:
                raise InputError(f"the records overlap on too few samples ({int(win.sum())}) in simulation"
                                 f" time {lo:.6g} .. {hi:.6g} s after a shift of {self.shift:+.6g} s", CLI,
                                 "check --window and the time column, or give --shift")
            self._span[key] = (span, win)
        return self._span[key]

    def _filter(self, y, t):
        """The band-pass of one signal on its own (uniform) time grid, if one was asked for."""
        if self.bandpass is None:
            return y
        from scipy.signal import butter, sosfiltfilt

        fs = 1.0 / float(np.median(np.diff(t)))
        f1, f2 = self.bandpass
        if f2 is not None and f2 >= 0.5 * fs:
            f2 = None
        if f1 <= 0 and f2 is None:
            return y
        kind, wn = (("highpass", f1) if f2 is None else ("lowpass", f2) if f1 <= 0
                    else ("bandpass", [f1, f2]))
        sos = butter(4, wn, kind, fs=fs, output="sos")
        f_low = f1 if f1 > 0 else f2                    # the slowest pole sets the edge transient
        pad = int(min(y.size - 1, max(3 * (2 * len(sos) + 1), 3 * fs / f_low)))
        mean = y.mean()
        return sosfiltfilt(sos, y - mean, padtype="even", padlen=pad) + (mean if f1 <= 0 else 0.0)

    def _detrend(self, y):
        """Remove the mean or the linear trend, if asked."""
        if self.detrend == "none":
            return y
        from scipy.signal import detrend

        return detrend(y, type=self.detrend)

    def align(self, res, shift: float | None = None, margin: float = 0.0) -> list:
        """The pairs of a simulation result on the compared grid, both signals processed alike."""
        shift = self.shift if shift is None else shift
        span, win = self.span(res.t, margin)
        ts = res.t[span]
        t = ts[win]
        out = []
        for (probe, col), (tm, x) in zip(self.pairs, self.signals()):
            m = self._filter(np.interp(ts - shift, tm, x), ts)   # inside the overlap: no extrapolation
            s = self._filter(res[probe][span], ts)
            n_meas = int(np.sum((tm + shift >= t[0]) & (tm + shift <= t[-1])))
            out.append(Aligned(probe, col, self.units[probe], t, self._detrend(s[win]),
                               self._detrend(m[win]), n_meas))
        return out

    def at_samples(self, res, shift: float | None = None, margin: float = 0.0) -> list:
        """The pairs at the measured sample times in the compared span, the simulation interpolated.

        For the identification: the set of samples is fixed by the reference shift and
        `margin`, trial shifts move only where the (dense, smooth) simulation is read, and
        the measured noise weighs the same whatever the shift. A band-pass filters each
        whole record at its own rate.
        """
        shift = self.shift if shift is None else shift
        span, win = self.span(res.t, margin)
        t = res.t[span][win]
        out = []
        for i, ((probe, col), (tm, x)) in enumerate(zip(self.pairs, self.signals())):
            sel = (tm + self.shift >= t[0] - 1e-12) & (tm + self.shift <= t[-1] + 1e-12)
            key = ("meas", i)
            if key not in self._span:
                self._span[key] = self._filter(x, tm)
            s = np.interp(tm[sel] + shift, res.t, self._filter(res[probe], res.t))
            out.append(Aligned(probe, col, self.units[probe], tm[sel] + shift, self._detrend(s),
                               self._detrend(self._span[key][sel]), int(sel.sum())))
        return out

    def processing(self) -> dict:
        """What was done to the signals, for the report."""
        return {"detrend": self.detrend, "bandpass": list(self.bandpass) if self.bandpass else None,
                "measured_rate_hz": self.m.rate, "resampling": "linear interpolation inside the overlap",
                "applied_to": "both signals"}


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
