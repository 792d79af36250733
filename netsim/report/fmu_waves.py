"""Source waveforms as C for an FMU (`netsim fmu`): each drive compiled to a C function of
time, exactly where netsim's shape has a closed form, else a PWL sampled to a tolerance.

Every shape of `netsim.model.waveforms` has a closed form, and so has C: constant, step,
sine, pulse, pwl, table, crank-slider (its derivatives of any order by the same Taylor jets
as netsim's), a derivative or gain of one (`Derived`) and a delay (`Delayed`). The C mirrors
netsim's arithmetic (the same float expressions), so the FMU's input is netsim's input. A
shape the generator does not know is sampled as a PWL within ``rtol × peak``
(`netsim.report.spice_waves.sample`, as for SPICE) and the C says so in a comment.

Pieces and events. A C waveform takes two times: ``t``, where it is evaluated, and ``ts``,
the time that chooses its piece (which segment of a PWL, which phase of a pulse). The FMU
sets ``ts`` at each event (its time events are the waveforms' breakpoints) and keeps it
while the solver integrates, so a solver that steps past a corner before the event is
handled (CVode does, then interpolates back) sees the piece it is on continued smoothly,
not the jump; after the event the next piece is chosen. At ``t = ts`` the value is netsim's
right-continuous one. A sampled PWL's own points are not events (only its waveform's
breakpoints are): it chooses its piece at ``t``.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError

MAX_JET = 16          # highest derivative of a crank-slider the C jet computes
MAX_POINTS = 2_000_000   # PWL points (given or sampled) an FMU may carry

HELPERS = r"""
/* ---- netsim's waveform arithmetic (netsim.model.waveforms), in C ----------------- */
static double ns_lerp(double v0, double v1, double w) {
    double d = v1 - v0;                       /* exact at both ends and when v0 == v1 */
    return w < 0.5 ? v0 + d * w : v1 - d * (1.0 - w);
}
static double ns_shift(double a, double b, int k) {   /* (a, b, -a, -b)[k % 4] */
    switch (k & 3) { case 0: return a; case 1: return b; case 2: return -a; default: return -b; }
}
static double ns_step(double ts, int order, double value, double at, double initial) {
    if (order) return 0.0;
    return ts >= at ? value : initial;
}
static double ns_sine(double t, double ts, int order, double amp, double freq, double phase,
                      double offset, double delay) {
    double om, arg;
    if (ts < delay) return order == 0 ? offset + amp * sin(phase) : 0.0;
    om = 2.0 * 3.141592653589793 * freq;
    arg = om * (t - delay) + phase;
    if (order == 0) return offset + amp * sin(arg);
    return amp * pow(om, order) * ns_shift(sin(arg), cos(arg), order);
}
static double ns_pulse(double t, double ts, int order, double lo, double hi, double d,
                       double rise, double fall, double width, double p) {
    double s, k, c1, c2, c3;
    int i;
    if (order >= 2) return 0.0;
    if (ts < d) return order == 0 ? lo : 0.0;
    if (isinf(p)) {
        s = d;
    } else {                 /* the period of ts: s_k <= ts < s_k+1, s_k = d + k*p exactly */
        k = floor((ts - d) / p);
        if (k < 0.0) k = 0.0;
        for (i = 0; i < 3; i++) {
            double a = d + k * p, b = d + (k + 1.0) * p;
            k = k - (ts < a) + (ts >= b);
            if (k < 0.0) k = 0.0;
        }
        s = d + k * p;
    }
    c1 = s + rise; c2 = c1 + width; c3 = c2 + fall;
    if (ts < c1) return order == 0 ? ns_lerp(lo, hi, (t - s) / (c1 - s))
                                   : (rise > 0.0 ? (hi - lo) / rise : 0.0);
    if (ts < c2) return order == 0 ? hi : 0.0;
    if (ts < c3) return order == 0 ? ns_lerp(hi, lo, (t - c2) / (c3 - c2))
                                   : (fall > 0.0 ? (lo - hi) / fall : 0.0);
    return order == 0 ? lo : 0.0;
}
static double ns_pwl(double t, double ts, int order, const double *T, const double *V, int n) {
    int lo = 0, hi = n, mid;
    if (order >= 2 || (n == 1 && order == 1)) return 0.0;
    if (n == 1) return V[0];
    while (lo < hi) {        /* lo = how many T <= ts (the later value of a jump wins) */
        mid = lo + (hi - lo) / 2;
        if (T[mid] <= ts) lo = mid + 1; else hi = mid;
    }
    if (lo == 0) return order ? 0.0 : V[0];
    if (lo == n) return order ? 0.0 : V[n - 1];
    if (order == 1) return (V[lo] - V[lo - 1]) / (T[lo] - T[lo - 1]);
    return ns_lerp(V[lo - 1], V[lo], (t - T[lo - 1]) / (T[lo] - T[lo - 1]));
}
static double ns_crank(double t, int order, double R, double l, double w, double phase) {
    /* x = R cos(th) + sqrt(l^2 - R^2 sin^2 th), th = w t + phase; the order-th derivative
       from the Taylor jet of sqrt(u), u = l^2 - R^2/2 + (R^2/2) cos 2th */
    double th = w * t + phase, s = sin(th), c = cos(th), u0 = (l - R * s) * (l + R * s);
    double s2, c2, r[NS_JET + 1], fact = 1.0, uk, acc, sum;
    int k, j;
    if (order == 0) return R * c + sqrt(u0);
    s2 = sin(2.0 * th); c2 = cos(2.0 * th);
    r[0] = sqrt(u0);
    for (k = 1; k <= order; k++) {
        fact *= k;
        uk = 0.5 * R * R * pow(2.0, k) * ns_shift(c2, -s2, k) / fact;
        sum = 0.0;
        for (j = 1; j < k; j++) sum += r[j] * r[k - j];
        acc = uk - sum;
        r[k] = acc / (2.0 * r[0]);
    }
    return fact * (R * ns_shift(c, -s, order) / fact + r[order]) * pow(w, order);
}
static int ns_find(const double *T, int n, double t) {   /* index of t in T, or -1 */
    int lo = 0, hi = n, mid;
    while (lo < hi) {
        mid = lo + (hi - lo) / 2;
        if (T[mid] < t) lo = mid + 1; else hi = mid;
    }
    return lo < n && T[lo] == t ? lo : -1;
}
"""


def num(x: float) -> str:
    """A C double literal with every digit (repr round-trips); infinities as INFINITY."""
    x = float(x)
    if math.isinf(x):
        return "INFINITY" if x > 0 else "(-INFINITY)"
    if math.isnan(x):
        raise ValueError("NaN in a waveform")
    text = repr(x)
    return text if any(c in text for c in ".en") else text + ".0"


def c_array(name: str, values) -> str:
    """``static const double NAME[] = {...};`` eight numbers a line."""
    vals = [num(v) for v in np.asarray(values, float).ravel()] or ["0.0"]
    rows = [", ".join(vals[k:k + 8]) for k in range(0, len(vals), 8)]
    return f"static const double {name}[] = {{\n    " + ",\n    ".join(rows) + "\n};\n"


def c_int_array(name: str, values) -> str:
    """``static const int NAME[] = {...};``"""
    vals = [str(int(v)) for v in np.asarray(values).ravel()] or ["0"]
    rows = [", ".join(vals[k:k + 16]) for k in range(0, len(vals), 16)]
    return f"static const int {name}[] = {{\n    " + ",\n    ".join(rows) + "\n};\n"


class _AtOrder:
    """The `order`-th derivative of a waveform as a waveform (what a sampled input is)."""

    def __init__(self, w, order: int):
        self.w, self.order = w, order

    def __call__(self, t, order=0, left=False):
        return self.w(t, order + self.order, left)

    def breakpoints(self, t_stop):
        return self.w.breakpoints(t_stop)


class CWaves:
    """The C of a model's drives: one function ``ns_in_J(t, ts)`` per input.

    Parameters
    ----------
    stop : float or None
        The run's end (s): a sampled PWL covers 0..stop (None: no sampling).
    rtol : float or None
        A sampled PWL stays within rtol × peak of its waveform.

    Attributes
    ----------
    notes : list of str
        One per input written approximately (sampled), saying how.
    """

    def __init__(self, stop: float | None, rtol: float | None):
        self.stop = None if stop is None else float(stop)
        self.rtol = None if rtol is None else float(rtol)
        self._defs: list[str] = []
        self._n = 0
        self.notes: list[str] = []
        self.points = 0

    def _name(self, stem: str) -> str:
        self._n += 1
        return f"ns_{stem}{self._n}"

    def input_function(self, j: int, w, order: int, label: str) -> str:
        """Define ``double ns_in_J(double t, double ts)``: the `order`-th derivative of
        waveform `w` (the drive of input J, named `label` in comments); returns its name."""
        try:
            body, comment = self._node(w), None
        except _Unknown:
            body, comment = self._sampled(w, order, label), "sampled"
            order = 0
        fname = f"ns_in_{j}"
        head = f"/* input {j}: {label} */\n" if comment is None else \
            f"/* input {j}: {label}: {self.notes[-1]};\n   its points are no events: its" \
            " piece is the one at t */\n"
        pick = "ts" if comment is None else "t"
        self._defs.append(f"{head}static double {fname}(double t, double ts) {{\n"
                          f"    (void)ts;\n    return {body}(t, {pick}, {int(order)});\n}}\n")
        return fname

    def text(self) -> str:
        """Every definition, helpers first."""
        return HELPERS.replace("NS_JET", str(MAX_JET)) + "\n" + "\n".join(self._defs)

    # ------------------------------------------------------------------ shapes

    def _fn(self, stem: str, body: str, arrays: str = "") -> str:
        """Define ``static double NAME(double t, double ts, int order)``."""
        name = self._name(stem)
        self._defs.append(f"{arrays}static double {name}(double t, double ts, int order) {{\n"
                          f"    (void)t; (void)ts; (void)order;\n{body}}}\n")
        return name

    def _node(self, w) -> str:
        """The C function of one waveform (raises _Unknown for a shape it cannot write)."""
        from ..model import waveforms as wf
        from ..model.delayed import Delayed

        kind = type(w)
        if kind is wf.Constant:
            return self._fn("const", f"    return order == 0 ? {num(w.value)} : 0.0;\n")
        if kind is wf.Step:
            return self._fn("step", f"    return ns_step(ts, order, {num(w.value)}, {num(w.at)},"
                            f" {num(w.initial)});\n")
        if kind is wf.Sine:
            return self._fn("sine", f"    return ns_sine(t, ts, order, {num(w.amplitude)},"
                            f" {num(w.frequency)}, {num(w.phase)}, {num(w.offset)},"
                            f" {num(w.delay)});\n")
        if kind is wf.Pulse:
            args = ", ".join(num(v) for v in (w.low, w.high, w.delay, w.rise, w.fall, w.width,
                                              w.period))
            return self._fn("pulse", f"    return ns_pulse(t, ts, order, {args});\n")
        if kind in (wf.PWL, wf.Table):
            return self._pwl(w.times, w.values, "pwl")
        if kind is wf.CrankSlider:
            return self._fn("crank", f"    if (order > {MAX_JET}) return NAN;\n"
                            f"    return ns_crank(t, order, {num(w.crank)}, {num(w.rod)},"
                            f" {num(w.speed)}, {num(w.phase)});\n")
        if kind is Delayed:
            return self._delayed(w)
        if kind is wf.Derived:
            inner = self._node(w.base)
            return self._fn("derived", f"    return {num(w.gain)} * {inner}(t, ts, order +"
                            f" {int(w.derivative)});\n")
        raise _Unknown(kind.__name__)

    def _pwl(self, times, values, stem) -> str:
        n = len(times)
        self.points += n
        if self.points > MAX_POINTS:
            raise InputError(f"fmu: the waveforms need more than {MAX_POINTS} PWL points")
        name = self._name(stem + "_data")
        arrays = c_array(f"{name}_t", times) + c_array(f"{name}_v", values)
        body = f"    return ns_pwl(t, ts, order, {name}_t, {name}_v, {n});\n"
        return self._fn(stem, body, arrays)

    def _delayed(self, w) -> str:
        """base(t - delay) from `delay` on, its level at 0- before; a delayed corner chooses
        the base's piece at the base corner itself (netsim's `Delayed._tau`)."""
        inner = self._node(w.base)
        n = int(w._t.size)
        name = self._name("delay_data")
        arrays = (c_array(f"{name}_t", w._t) + c_array(f"{name}_b", w._b_right)) if n else ""
        look = (f"    {{ int i = ns_find({name}_t, {n}, ts); if (i >= 0) taus = {name}_b[i]; }}\n"
                if n else "")
        body = (f"    double taus;\n    if (ts < {num(w.delay)}) return order == 0 ? {num(w._hold)}"
                f" : 0.0;\n    taus = ts - {num(w.delay)};\n{look}"
                f"    return {inner}(t - {num(w.delay)}, taus, order);\n")
        return self._fn("delayed", body, arrays)

    def _sampled(self, w, order, label) -> str:
        """A PWL sampled within rtol × peak of the input (spice_waves.sample)."""
        from .spice_waves import describe, sample

        if self.stop is None:
            raise InputError(f"fmu: the waveform of {label} has no closed form in C, and is"
                             " sampled over the transient's span: the netlist has no transient",
                             None, "add analyses: {transient: {stop: ..., step: ...}}")
        try:
            t, v = sample(_AtOrder(w, order), self.stop, self.rtol)
        except ValueError as exc:
            raise InputError(f"fmu: the waveform of {label} cannot be written as C: {exc}"
                             ) from None
        self.notes.append(f"{describe(w)}{'' if not order else f' (derivative {order})'} sampled"
                          f" as a PWL of {len(t)} points over 0..{self.stop:g} s: linear"
                          f" interpolation within rtol {self.rtol:g} x its peak of the exact"
                          " waveform, held after")
        return self._pwl(t, v, "sampled")


class _Unknown(Exception):
    """A waveform shape the C generator has no closed form for."""
