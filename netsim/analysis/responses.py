"""Frequency responses by direct solves of the network, peaks of |G|, default bands.

`Sweep` solves ``(sE + G)·x = b`` at each frequency (no polynomials: exact to rounding at
any order; what the ac analysis writes). `peaks` finds the local maxima of any |G(f)| on a
log grid and refines each to ~1e-11 in log f; a peak on an undamped mode is infinite. Both
`resonances` (of a transfer function) and the ac summary use it. `bode_figure` draws them:
one magnitude axis per unit, SI prefixes on the frequency axis.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, Pos

PEAK_XTOL = 1e-11       # refinement tolerance of a peak, in log10 f
SEEN_RATIO = 5.0        # |G| grows by more than this from 1e-5 to 1e-6 off a pole it sees


class Sweep:
    """G(j2πf) of several probes for one source by direct solves (equilibrated), assembled once.

    ``input_as="waveform"`` multiplies by (j2πf)^d, d the source's derivative (a displacement
    source's input is then its displacement, as `transfer_function`'s).
    """

    def __init__(self, net, j, probes, input_as="drive", derivative=0):
        from ..engine.reduce import _ruiz
        from ..engine.signals import prepare

        sy = prepare(net, probes, reduce=False).system
        self.E, self.G = sy.E.toarray(), sy.G.toarray()
        self.dr, self.dc = _ruiz(self.E, self.G)
        self.b = sy.B.toarray()[:, j] * self.dr
        self.C = (sy.Cx.toarray(), sy.Cd.toarray())
        self.D0 = sy.Du.toarray()[:, j]
        self.D1 = (sy.Du1.toarray()[:, j] if getattr(sy, "Du1", None) is not None
                   else np.zeros(len(probes)))
        self.d = derivative if input_as == "waveform" else 0

    def __call__(self, f_hz) -> np.ndarray:
        """H, shape (probes, frequencies); inf exactly on an undamped pole."""
        f = np.atleast_1d(np.asarray(f_hz, float))
        H = np.zeros((len(self.D0), f.size), complex)
        for i, fi in enumerate(f):
            s = 2j * np.pi * fi
            try:
                M = (s * self.E + self.G) * self.dr[:, None] * self.dc[None, :]
                x = np.linalg.solve(M, self.b) * self.dc if len(self.b) else self.b
                H[:, i] = (self.C[0] + s * self.C[1]) @ x + self.D0 + s * self.D1
            except np.linalg.LinAlgError:
                H[:, i] = np.inf
        return H * (2j * np.pi * f) ** self.d if self.d else H


def frequency_response(net, f_hz, input=None, outputs=None, *, input_as: str = "drive",
                       pos: Pos | None = None):
    """G(j2πf) of several probes by direct solves (see `Sweep`).

    Returns
    -------
    H : ndarray, complex, shape (len(outputs), len(f_hz))
    probes : list of Probe
    src : Element
    """
    from ..model.analyses import resolve_probe
    from .freq import pick_source

    if input_as not in ("drive", "waveform"):
        raise InputError(f"input_as must be 'drive' or 'waveform', not {input_as!r}", pos)
    src, j = pick_source(net, input, pos)
    if outputs is None:
        probes = list(net.probes)
    else:
        probes = [p if hasattr(p, "ref") else resolve_probe(net, p, pos or Pos("<command line>"))
                  for p in outputs]
    sweep = Sweep(net, j, probes, input_as, src.etype.derivative)
    return sweep(f_hz), probes, src


def peaks(mag, f, g, undamped_hz=()) -> list:
    """Local maxima [(f, |G|)] of ``mag(f)`` (a scalar function; `g` its values on the
    increasing grid `f`), each refined between its grid neighbours; ∞ at each frequency of
    `undamped_hz` where |G| grows like a pole's (the output sees that undamped mode)."""
    from scipy.optimize import minimize_scalar

    lf = np.log10(np.asarray(f, float))
    inf = [fa for fa in undamped_hz if f[0] <= fa <= f[-1] and _sees(mag, fa)]
    out = [(fa, math.inf) for fa in inf]
    for i in range(1, len(lf) - 1):
        if np.isfinite(g[i]) and g[i] > g[i - 1] and g[i] >= g[i + 1]:
            res = minimize_scalar(lambda x: -mag(10 ** x), bounds=(lf[i - 1], lf[i + 1]),
                                  method="bounded", options={"xatol": PEAK_XTOL})
            fp = float(10 ** res.x)
            if not any(abs(fp - fa) <= 1e-6 * fa for fa in inf):
                out.append((fp, float(-res.fun)))
    return sorted(out)


def _sees(mag, fa) -> bool:
    """Whether |G| has a pole at fa: it grows ~10× from fa·(1 + 1e-5) to fa·(1 + 1e-6)."""
    g1, g2 = mag(fa * (1 + 1e-5)), mag(fa * (1 + 1e-6))
    return not np.isfinite(g2) or g2 > SEEN_RATIO * g1


def band_max(mag, f, g, undamped_hz=()) -> tuple:
    """(f, |G|) of the largest |G| over [f[0], f[-1]] (`g` on the grid `f`): the best of the
    ends and the refined `peaks` (∞ on an undamped mode the output sees)."""
    cands = [(f[0], g[0]), (f[-1], g[-1])] + peaks(mag, f, g, undamped_hz)
    cands = [(fi, gi) for fi, gi in cands if not np.isnan(gi)]
    return max(cands, key=lambda c: c[1]) if cands else (float(f[0]), math.nan)


