"""Finding a stretch's first event: guards sampled on a detection grid, each sign change
located on the exact solution.

The detection grid (`spacing`) is fine enough that a guard cannot cross and come back
between two of its knots unnoticed, short of a graze: at most 1/16 of the shortest period
the configuration can ring at (the largest |Im λ| of its A), 1/16 of the shortest period
of a sinusoidal drive, and the output step. After every (re)start the knots begin at
1/(8·max|λ|) and double up to that spacing, so the fast transients that follow a switch
(a stiff RC behind a diode) are sampled too. Between two knots where a guard stays
negative but its rate turns from rising to falling (a graze), the cubic through the two
values and rates says whether it may have peaked above zero; if so, its maximum is found
on the exact solution and, when positive, the crossing before it.

An event is then located by Brent's method on the exact solution from the knot before it
(`Config.evaluate`: e^{Aτ} and the forcing's Gauss quadrature with as many substeps as the
march took), to 1e-13 × stop in time.
"""
from __future__ import annotations

import math

import numpy as np

PER_PERIOD = 16          # detection knots per shortest period (eigen or drive)
RAMP = 8.0               # the first knot after a restart at 1/(RAMP·max|λ|)
XTOL = 1e-13             # events located to XTOL × stop in time
MAX_KNOTS = 2 ** 16      # detection knots per output step a run may need (bounded work)


def _frequencies(waves):
    """The frequencies (Hz) of the sinusoidal drives among `waves` (a Derived's base too)."""
    out = []
    for w in waves:
        while w is not None:
            f = getattr(w, "frequency", None)
            if f:
                out.append(abs(float(f)))
            w = getattr(w, "base", None)
    return out


def spacing(cfg, step, t_stop, extra_waves=()) -> tuple:
    """(h, h0): the detection spacing of a configuration and its first knot after a start."""
    lam = cfg.eigenvalues()
    h = min(step, t_stop / 8.0)
    im = np.abs(lam.imag).max(initial=0.0)
    if im > 0:
        h = min(h, 2.0 * math.pi / im / PER_PERIOD)
    for f in _frequencies(list(cfg.inputs.waves) + list(extra_waves)):
        h = min(h, 1.0 / (f * PER_PERIOD))
    rho = np.abs(lam).max(initial=0.0)
    h0 = min(h, 1.0 / (RAMP * rho)) if rho > 0 else h
    return h, h0


def knots(t, b, h, h0, grid, limit):
    """Up to about `limit` detection knots from t (included) towards b (last, once reached).

    The output grid's intervals each cut into n = ceil(spacing / h) equal parts (so that
    the march meets few distinct step lengths: one propagator serves them), and after a
    (re)start at t the ramp t + h0, t + 3·h0, t + 7·h0, ... (spacings doubling from h0) up
    to the first of those points."""
    k = int(np.searchsorted(grid, t, "right"))
    if k == 0 and grid.size and grid[0] > t:     # before the output starts (`start` > 0)
        g0 = min(float(grid[0]), b)
        m = max(1, int(np.ceil((g0 - t) / h * (1 - 1e-9))))
        pts = t + (g0 - t) * np.arange(0, min(m, limit) + 1) / m
        return pts
    seg = grid[max(k - 1, 0): k + limit + 1]
    if seg.size >= 2:
        n = max(1, int(np.ceil(min(np.diff(seg).max() / h, 1e300) * (1 - 1e-9))))
        if n > MAX_KNOTS:
            from ...errors import SimulationError

            raise SimulationError(
                f"the detection of events would need {n:.3g} knots per output step (a spacing"
                f" of {h:.3g} s, for the network's fastest source or mode): more than the"
                f" {MAX_KNOTS} netsim allows", hint="a slower source, or a shorter step")
        fine = (seg[:-1, None] + np.diff(seg)[:, None] * (np.arange(n) / n)[None, :]).ravel()
        fine = np.append(fine, seg[-1])
    else:
        fine = seg
    fine = fine[fine > t]
    ramp = []
    d, x = h0, t + h0
    while d < h and (not fine.size or x < fine[0]) and x < b:
        ramp.append(x)
        d *= 2.0
        x += d
    pts = np.concatenate([[t], ramp, fine])[: limit + 1]
    if pts[-1] >= b or pts.size < limit + 1 and k + limit + 1 >= grid.size:
        pts = np.append(pts[pts < b], b)
    return pts


