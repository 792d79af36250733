"""Rich display of netsim's objects in Jupyter and IPython (the top floor, beside the API).

The classes live low (`netsim.model.network.Network`, `netsim.model.results.TransientResult`,
`netsim.analysis.transfer.TransferFunction`, `netsim.analysis.symbolic.SymbolicTF`,
`netsim.analogies.compare.Comparison`) and their drawings in `netsim.report`, so they get no
``_repr_*_`` methods (those would import a floor above their own): this module registers
IPython display formatters for them by name (``for_type_by_name``: nothing is imported
until an object is shown). A ``Network`` shows its drawing (SVG); a ``TransientResult`` the
table of ``netsim run`` with its plot (HTML; the plot alone as PNG); a ``TransferFunction``
G(s) (LaTeX; in HTML with its poles, zeros, DC gain and Bode plot; the plot alone as PNG); a
``SymbolicTF`` G(s) in the netlist's parameter names (LaTeX); a ``Comparison`` its table, ok
per pair, with the overlay plot, the paper's Fig. 7 (HTML). Each also gets a short
``text/plain`` (their dataclass reprs hold whole arrays). A frontend shows the richest MIME
type of an output only (HTML before LaTeX, SVG, PNG): so the HTML forms carry their plots.

``import netsim`` calls `activate` when IPython is loaded; ``%load_ext netsim.notebook``
registers by hand. Nothing heavy is imported here: the forms import matplotlib and the
report functions when first called.
"""
from __future__ import annotations

import base64
import contextlib
import functools
import html
import io
import os
import sys
import tempfile

from .errors import InputError, SimulationError
from .report.freq_text import latex_poly, latex_sum  # light: math and the text tables

MAX_DRAWN = 150        # elements: a larger network is not drawn (a drawing that size is unreadable)
MAX_PLOTTED = 12       # probes or pairs plotted (the tables list every one)
DPI = 80               # of the PNG plots (8 inches wide: 640 pixels)
_NOT_SHOWN = (InputError, SimulationError)   # a form that cannot be made is left out, not a traceback


# ------------------------------------------------------------------ helpers
INLINE = ("inline", "module://matplotlib_inline.backend_inline")   # Jupyter's own backend


@contextlib.contextmanager
def _backend_kept():
    """Restore the session's matplotlib backend after netsim's plots, which switch it to Agg
    (`netsim.report.plotting.pyplot`): in a notebook the user's own figures would no longer
    show. Jupyter's inline backend is set up again as ``%matplotlib inline`` does (only that
    installs its hook that shows the figures at the end of a cell)."""
    import matplotlib

    before = matplotlib.get_backend()
    try:
        yield
    finally:
        if matplotlib.get_backend() != before:
            ip = _shell()
            if before in INLINE and ip is not None and hasattr(ip, "enable_matplotlib"):
                ip.enable_matplotlib("inline")
            else:
                matplotlib.use(before)


def _shell():
    """The running IPython shell, or None."""
    ipython = sys.modules.get("IPython")
    return ipython.get_ipython() if ipython is not None else None


# {kind: (weak reference to an object, the PNG its HTML form just drew)}: IPython asks the forms
# in turn, text/html before image/png, and the PNG form takes that plot instead of redrawing it.
_LAST: dict = {}


def _drawn_for_html(kind: str, obj, png: bytes) -> bytes:
    """Hold the PNG an HTML form drew of `obj` for its PNG form; return it."""
    import weakref

    _LAST[kind] = (weakref.ref(obj), png)
    return png


def _plot_once(kind: str, obj, make) -> bytes:
    """The PNG the HTML form just drew of this same object, else ``make(obj)``."""
    held = _LAST.pop(kind, None)
    if held is not None and held[0]() is obj:
        return held[1]
    return make(obj)


def _png(fig) -> bytes:
    """A matplotlib figure as PNG bytes; the figure is closed."""
    from .report.plotting import pyplot

    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=DPI)
    finally:
        pyplot().close(fig)
    return buf.getvalue()


def _img(png: bytes, alt: str) -> str:
    """An HTML <img> of PNG bytes (a data URL)."""
    data = base64.b64encode(png).decode("ascii")
    return f'<img src="data:image/png;base64,{data}" alt="{html.escape(alt)}"/>'


