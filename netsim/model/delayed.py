"""A waveform delayed in time (issue 14, A4): w(t - delay) from t = delay on, w(0-) before.

Every waveform mapping may carry `delay`; a `sine` and a `pulse` have it as their own key
(the same meaning), the other shapes are wrapped in `Delayed` by `model.sources`. Before
`delay` the waveform holds the level it had just before t = 0 (its left limit at 0: a step
at 0 delayed by d is a step at d, as a pulse's own delay is; for a shape continuous at 0,
as the crank-slider, that is w(0)). Values, one-sided limits, exact derivatives and
breakpoints all shift; t = delay is a breakpoint, since w(0-) meets the shifted curve there
with a kink or a jump.

Floats: a base corner b is delayed to the smallest float t with fl(t - delay) >= b, and at
exactly that t the base is evaluated at b itself, so a solver landing on a delayed
breakpoint sees the corner's right value there and its left limit just before, as it
does undelayed.

`Delayed` is a `Derived` of order 0 and gain 1: what reads through a source's `Derived`
chain to its shape (the excitation frequencies of `analysis.responses`) sees the shape, and
the engine's impulse bookkeeping (`antijump`) reads a delayed waveform as any other.
"""
from __future__ import annotations

import bisect
import math

import numpy as np

from .waveforms import Derived, Pulse, Waveform

__all__ = ["Delayed", "delayed"]


def _first_after(b: np.ndarray, d: float) -> np.ndarray:
    """For each base time b, the smallest float t with fl(t - d) >= b (fl(t - d) does not
    decrease with t, so it exists; b + d is within a few ulps of it)."""
    t = b + d
    for _ in range(64):
        low = (t - d) < b
        if not low.any():
            break
        t = np.where(low, np.nextafter(t, math.inf), t)
    for _ in range(64):
        p = np.nextafter(t, -math.inf)
        ok = (p - d) >= b
        if not ok.any():
            break
        t = np.where(ok, p, t)
    return t


class Delayed(Derived):
    """`base` delayed by `delay` > 0: base(t - delay) for t >= delay, base(0-) before it.

    The base must have finitely many breakpoints (a periodic pulse carries its own
    `delay`)."""

    def __init__(self, base: Waveform, delay: float):
        delay = float(delay)
        if not (math.isfinite(delay) and delay >= 0.0):
            raise ValueError(f"delay must be a finite time >= 0, not {delay}")
        if isinstance(base, Pulse) and math.isfinite(base.period):
            raise ValueError("a periodic pulse is delayed by its own 'delay'")
        self.base, self.derivative, self.gain, self.delay = base, 0, 1.0, delay
        self._hold = float(base(0.0, 0, left=True))      # the level before t = delay
        b = np.asarray(base.breakpoints(math.inf), dtype=float)
        b = b[np.isfinite(b) & (b > 0.0)]
        t = _first_after(b, delay) if b.size else b
        # the delayed corners (distinct floats) and the base corner each stands for: a right
        # value reads the last base corner mapped to that float, a left limit the first
        keep_last = np.append(t[1:] != t[:-1], True) if t.size else t.astype(bool)
        keep_first = np.insert(t[1:] != t[:-1], 0, True) if t.size else t.astype(bool)
        self._t = t[keep_last]
        self._b_right, self._b_left = b[keep_last], b[keep_first]
        self._tl = self._t.tolist()

    # ---------------------------------------------------------------- values

    def _tau(self, t, left: bool):
        """fl(t - delay), with a delayed corner read as its base corner exactly."""
        tau = t - self.delay
        if self._t.size:
            i = np.searchsorted(self._t, t)
            j = np.minimum(i, self._t.size - 1)
            hit = self._t[j] == t
            if np.any(hit):
                tau = np.where(hit, (self._b_left if left else self._b_right)[j], tau)
        return tau

    def _eval(self, t, order, left):
        running = t > self.delay if left else t >= self.delay
        on = np.asarray(self.base(self._tau(t, left), order, left), dtype=float)
        return np.where(running, on, self._hold if order == 0 else 0.0)

    def _scalar(self, t, order, left):
        if (t <= self.delay) if left else (t < self.delay):
            return self._hold if order == 0 else 0.0
        tau = t - self.delay
        if self._tl:
            i = bisect.bisect_left(self._tl, t)
            if i < len(self._tl) and self._tl[i] == t:
                tau = float((self._b_left if left else self._b_right)[i])
        return self.base(tau, order, left)

    # ---------------------------------------------------------------- breakpoints

    def breakpoints(self, t_stop):
        """t = delay (where the held level meets the shifted curve) and the base's corners
        shifted, in (0, t_stop]."""
        pts = [self.delay] if 0.0 < self.delay <= t_stop else []
        return pts + self._t[self._t <= t_stop].tolist()

    def breakpoint_chunks(self, t_stop):
        pts = self.breakpoints(t_stop)
        if pts:
            yield np.asarray(pts, dtype=float)

    def count_breakpoints(self, t_stop):
        return len(self.breakpoints(t_stop))

    def antijump(self, t, order: int):
        """Jump at t of the order-th antiderivative (order < 0): the base's, shifted (none
        unless the base is itself a derivative: an antiderivative of a bounded waveform is
        continuous, and the held level is)."""
        if not isinstance(self.base, Derived):
            return 0.0 if np.ndim(t) == 0 else np.zeros(np.shape(t))
        ta = np.asarray(t, dtype=float)
        out = np.where(ta > self.delay, self.base.antijump(self._tau(ta, False), order), 0.0)
        return float(out) if np.ndim(t) == 0 else out

    def __repr__(self) -> str:
        return f"Delayed({self.base!r}, delay={self.delay!r})"


def delayed(wave: Waveform, delay: float) -> Waveform:
    """`wave` delayed by `delay` (a `Delayed`, or `wave` itself for no delay)."""
    return Delayed(wave, delay) if delay else wave