def _root(f, a, b, fa, tol_t):
    """The first zero of f on [a, b] with fa ≤ 0 < f(b) (Brent); b when f(b) ≤ 0 by
    rounding."""
    fb = f(b)
    if fb <= 0.0:
        return b
    if fa > 0.0 or f(a) > 0.0:      # (the knot's value ≤ 0, its re-evaluation above by rounding)
        return a
    from scipy.optimize import brentq      # (lazily: scipy.optimize costs 0.3 s to import)

    return brentq(f, a, b, xtol=tol_t, rtol=4 * np.finfo(float).eps, maxiter=200)


def first_event(cfg, Y, ks, G, dG, funcs, tol_t):
    """The first event among the knots: (τ from ks[i], i, guard index) or None.

    Parameters
    ----------
    cfg : modes.Config
    Y : ndarray
        States at the knots (r × len(ks)).
    ks : ndarray
        The knots.
    G, dG : ndarray
        Guard values and rates at the knots (guards × knots); G[:, 0] already at most 0
        (the start resolved every guard that was positive there).
    funcs : callable
        funcs(j, i) -> f(τ): guard j's value on the exact solution τ after knot i.
    tol_t : float
        Time tolerance of the location.
    """
    if G.shape[0] == 0 or len(ks) < 2:
        return None
    up = (G[:, :-1] <= 0.0) & (G[:, 1:] > 0.0)
    h = np.diff(ks)
    # a graze: negative at both knots, rising then falling; the Hermite cubic's peak
    graze = (G[:, :-1] <= 0.0) & (G[:, 1:] <= 0.0) & (dG[:, :-1] > 0.0) & (dG[:, 1:] < 0.0)
    if graze.any():
        for j, i in zip(*np.nonzero(graze)):
            if _hermite_peak(G[j, i], G[j, i + 1], dG[j, i] * h[i], dG[j, i + 1] * h[i]) > 0:
                continue
            graze[j, i] = False
    hit = up | graze
    cols = np.nonzero(hit.any(axis=0))[0]
    if not cols.size:
        return None
    i = int(cols[0])
    best = None
    for j in np.nonzero(hit[:, i])[0].tolist():
        f = funcs(j, i)
        if up[j, i]:
            tau = _root(f, 0.0, float(h[i]), float(G[j, i]), tol_t)
        else:
            from scipy.optimize import minimize_scalar

            res = minimize_scalar(lambda s: -f(s), bounds=(0.0, float(h[i])), method="bounded",
                                  options={"xatol": tol_t})
            if -res.fun <= 0.0:
                continue
            tau = _root(f, 0.0, float(res.x), float(G[j, i]), tol_t)
        if best is None or tau < best[0]:
            best = (tau, i, j)
    if best is None:          # every graze stayed below zero: look on past this knot
        G2 = G.copy()
        G2[:, : i + 1] = np.minimum(G2[:, : i + 1], -1.0)
        dG2 = dG.copy()
        dG2[:, : i + 1] = 0.0
        return first_event(cfg, Y, ks, G2, dG2, funcs, tol_t)
    return best


def _hermite_peak(g0, g1, d0, d1) -> float:
    """The largest value of the cubic Hermite interpolant on [0, 1] with values g0, g1 and
    (scaled) slopes d0, d1."""
    # p(s) = a s³ + b s² + d0 s + g0
    a = 2 * g0 - 2 * g1 + d0 + d1
    b = -3 * g0 + 3 * g1 - 2 * d0 - d1
    cands = [0.0, 1.0]
    if abs(a) > 1e-300:
        disc = b * b - 3 * a * d0
        if disc >= 0:
            for s in ((-b + math.sqrt(disc)) / (3 * a), (-b - math.sqrt(disc)) / (3 * a)):
                if 0 < s < 1:
                    cands.append(s)
    elif abs(b) > 1e-300:
        s = -d0 / (2 * b)
        if 0 < s < 1:
            cands.append(s)
    return max(((a * s + b) * s + d0) * s + g0 for s in cands)
