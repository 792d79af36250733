"""A source waveform as the value of a SPICE source: DC, PULSE, SIN or PWL, exactly where
SPICE's shape is netsim's, else a PWL sampled adaptively to a tolerance (`netsim spice`).

netsim's waveforms are right-continuous: at a jump the source already has its new value.
SPICE has no jump: a jump is written as a ramp of `edge` seconds that ends at the jump time.
The deck takes edge = EDGE × its TMAX: ngspice merges breakpoints closer than 5e-5 × TMAX,
and a PWL whose points come closer than that (two points an ulp apart) loses its later
breakpoints (ngspice steps over the PWL's next corners, 7e-5 of peak on a test circuit). The
ramp's cost is a lead of edge/2: (edge/2)/τ of peak on a time constant τ (1e-7 on rc_step).
A pulse with a zero rise or fall is written as the PWL of its corners (ngspice sets no
breakpoint at the fall of a PULSE whose fall is 1e-12 s, and steps over it); a train of more
than PULSE_AS_PWL corners as a PULSE with ramps of `edge` (SPICE's PULSE needs edges, and
replaces 0 by its TSTEP). A PWL's last point before the run's end is repeated at the end
(ngspice sets no breakpoint at a PWL's last point).

Everything else (a crank-slider, a derivative of a waveform, a delayed shape...) is sampled:
points where linear interpolation stays within ``rtol × peak`` of the exact waveform
(`sample`), jumps as above, breakpoints kept.
"""
from __future__ import annotations

import math

import numpy as np

EDGE = 2e-4           # a jump's ramp, as a fraction of ngspice's TMAX (4x its breakpoint merging)
PULSE_AS_PWL = 10_000  # a pulse with a zero edge and at most this many corners is written as a PWL
PER_LINE = 6           # PWL points per line (SPICE's `+` continues a line)
MAX_SAMPLES = 5_000_000   # a sampled PWL longer than this is refused (the deck would be huge)


def num(x: float) -> str:
    """A float with every digit (repr): SPICE reads '1e-06' and '0.001' alike."""
    return repr(float(x))


def _base(w):
    """(shape, gain) under a chain of gains: a `Derived` of derivative 0 (and no delay) is its
    base times its gain; anything else is itself with gain 1."""
    from ..model.waveforms import Derived

    gain = 1.0
    while type(w) is Derived and w.derivative == 0:
        gain *= w.gain
        w = w.base
    return w, gain


def source_value(w, stop: float, rtol: float, edge: float | None = None) -> tuple:
    """The SPICE value text of waveform `w` over 0..stop and a comment (None when exact).

    Parameters
    ----------
    w : netsim.model.waveforms.Waveform
        The source's drive (its waveform, with the type's derivative applied).
    stop : float
        The run's end time (s): a sampled PWL covers 0..stop.
    rtol : float
        A sampled PWL stays within rtol × the waveform's peak of it.
    edge : float, optional
        The ramp a jump is written as, ending at the jump (s; default EDGE × stop / 1000).

    Returns
    -------
    (str, str or None)
        The value (``DC 5.0``, ``PULSE(...)``, ``SIN(...)``, ``PWL(...)``) and, when the
        waveform is written only approximately, a comment that says how.
    """
    from ..model import waveforms as wf

    edge = EDGE * stop / 1000 if edge is None else float(edge)
    base, g = _base(w)
    kind = type(base)
    if kind is wf.Constant:
        return f"DC {num(g * base.value)}", None
    if kind is wf.Step:
        if base.at <= 0.0:
            return f"DC {num(g * base.value)}", None
        return _pwl_text([0.0, base.at, base.at], [g * base.initial, g * base.initial, g * base.value],
                         stop, edge), None
    if kind is wf.Sine:
        return _sine(base, g), None
    if kind is wf.Pulse and base.rise > 0.0 and base.fall > 0.0:
        return _pulse(base, g, stop, edge)
    if kind is wf.Pulse and base.count_breakpoints(stop) <= PULSE_AS_PWL:
        t, v = sample(w, stop, rtol)
        return _pwl_text(t.tolist(), v.tolist(), stop, edge), (
            f"a pulse with a zero edge written as a PWL of its {len(t)} corners (exact;"
            " SPICE's PULSE needs edges, and ngspice steps over a fall of 1e-12 s)")
    if kind is wf.Pulse:
        return _pulse(base, g, stop, edge)
    if kind in (wf.PWL, wf.Table):
        return _pwl_text(base.times.tolist(), (g * base.values).tolist(), stop, edge), None
    t, v = sample(w, stop, rtol)
    return _pwl_text(t.tolist(), v.tolist(), stop, edge), (
        f"{describe(w)} sampled as a PWL of {len(t)} points: linear interpolation within"
        f" rtol {rtol:g} x its peak of the exact waveform")


def describe(w) -> str:
    """A short name of a waveform for a comment: 'crank_slider', 'derivative 1 of crank_slider'."""
    from ..model.waveforms import Derived

    if isinstance(w, Derived):
        inner = describe(w.base)
        if getattr(w, "delay", None) is not None and type(w).__name__ == "Delayed":
            return f"{inner} delayed by {w.delay:g} s"
        parts = [f"derivative {w.derivative} of {inner}" if w.derivative else inner]
        if w.gain != 1.0:
            parts.append(f"times {w.gain:g}")
        return " ".join(parts)
    return {"CrankSlider": "crank_slider"}.get(type(w).__name__, type(w).__name__.lower())


def _sine(s, g) -> str:
    """SIN(VO VA FREQ TD THETA PHASE): ngspice holds VO + VA·sin(PHASE) before TD, as netsim."""
    return (f"SIN({num(g * s.offset)} {num(g * s.amplitude)} {num(s.frequency)} {num(s.delay)}"
            f" 0 {num(math.degrees(s.phase))})")


