"""Bode plots of frequency responses (the ac analysis, `netsim tf --plot`): |G| in dB on one
axis per unit, the phase below, log frequency with SI prefixes, excitation frequencies and
resonances marked. The responses themselves come from netsim.analysis.responses.
"""
from __future__ import annotations

import numpy as np


def bode_figure(title, f, curves, marks=()):
    """A matplotlib figure: |G| in dB on one axis per unit, phase below, log f with SI
    prefixes; `curves` are (label, unit, H), `marks` (label, Hz) vertical lines."""
    from matplotlib.ticker import EngFormatter, LogLocator, MaxNLocator, NullFormatter

    from .plotting import pretty_unit, pyplot as _pyplot, wrap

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
    from .plotting import image_format, save

    image_format(path)   # a bad suffix is refused before drawing
    return save(bode_figure(title, f, curves, marks), path)