def _via_file(write, suffix: str, mode: str = "rb"):
    """The content of the file that ``write(path)`` (a report function) writes."""
    with tempfile.TemporaryDirectory(prefix="netsim-nb-") as tmp:
        path = os.path.join(tmp, "out" + suffix)
        write(path)
        with open(path, mode, **({} if "b" in mode else {"encoding": "utf-8"})) as fh:
            return fh.read()


def _table(header, rows, caption: str = "") -> str:
    """An HTML table; every cell escaped; numbers right-aligned."""
    cap = f"<caption style='text-align:left'>{html.escape(caption)}</caption>" if caption else ""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(
        f"<td style='text-align:{'left' if j == 0 else 'right'}'>{html.escape(str(c))}</td>"
        for j, c in enumerate(r)) + "</tr>" for r in rows)
    return f"<table class='netsim'>{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


# ------------------------------------------------------------------ Network

def network_text(net) -> str:
    """One paragraph: name, title, elements, nodes, probes and analyses."""
    doms = ", ".join(sorted(set(net.node_domain.values())))
    return (f"Network {net.name!r}: {net.title}\n  {len(net.elements)} elements, {len(net.nodes)}"
            f" nodes ({doms}); probes: {', '.join(p.text for p in net.probes) or 'none'};"
            f" analyses: {', '.join(net.analyses) or 'none'}")


def network_svg(net) -> str | None:
    """The network's drawing (`netsim draw`'s, without its `analog_of` network) as SVG text,
    from ``<svg`` on; None above MAX_DRAWN elements."""
    if len(net.elements) > MAX_DRAWN:
        return None
    from .report.draw import draw_file

    svg = _via_file(lambda p: draw_file(net, p, with_source=False), ".svg", "r")
    return svg[svg.index("<svg"):]


# ------------------------------------------------------------------ TransientResult

def result_text(res) -> str:
    """The heading line and the table that `netsim run` prints."""
    return f"{res.title or res.name}: transient, {len(res.t)} points\n{res.table()}"


def _plotted(res):
    """The result with at most MAX_PLOTTED probes (a copy when it has more)."""
    import dataclasses

    k = MAX_PLOTTED
    return res if len(res.probes) <= k else dataclasses.replace(
        res, probes=res.probes[:k], units=res.units[:k], values=res.values[:k])


def result_png(res) -> bytes:
    """The time plot of a transient result (one panel per probe, the first MAX_PLOTTED)."""
    from .report.plotting import transient_figure

    return _png(transient_figure(_plotted(res)))


def result_html(res) -> str:
    """The summary table (caption: title, points, end time) and the plot beneath it."""
    t_end = f"{float(res.t[-1]):.6g} s" if len(res.t) else "no samples"
    cap = f"{res.title or res.name}: transient, {len(res.t)} points to {t_end}"
    rows = [(p, s["unit"], *(f"{s[k]:.6g}" for k in ("rms", "min", "max", "mean")))   # as netsim run
            for p, s in res.stats().items()]
    parts = [_table(("probe", "unit", "RMS", "min", "max", "mean"), rows, cap)]
    if res.events or res.initial_modes:
        counts = ", ".join(f"{k}: {v}" for k, v in res.event_counts().items())
        parts.append(f"<p>{len(res.events)} mode change(s) ({html.escape(counts)})</p>")
    if len(res.probes) > MAX_PLOTTED:
        parts.append(f"<p>plotted: the first {MAX_PLOTTED} of {len(res.probes)} probes</p>")
    if len(res.t):
        parts.append(_img(_drawn_for_html("result", res, result_png(res)), f"time plot of {res.name}"))
    return "\n".join(parts)


# ------------------------------------------------------------------ transfer functions

def _name(text: str) -> str:
    """A probe or source name as upright LaTeX text (``\\mathrm{v(body)}``)."""
    safe = text.replace("\\", "").replace("_", "\\_").replace("{", "").replace("}", "")
    return f"\\mathrm{{{safe}}}"


def tf_latex(tf) -> str:
    """``$$G(s) = \\frac{OUTPUT}{INPUT} = \\frac{num}{den}$$`` (10 significant digits)."""
    ratio = f"\\frac{{{_name(tf.output or 'y')}}}{{{_name(tf.input_label or tf.input or 'u')}}}"
    return f"$$G(s) = {ratio} = \\frac{{{latex_poly(tf.num)}}}{{{latex_poly(tf.den)}}}$$"


