"""The plot of `netsim compare --plot`: two netlists' paired probes overlaid, the paper's Fig. 7.

The comparison itself (`netsim.analogies.compare.compare`) is computed below this floor; this
module only draws it. matplotlib is imported when a plot is asked for.
"""
from __future__ import annotations

from .plotting import image_format, pyplot, save, si_axis, wrap   # light: matplotlib inside


def plot_comparison(cmp, path, title: str = "") -> str:
    """The paper's Fig. 7: each pair overlaid (A solid, B dashed), the difference beneath.

    Parameters
    ----------
    cmp : netsim.analogies.compare.Comparison
        What `compare` returned: the pairs, A's and B's values (B in A's units), the units.
    path : str or os.PathLike
        The image to write; PNG, PDF or SVG by its suffix (another suffix: InputError, raised
        before anything is drawn).
    title : str, optional
        The figure's title (default ``"A vs B"``), wrapped to the figure's width.

    Returns
    -------
    str
        The path written.
    """
    image_format(path)   # refuse a bad suffix before drawing
    plt = pyplot()
    n = len(cmp.pairs)
    width = 8.0
    fig, axes = plt.subplots(2 * n, 1, sharex=True, figsize=(width, 0.8 + 2.4 * n), squeeze=False,
                             gridspec_kw={"height_ratios": [3, 1] * n}, layout="constrained")
    for i, (p, a, b, u) in enumerate(zip(cmp.pairs, cmp.a_values, cmp.b_values, cmp.units)):
        top, bot = axes[2 * i, 0], axes[2 * i + 1, 0]
        top.plot(cmp.t, a, "-", lw=1.6, label=f"{cmp.a_name}: {p.a}")
        top.plot(cmp.t, b, "--", lw=1.4, label=f"{cmp.b_name}: {p.b}" + (f" × {p.factor:g}" if p.factor != 1 else ""))
        top.set_ylabel(p.a)
        si_axis(top.yaxis, u)
        top.legend(loc="upper right", fontsize=7)
        top.grid(True, alpha=0.3)
        bot.plot(cmp.t, a - b, "-", lw=1.0, color="tab:red")
        bot.set_ylabel("A − B", fontsize=8)
        si_axis(bot.yaxis, u)
        bot.tick_params(axis="y", labelsize=7)
        bot.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("t")
    si_axis(axes[-1, 0].xaxis, "s")
    fig.suptitle(wrap(title or f"{cmp.a_name} vs {cmp.b_name}", 10, width - 0.4), fontsize=10)
    return save(fig, path)
