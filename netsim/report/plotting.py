"""Plots with matplotlib (imported only when a plot is asked for): PNG, PDF or SVG by the
file's suffix, SI prefixes on the axes (2 mA, 5 ms, 1.2 kN), laid out so no text is cut."""
from __future__ import annotations

import os

from ..errors import InputError
from ..model.results import atomic_write

FORMATS = ("png", "pdf", "svg")   # what matplotlib writes without extra packages
# no creation date in PDF and SVG: the same plot gives the same bytes
_METADATA = {"pdf": {"CreationDate": None}, "svg": {"Date": None}}


def pyplot():
    """matplotlib.pyplot on the Agg backend (files only, no display), imported when first asked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def image_format(path) -> str:
    """The format of an image file from its suffix: png, pdf or svg (no suffix: png).

    Any other suffix is an input error that names it and the supported ones, raised
    before anything is drawn or written.
    """
    path = os.fspath(path)
    ext = os.path.splitext(path)[1]
    if not ext:
        return "png"
    fmt = ext[1:].lower()
    if fmt not in FORMATS:
        raise InputError(f"{path}: unknown image suffix '{ext}'; netsim writes "
                         + ", ".join(f".{f}" for f in FORMATS[:-1]) + f" and .{FORMATS[-1]}")
    return fmt


def save(fig, path, dpi: int = 110) -> str:
    """Write a figure in the format of `path`'s suffix through a temporary file, then close it."""
    try:
        fmt = image_format(path)
        return atomic_write(path, lambda fh: fig.savefig(fh, format=fmt, dpi=dpi,
                                                         metadata=_METADATA.get(fmt)), mode="wb")
    finally:
        pyplot().close(fig)


def pretty_unit(unit: str) -> str:
    """An ASCII unit as printed on an axis: ``m/s^2`` -> ``m/s²``, ``N*s/m`` -> ``N·s/m``."""
    sup = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")
    out, i = [], 0
    while i < len(unit):
        c = unit[i]
        if c == "^":
            j = i + 1
            while j < len(unit) and (unit[j].isdigit() or (unit[j] == "-" and j == i + 1)):
                j += 1
            out.append(unit[i + 1:j].translate(sup))
            i = j
            continue
        out.append("·" if c == "*" else c)
        i += 1
    return "".join(out).replace("ohm", "Ω")


def _si_formatter(unit: str):
    """An EngFormatter that gives every tick of an axis one SI prefix (0 mm, 20 mm, 40 mm;
    500 ms, 1000 ms rather than 500 ms, 1 s) with just enough decimals to tell them apart."""
    import math

    from matplotlib.ticker import EngFormatter

    class SIFormatter(EngFormatter):
        def set_locs(self, locs):
            locs = list(locs)
            lo, hi = sorted(self.axis.get_view_interval()) if self.axis is not None else (-math.inf, math.inf)
            shown = [v for v in locs if lo <= v <= hi] or locs
            big = max((abs(v) for v in shown), default=0.0)
            exp = 3 * math.floor(math.log10(big) / 3) if big > 0 else 0
            self._exp = min(max(exp, min(self.ENG_PREFIXES)), max(self.ENG_PREFIXES))
            steps = [abs(b - a) for a, b in zip(locs, locs[1:]) if b != a]
            step = min(steps) / 10.0 ** self._exp if steps else 1.0
            self._decimals = next((d for d in range(13)                # 0.25 needs 2, 0.5 one
                                   if abs(step * 10 ** d - round(step * 10 ** d)) < 1e-6 * step * 10 ** d), 12)

        def get_offset(self):
            return ""

        def __call__(self, x, pos=None):
            if not hasattr(self, "_exp"):
                return super().__call__(x, pos)
            v = x / 10.0 ** self._exp
            text = f"{v:.{self._decimals}f}"
            if float(text) == 0:
                text = f"{0:.{self._decimals}f}"   # no "-0"
            prefix = self.ENG_PREFIXES[self._exp]
            return self.fix_minus(f"{text}{self.sep}{prefix}{self.unit}".rstrip())

    return SIFormatter(unit=unit)


def si_axis(axis, unit: str) -> None:
    """Tick labels with an SI prefix and the unit (an EngFormatter): ``2 mA``, ``5 ms``."""
    axis.set_major_formatter(_si_formatter(pretty_unit(unit)))


def text_width(text: str, fontsize: float) -> float:
    """Width of one line of text in points (matplotlib's own font metrics, unhinted)."""
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextToPath

    w, _, _ = TextToPath().get_text_width_height_descent(text, FontProperties(size=fontsize),
                                                         ismath=False)
    return float(w)


def wrap(text: str, fontsize: float, width_in: float) -> str:
    """`text` with its lines broken between words to fit `width_in` inches."""
    limit = width_in * 72.0
    out = []
    for para in str(text).split("\n"):
        line = ""
        for word in para.split(" "):
            cand = f"{line} {word}" if line else word
            if line and text_width(cand, fontsize) > limit:
                out.append(line)
                line = word
            else:
                line = cand
        out.append(line)
    return "\n".join(out)


def transient_figure(res):
    """One time series per probe, stacked with a shared time axis, SI prefixes on the axes."""
    plt = pyplot()
    n = len(res.probes)
    width = 8.0
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(width, 1.0 + 1.6 * n), squeeze=False,
                             layout="constrained")
    for ax, p, u, v in zip(axes[:, 0], res.probes, res.units, res.values):
        ax.plot(res.t, v, lw=1.2)
        ax.set_ylabel(p)                # the unit is on every tick: 2 mA
        si_axis(ax.yaxis, u)
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("t")
    si_axis(axes[-1, 0].xaxis, "s")
    if res.title:
        fig.suptitle(wrap(res.title, 12, width - 0.4))
    return fig


def plot_transient(res, path) -> str:
    """Write the time plot of a transient result, one panel per probe.

    Parameters
    ----------
    res : netsim.model.results.TransientResult
    path : str or os.PathLike
        PNG, PDF or SVG by its suffix (another suffix: InputError, before drawing).

    Returns
    -------
    str
        The path written (atomically: a temporary file renamed).
    """
    image_format(path)   # refuse a bad suffix before drawing
    return save(transient_figure(res), path)