def _pulse(p, g, stop, eps) -> tuple:
    """PULSE(V1 V2 TD TR TF PW PER); a zero edge becomes a ramp of `eps` ending at the
    corner (the delay or the width shortened by it); an infinite width or period one beyond
    the run."""
    td, tr, tf, pw = p.delay, p.rise, p.fall, p.width
    notes = []
    if tr == 0.0:
        td, tr = td - eps, eps
        notes.append("rise")
    if tf == 0.0 and math.isfinite(pw):
        pw, tf = pw - eps, eps
        notes.append("fall")
    elif tf == 0.0:
        tf = eps
    far = 2.0 * (stop + abs(td) + tr + tf) + 1.0
    if not math.isfinite(pw):
        pw = far
    per = p.period if math.isfinite(p.period) else pw + far
    text = (f"PULSE({num(g * p.low)} {num(g * p.high)} {num(td)} {num(tr)} {num(tf)} {num(pw)}"
            f" {num(per)})")
    note = (f"zero {' and '.join(notes)} written as a {eps:.3g} s ramp ending at the corner"
            if notes else None)
    return text, note


def _pwl_text(times, values, stop: float | None = None, edge: float = 0.0) -> str:
    """PWL(t1 v1 t2 v2 ...) from points whose times do not decrease: two equal times (a jump,
    the later value from that time on) become a ramp of `edge` ending at the jump (shorter
    when the point before is nearer; an ulp at least); points before 0 are replaced by
    the value at 0; a last point before `stop` gets the last value repeated at stop after it
    (ngspice sets no breakpoint at a PWL's last point, and steps over that corner)."""
    t = [float(x) for x in times]
    v = [float(x) for x in values]
    if stop is not None and t and t[-1] < stop:
        t.append(float(stop))
        v.append(v[-1])
    if t and t[0] < 0.0:
        v0 = float(np.interp(0.0, t, v, left=v[0]))
        keep = [k for k in range(len(t)) if t[k] > 0.0]
        t, v = [0.0] + [t[k] for k in keep], [v0] + [v[k] for k in keep]
    while len(t) > 1 and t[0] == t[1] == 0.0:     # a jump at 0: the later value from 0 on
        del t[0], v[0]
    for k in range(len(t) - 1, 0, -1):
        if t[k - 1] >= t[k]:
            before = t[k - 2] if k >= 2 else 0.0
            t[k - 1] = max(t[k] - edge, 0.5 * (before + t[k]))
            if not t[k - 1] < t[k]:
                t[k - 1] = math.nextafter(t[k], -math.inf)
    out, last = [], -math.inf
    for a, b in zip(t, v):
        if a <= last:     # a run of equal times: keep the first and the last
            continue
        out.append(f"{num(a)} {num(b)}")
        last = a
    rows = [" ".join(out[k:k + PER_LINE]) for k in range(0, len(out), PER_LINE)]
    return "PWL(" + "\n+ ".join(rows) + ")"


def _peak(w, stop, grid=20001) -> float:
    t = np.linspace(0.0, stop, grid)
    return float(np.abs(w(t)).max())


def sample(w, stop: float, rtol: float, peak: float | None = None):
    """Points (t, v) on 0..stop whose linear interpolation is within rtol × peak of `w`.

    Each interval between breakpoints is bisected until the chord is within half the
    tolerance at its quarter points and midpoint (the chord's error of a smooth waveform is
    largest near the middle); at a breakpoint with a jump the left limit and the right value
    are both kept (written as a short ramp by `_pwl_text`).

    Returns
    -------
    (ndarray, ndarray)
        Times (not decreasing; a jump's time twice) and values.

    Raises
    ------
    ValueError
        More than MAX_SAMPLES points would be needed.
    """
    peak = _peak(w, stop) if peak is None else peak
    tol = 0.5 * rtol * (peak if peak > 0 else 1.0)
    cuts = [0.0] + [b for b in w.breakpoints(stop) if 0.0 < b < stop] + [stop]
    ts, vs = [], []
    for a, b in zip(cuts, cuts[1:]):
        t = _refine(w, a, b, tol)
        v = np.asarray(w(t), dtype=float)
        v[-1] = w(b, left=True)
        if ts and v[0] == vs[-1][-1]:
            t, v = t[1:], v[1:]
        ts.append(t)
        vs.append(v)
        if sum(x.size for x in ts) > MAX_SAMPLES:
            raise ValueError(f"more than {MAX_SAMPLES} points are needed to sample it within"
                             f" rtol {rtol:g}")
    return np.concatenate(ts), np.concatenate(vs)


def _refine(w, a, b, tol):
    """Times a = t0 < ... = b on [a, b] with every chord within tol (see `sample`)."""
    edges = np.array([a, b])
    while True:
        lo, hi = edges[:-1], edges[1:]
        h = hi - lo
        ya = np.asarray(w(lo), dtype=float)
        yb = np.asarray(w(hi, left=True), dtype=float)   # the left limit at a corner
        bad = np.zeros(lo.size, dtype=bool)
        for f in (0.25, 0.5, 0.75):
            chord = ya + f * (yb - ya)
            bad |= np.abs(np.asarray(w(lo + f * h), dtype=float) - chord) > tol
        bad &= h > 4.0 * np.spacing(np.maximum(abs(lo), abs(hi)))
        if not bad.any():
            return edges
        mids = 0.5 * (lo[bad] + hi[bad])
        edges = np.sort(np.concatenate([edges, mids]))
        if edges.size > MAX_SAMPLES:
            raise ValueError(f"more than {MAX_SAMPLES} points are needed to sample it within"
                             f" the tolerance {tol:g}")