def excitation_frequencies(src) -> list:
    """(label, Hz) of a periodic source waveform: fundamental and harmonics worth reporting."""
    from ..model import waveforms as wf

    w = src.waveform
    while isinstance(w, wf.Derived):
        w = w.base
    if isinstance(w, wf.CrankSlider) and w.speed > 0:
        f = w.speed / (2 * math.pi)
        return [(f"crank {60 * f:.6g} rpm", f), ("2nd harmonic", 2 * f)]
    if isinstance(w, wf.Sine) and w.frequency > 0:
        return [("sine", w.frequency)]
    if isinstance(w, wf.Pulse) and math.isfinite(w.period) and w.period > 0:
        return [("pulse", 1 / w.period), ("3rd harmonic", 3 / w.period)]
    return []


def frequency_range(tf_or_roots, extra=()) -> tuple:
    """(f_lo, f_hi) in Hz spanning the poles, zeros and `extra` frequencies by a decade or more."""
    roots = (np.concatenate([tf_or_roots.poles, tf_or_roots.zeros]) if hasattr(tf_or_roots, "poles")
             else np.asarray(tf_or_roots, complex))
    fs = [abs(r) / (2 * math.pi) for r in roots if r != 0] + [f for f in extra if f > 0]
    if not fs:
        return 0.01, 100.0
    lo, hi = 10 ** math.floor(math.log10(min(fs)) - 1), 10 ** math.ceil(math.log10(max(fs)) + 1)
    return lo, hi


def undamped_hz(poles) -> list:
    """Frequencies (Hz) of the poles on the imaginary axis (Im > 0)."""
    return sorted({abs(p.imag) / (2 * math.pi) for p in poles if p.real == 0 and p.imag > 0})


def resonances(tf, f_range=None) -> list:
    """Peaks of |G(j2πf)|: [(f_hz, gain)], local maxima refined to ~1e-11 in log f; an
    undamped pole's peak is (its frequency, ∞)."""
    if tf.is_zero:
        return []
    lo, hi = (float(v) for v in (f_range or frequency_range(tf)))
    lo, hi = max(lo, 1e-300), min(hi, 1e300)     # a band beyond the floats (1e300 rad/s drives)
    if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
        return []
    f = np.geomspace(lo, hi, 4001)
    return peaks(lambda x: abs(complex(tf.freqresp(x))), f, np.abs(tf.freqresp(f)),
                 undamped_hz(tf.poles))


# ------------------------------------------------------------------ Bode plots

def bode_figure(title, f, curves, marks=()):
    """A matplotlib figure: |G| in dB on one axis per unit, phase below, log f with SI
    prefixes; `curves` are (label, unit, H), `marks` (label, Hz) vertical lines."""
    from matplotlib.ticker import EngFormatter, LogLocator, MaxNLocator, NullFormatter

    from ..report.plotting import _pyplot, pretty_unit, wrap

    f = np.atleast_1d(np.asarray(f, float))
    units = list(dict.fromkeys(u for _, u, _ in curves))
    n = len(units)
    fig, axes = _pyplot().subplots(n + 1, 1, sharex=True, figsize=(8, 1.6 + 2.2 * (n + 1)),
                                   squeeze=False, layout="constrained")
    axes = axes[:, 0]
    style = {"marker": "o"} if f.size == 1 else {}
    for i, (label, unit, H) in enumerate(curves):
        H = np.where(np.isfinite(H), H, np.nan)
        mag = np.abs(H)
        with np.errstate(divide="ignore", invalid="ignore"):
            db = np.where(mag > 0, 20 * np.log10(np.where(mag > 0, mag, 1)), np.nan)
        axes[units.index(unit)].plot(f, db, color=f"C{i}", label=label, **style)
        axes[-1].plot(f, np.degrees(np.unwrap(np.angle(H))), color=f"C{i}", label=label, **style)
    hz = EngFormatter(unit="Hz")
    y0, y1 = axes[0].get_ylim()
    top = [ln for ln in axes[0].get_lines() if len(ln.get_xdata()) > 1]
    for label, fm in marks:
        for ax in axes:
            ax.axvline(fm, color="0.5", ls="--", lw=0.8)
        high = any(np.interp(np.log(fm), np.log(ln.get_xdata()), ln.get_ydata()) > (y0 + y1) / 2
                   for ln in top)
        axes[0].annotate(f"{label} ({hz(fm)})", (fm, 0.03 if high else 0.97),   # away from the curves
                         xycoords=("data", "axes fraction"), xytext=(2, 0), textcoords="offset points",
                         fontsize=7, ha="left", va="bottom" if high else "top", rotation=90, color="0.35")
    for ax, unit in zip(axes, units):
        ax.set_ylabel(f"|G| [dB re 1{'' if unit == '1' else ' ' + pretty_unit(unit)}]")
        ax.legend(fontsize=8, loc="best")
    axes[-1].set_ylabel("phase [deg]")
    axes[-1].set_xlabel("frequency")
    ax = axes[-1]
    ax.set_xscale("log")
    if f.size == 1:
        ax.set_xlim(f[0] / 2, f[0] * 2)
    lo, hi = ax.get_xlim() if f.size == 1 else (f[0], f[-1])
    if hi / lo < 10:                 # under a decade: evenly spaced round ticks
        ax.xaxis.set_major_locator(MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))
    elif hi / lo < 1000:
        ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_major_formatter(hz)
    ax.xaxis.set_minor_formatter(NullFormatter())
    for a in axes:
        a.grid(True, which="both", alpha=0.3)
    fig.suptitle(wrap(title, 10, 7.6), fontsize=10)
    return fig


def plot_bode(path, title, f, curves, marks=()) -> str:
    """Write `bode_figure` (PNG, PDF or SVG by the suffix); the path written."""
    from ..report.plotting import image_format, save

    image_format(path)   # a bad suffix is refused before drawing
    return save(bode_figure(title, f, curves, marks), path)
