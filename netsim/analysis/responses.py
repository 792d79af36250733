"""Frequency responses by direct solves of the network, peaks of |G|, default bands.

`Sweep` solves ``(sE + G)·x = b`` at each frequency (no polynomials: exact to rounding at
any order; what the ac analysis writes). `peaks` finds the local maxima of any |G(f)| on a
log grid and refines each to ~1e-11 in log f; a peak on an undamped mode is infinite. Both
`resonances` (of a transfer function) and the ac summary use it. `ac_grid` is the ac
analysis's frequencies (its default band spans the network's modes). Bode plots of these:
netsim.report.freq_plots.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, Pos

PEAK_XTOL = 1e-11       # refinement tolerance of a peak, in log10 f
SEEN_RATIO = 5.0        # |G| grows by more than this from 1e-5 to 1e-6 off a pole it sees


class Resolvent:
    """x(s) = (sE + G)⁻¹·b of one source column j by dense solves, the pencil equilibrated
    once (reduce.ruiz_scaling): what the ac sweep and the transfer function's check solve."""

    def __init__(self, system, j):
        from ..engine.reduce import ruiz_scaling

        self.E, self.G = system.E.toarray(), system.G.toarray()
        self.dr, self.dc = ruiz_scaling(self.E, self.G)
        self.b = system.B.toarray()[:, j] * self.dr

    def __call__(self, s) -> np.ndarray:
        """x(s); numpy's LinAlgError where sE + G is singular."""
        if not len(self.b):
            return np.zeros(0)
        M = (s * self.E + self.G) * self.dr[:, None] * self.dc[None, :]
        return np.linalg.solve(M, self.b) * self.dc


class Sweep:
    """G(j2πf) of several probes for one source by direct solves (equilibrated), assembled once.

    ``input_as="waveform"`` multiplies by (j2πf)^d, d the source's derivative (a displacement
    source's input is then its displacement, as `transfer_function`'s).
    """

    def __init__(self, net, j, probes, input_as="drive", derivative=0):
        from ..engine.signals import prepare

        sy = prepare(net, probes, reduce=False).system
        self.x = Resolvent(sy, j)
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
                x = self.x(s)
                H[:, i] = (self.C[0] + s * self.C[1]) @ x + self.D0 + s * self.D1
            except np.linalg.LinAlgError:
                H[:, i] = np.inf
        return H * (2j * np.pi * f) ** self.d if self.d else H


def frequency_response(net, f_hz, input=None, outputs=None, *, input_as: str = "drive",
                       pos: Pos | None = None):
    """G(j2πf) of several probes by direct solves (see `Sweep`); a network with laws or
    switched elements linearised at its operating point (`netsim.analysis.linearise`).

    Returns
    -------
    H : ndarray, complex, shape (len(outputs), len(f_hz))
    probes : list of Probe
    src : Element
    """
    from ..model.analyses import resolve_probe
    from .drive import pick_source

    from .linearise import linear_io, needs_linearising

    if input_as not in ("drive", "waveform"):
        raise InputError(f"input_as must be 'drive' or 'waveform', not {input_as!r}", pos)
    src, j = pick_source(net, input, pos)
    if outputs is None:
        probes = list(net.probes)
    else:
        probes = [p if hasattr(p, "ref") else resolve_probe(net, p, pos or Pos("<command line>"))
                  for p in outputs]
    if needs_linearising(net):
        _lin, net, name, probes = linear_io(net, None, src.name, probes, pos)
        src, j = pick_source(net, name, pos)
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


BODE_POINTS = 801       # the frequencies of a Bode plot over `frequency_range` (tf, notebook, playground)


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


def ac_grid(net, spec, pos, src):
    """The ac analysis's frequencies, from its spec (model.freq_spec) and the network's modes.

    Returns (frequencies in Hz, points per decade or None for a total): start, stop (default: a
    decade beyond the network's modes and the source's excitation, and at least two decades;
    start == stop is one frequency) and points."""
    from ..model.freq_spec import MAX_AC_POINTS, ac_band, check_order, where
    from .modes import modes

    fr, (n, total) = ac_band(net, spec, pos)
    if len(fr) < 2:
        lo, hi = frequency_range([m.pole for m in modes(net)],
                                 [f for _, f in excitation_frequencies(src)])
        fr.setdefault("start", min(lo, fr.get("stop", math.inf) / 100))   # or 2 decades below stop
        fr.setdefault("stop", max(hi, fr["start"] * 100))
        check_order(fr, spec, pos)
    if fr["stop"] == fr["start"]:
        return np.array([fr["start"]]), None if total else n
    decades = math.log10(fr["stop"]) - math.log10(fr["start"])   # no overflow of stop/start
    count = n if total else max(2, int(math.ceil(decades * n - 1e-9)) + 1)
    if count > MAX_AC_POINTS:
        raise InputError(f"ac: {count} frequencies is too many (at most {MAX_AC_POINTS})",
                         where(spec, "points", pos))
    return np.geomspace(fr["start"], fr["stop"], count), None if total else n