def _roots(roots) -> str:
    """Roots as text, 5 significant digits, ``-6.9529 (×2)`` for repeated ones."""
    import itertools

    texts = [f"{r.real:.5g}" if r.imag == 0 else f"{r.real:.5g} {'+' if r.imag > 0 else '-'}"
             f" {abs(r.imag):.5g}j" for r in roots]
    groups = [(t, len(list(g))) for t, g in itertools.groupby(texts)]
    return ", ".join(t if n == 1 else f"{t} (×{n})" for t, n in groups) or "none"


def tf_text(tf) -> str:
    """G(s) as `netsim tf` writes it, then poles, zeros and the DC gain."""
    return (f"{tf}\n  poles: {_roots(tf.poles)} 1/s\n  zeros: {_roots(tf.zeros)} 1/s\n"
            f"  DC gain: {tf.dc_gain:.6g} [{tf.unit}]")


def _bode_data(tf):
    """(f, curves, marks) of a Bode plot of `tf`: a decade beyond its poles and zeros, its
    resonances marked (the excitation frequencies need the network: `netsim tf --plot`)."""
    import math

    import numpy as np

    from .analysis.responses import BODE_POINTS, frequency_range, resonances

    lo, hi = frequency_range(tf)
    f = np.geomspace(lo, hi, BODE_POINTS)
    marks = []
    if tf.is_proper and not tf.is_zero:
        marks = [("peak ∞" if g == math.inf else f"peak {g:.4g}", fr) for fr, g in resonances(tf, (lo, hi))]
    return f, [(tf.output, tf.unit, tf.freqresp(f))], marks


def tf_png(tf) -> bytes:
    """The Bode plot of a transfer function (`netsim.report.freq_plots.bode_figure`)."""
    from .report.freq_plots import bode_figure

    f, curves, marks = _bode_data(tf)
    return _png(bode_figure(tf.describe(), f, curves, marks))


def tf_html(tf) -> str:
    """G(s) for MathJax, poles, zeros and DC gain, and the Bode plot."""
    rows = [("poles [1/s]", _roots(tf.poles)), ("zeros [1/s]", _roots(tf.zeros)),
            ("DC gain", f"{tf.dc_gain:.6g} [{tf.unit}]")]
    if tf.cancelled:
        rows.append(("cancelled pole-zero pairs", _roots(tf.cancelled)))
    return "\n".join([f"<div>{html.escape(tf_latex(tf))}</div>", _table(("", ""), rows),
                      _img(_drawn_for_html("tf", tf, tf_png(tf)), f"Bode plot of {tf.describe()}")])


def symbolic_latex(st) -> str:
    """``G(s) = \\frac{OUTPUT}{INPUT} = \\frac{num}{den}`` in the netlist's parameter names,
    powers of s descending, each coefficient expanded (as `netsim tf --symbolic` prints)."""
    import sympy as sp

    def poly(expr):
        p = sp.Poly(expr, st.s)
        terms = []
        for i, c in enumerate(p.all_coeffs()):
            c = sp.expand(c)
            neg = c.could_extract_minus_sign()
            c = -c if neg else c
            cs = f"\\left({sp.latex(c)}\\right)" if isinstance(c, sp.Add) else sp.latex(c)
            terms.append((p.degree() - i, neg, cs, c == 1))
        return latex_sum(t for t, c in zip(terms, p.all_coeffs()) if c != 0)

    ratio = f"\\frac{{{_name(st.output or 'y')}}}{{{_name(st.input_label or 'u')}}}"
    return f"$$G(s) = {ratio} = \\frac{{{poly(st.num)}}}{{{poly(st.den)}}}$$"


def symbolic_text(st) -> str:
    """G(s) as `netsim tf --symbolic` prints it."""
    return f"G(s) = {st.output} / {st.input_label}:\n{st.text()}"


# ------------------------------------------------------------------ Comparison

def comparison_text(cmp) -> str:
    """The table of `netsim compare` and its verdict."""
    verdict = "every pair agrees" if cmp.ok else "some pairs differ"
    return f"{cmp.a_name} vs {cmp.b_name} (tol {cmp.tol:g}): {verdict}\n{cmp.table()}"


def comparison_png(cmp) -> bytes:
    """The overlay plot of `netsim compare --plot` (the paper's Fig. 7), first MAX_PLOTTED pairs."""
    import dataclasses

    from .report.compare_plot import plot_comparison

    k = MAX_PLOTTED
    part = cmp if len(cmp.pairs) <= k else dataclasses.replace(
        cmp, pairs=cmp.pairs[:k], a_values=cmp.a_values[:k], b_values=cmp.b_values[:k], units=cmp.units[:k])
    return _via_file(lambda p: plot_comparison(part, p), ".png")


def comparison_html(cmp) -> str:
    """The table (ok per pair; caption: A vs B, tolerance, verdict), notes, the overlay plot."""
    verdict = "every pair agrees" if cmp.ok else "some pairs differ"
    cap = f"{cmp.a_name} vs {cmp.b_name}: max |A−B| ≤ {cmp.tol:g} × RMS A — {verdict}"
    head = ("pair", "RMS A", "RMS B scaled", "max |A−B|", "rel diff", "ok")
    rows = [(f"{p.a} ↔ {p.b}", f"{p.rms_a:.6g}", f"{p.rms_b:.6g}", f"{p.max_abs_diff:.3g}",
             f"{p.rel_diff:.3g}", "ok" if p.ok else "NO") for p in cmp.pairs]   # as netsim compare
    parts = [_table(head, rows, cap)]
    if cmp.unpaired:
        parts.append(f"<p>unpaired probes of A: {html.escape(', '.join(map(str, cmp.unpaired)))}</p>")
    for w in cmp.unit_warnings:
        parts.append(f"<p>warning: {html.escape(str(w))}</p>")
    if cmp.pairs and len(cmp.t):
        parts.append(_img(comparison_png(cmp), f"{cmp.a_name} vs {cmp.b_name}"))
    return "\n".join(parts)


# ------------------------------------------------------------------ registration

# (module, class name, {MIME type: function}); "text/plain" functions return text
FORMS = (
    ("netsim.model.network", "Network", {"image/svg+xml": network_svg, "text/plain": network_text}),
    ("netsim.model.results", "TransientResult",
     {"text/html": result_html, "image/png": functools.partial(_plot_once, "result", make=result_png), "text/plain": result_text}),
    ("netsim.analysis.transfer", "TransferFunction",
     {"text/latex": tf_latex, "text/html": tf_html, "image/png": functools.partial(_plot_once, "tf", make=tf_png), "text/plain": tf_text}),
    ("netsim.analysis.symbolic", "SymbolicTF", {"text/latex": symbolic_latex, "text/plain": symbolic_text}),
    ("netsim.analogies.compare", "Comparison",
     {"text/html": comparison_html, "text/plain": comparison_text}),
)


def _guarded(fn, plots: bool):
    """`fn` returning None (the form left out) when the object cannot give it (an input or
    simulation error: the text form still shows); any other exception is a bug, raised.
    A form that `plots` keeps the session's matplotlib backend (`_backend_kept`)."""
    def form(obj):
        try:
            with _backend_kept() if plots else contextlib.nullcontext():
                return fn(obj)
        except _NOT_SHOWN:
            return None
    return functools.wraps(fn)(form)


def _pretty(fn):
    """A text function as IPython's pretty printer wants it: ``printer(obj, p, cycle)``."""
    def printer(obj, p, cycle):
        p.text(fn(obj))
    return functools.wraps(fn)(printer)


def register(ip) -> None:
    """Register the formatters of FORMS on an IPython shell (or anything with a
    ``display_formatter``), by type name: the classes are not imported."""
    formatters = ip.display_formatter.formatters
    for module, cls, forms in FORMS:
        for mime, fn in forms.items():
            printer = (_pretty(fn) if mime == "text/plain"
                       else _guarded(fn, plots=mime not in ("text/latex",)))
            formatters[mime].for_type_by_name(module, cls, printer)


def unregister(ip) -> None:
    """Remove the formatters of FORMS again (the ones a class has already been looked up by,
    and the ones still waiting by name)."""
    formatters = ip.display_formatter.formatters
    for module, cls, forms in FORMS:
        for mime in forms:
            f = formatters[mime]
            f.deferred_printers.pop((module, cls), None)
            for typ in [t for t in f.type_printers if (t.__module__, t.__name__) == (module, cls)]:
                f.type_printers.pop(typ)


load_ipython_extension = register      # %load_ext netsim.notebook
unload_ipython_extension = unregister  # %unload_ext netsim.notebook


def activate() -> bool:
    """Register the formatters on the running IPython shell, if there is one (called by
    ``import netsim`` when IPython is loaded); True when registered."""
    ip = _shell()
    if ip is None or not hasattr(ip, "display_formatter"):
        return False
    register(ip)
    return True
