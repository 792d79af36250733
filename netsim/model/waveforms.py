"""Source waveforms: exact values, left/right limits, exact time derivatives and breakpoints (SI floats).

Every shape is right-continuous (at a jump the value after it); ``left=True`` gives the left limit.
Piecewise-linear shapes (step, pulse, pwl, table) have a piecewise-constant first derivative and a
zero derivative of order >= 2: the Dirac impulses at their corners are not represented; the solver
sees them through ``breakpoints`` and ``jumps`` instead.

(About 470 lines: the source shapes with their exact derivatives, limits and breakpoints are
the one namespace that sources and responses build from, `waveforms.SHAPE`; a table's file
reader is netsim.model.table_file, the breakpoints too many to hold netsim.model.breakpoints.)
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, Pos
from ..read import csvio
from .breakpoints import LIST_MAX, LazyBreakpoints

__all__ = ["Waveform", "Constant", "Step", "Sine", "Pulse", "PWL", "Table", "CrankSlider",
           "Derived", "TableError"]


def _lerp(v0, v1, w):
    """Linear interpolation that is exact at both ends (w=0 -> v0, w=1 -> v1) and when v0 == v1."""
    d = v1 - v0
    return np.where(w < 0.5, v0 + d * w, v1 - d * (1.0 - w))


def _sin_shift(s, c, k):
    """sin(x + k*pi/2) from s = sin x, c = cos x, without rounding pi/2."""
    return (s, c, -s, -c)[k % 4]


def _window(points, t_stop) -> list[float]:
    """Sorted distinct finite points in (0, t_stop], as floats."""
    p = np.asarray(points, dtype=float).ravel()
    p = p[np.isfinite(p) & (p > 0.0) & (p <= t_stop)]
    return [float(x) for x in np.unique(p)]


class Waveform:
    """Base class: a time function with exact derivatives, one-sided limits and breakpoints."""

    def __call__(self, t, order: int = 0, left: bool = False):
        """Value (order 0) or exact `order`-th time derivative at t (scalar -> float, array -> ndarray)."""
        if isinstance(order, bool) or int(order) != order or order < 0:
            raise ValueError(f"derivative order must be a non-negative integer, not {order!r}")
        if type(t) is float:  # the solver's hot path: one time, no arrays
            fast = self._scalar(t, int(order), bool(left))
            if fast is not None:
                return fast
        arr = np.asarray(t, dtype=float)
        flat = arr.reshape(-1)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            res = self._eval(flat, int(order), bool(left))
        out = np.array(np.broadcast_to(np.asarray(res, dtype=float), flat.shape)).reshape(arr.shape)
        return float(out[()]) if arr.ndim == 0 else out

    def _eval(self, t: np.ndarray, order: int, left: bool):
        """Evaluate on a 1-D float array (subclasses implement this)."""
        raise NotImplementedError

    def _scalar(self, t: float, order: int, left: bool):
        """Fast evaluation at one float time, or None to use the array path."""
        return None

    def breakpoints(self, t_stop: float) -> list[float]:
        """Sorted times in (0, t_stop] where the value or a derivative is discontinuous."""
        return []

    def breakpoint_chunks(self, t_stop: float):
        """The breakpoints in (0, t_stop] as sorted float arrays, each after the last: a
        waveform with very many (a fast pulse train) generates them as they are read."""
        pts = self.breakpoints(t_stop)
        if len(pts):
            yield np.asarray(pts, dtype=float)

    def iter_breakpoints(self, t_stop: float):
        """The breakpoints in (0, t_stop], one float at a time, generated as they are read."""
        for chunk in self.breakpoint_chunks(t_stop):
            yield from chunk.tolist()

    def count_breakpoints(self, t_stop: float) -> int:
        """How many breakpoints there are in (0, t_stop] (about, for very many), without
        generating them."""
        return len(self.breakpoints(t_stop))

    def jumps(self, t: float, max_order: int) -> np.ndarray:
        """Right limit minus left limit of orders 0..max_order at time t."""
        t = float(t)
        return np.array([self(t, k) - self(t, k, left=True) for k in range(int(max_order) + 1)])

    def derived(self, derivative: int = 0, gain: float = 1.0) -> "Derived":
        """This waveform's `derivative`-th time derivative times `gain` (the spec's keys)."""
        return Derived(self, derivative, gain)

    def __repr__(self) -> str:
        items = ", ".join(f"{k}={v!r}" for k, v in vars(self).items() if not k.startswith("_"))
        return f"{type(self).__name__}({items})"


class Constant(Waveform):
    """A constant level; every derivative is 0."""

    def __init__(self, value: float):
        self.value = float(value)

    def _eval(self, t, order, left):
        return self.value if order == 0 else 0.0

    _scalar = _eval


class Step(Waveform):
    """`initial` before `at`, `value` from `at` on (right-continuous)."""

    def __init__(self, value: float, at: float = 0.0, initial: float = 0.0):
        self.value, self.at, self.initial = float(value), float(at), float(initial)

    def _eval(self, t, order, left):
        if order:
            return 0.0
        after = t > self.at if left else t >= self.at
        return np.where(after, self.value, self.initial)

    def _scalar(self, t, order, left):
        if order:
            return 0.0
        return self.value if ((t > self.at) if left else (t >= self.at)) else self.initial

    def breakpoints(self, t_stop):
        return _window([self.at], t_stop)


class Sine(Waveform):
    """offset + amplitude*sin(2*pi*frequency*(t - delay) + phase) from `delay` on, its t=delay value before."""

    def __init__(self, amplitude: float, frequency: float, phase: float = 0.0,
                 offset: float = 0.0, delay: float = 0.0):
        self.amplitude, self.frequency = float(amplitude), float(frequency)
        self.phase, self.offset, self.delay = float(phase), float(offset), float(delay)

    def _eval(self, t, order, left):
        om = 2.0 * math.pi * self.frequency
        arg = om * (t - self.delay) + self.phase
        if order == 0:
            on = self.offset + self.amplitude * np.sin(arg)
            before = self.offset + self.amplitude * math.sin(self.phase)
        else:
            on = self.amplitude * om ** order * _sin_shift(np.sin(arg), np.cos(arg), order)
            before = 0.0
        running = t > self.delay if left else t >= self.delay
        return np.where(running, on, before)

    def _scalar(self, t, order, left):
        if (t <= self.delay) if left else (t < self.delay):
            return self.offset + self.amplitude * math.sin(self.phase) if order == 0 else 0.0
        om = 2.0 * math.pi * self.frequency
        arg = om * (t - self.delay) + self.phase
        if order == 0:
            return self.offset + self.amplitude * math.sin(arg)
        return self.amplitude * om ** order * _sin_shift(math.sin(arg), math.cos(arg), order)

    def breakpoints(self, t_stop):
        return _window([self.delay], t_stop)


class Pulse(Waveform):
    """SPICE's pulse: low, rise to high, flat `width`, fall to low, low until the period ends; repeated.

    A period shorter than rise + width + fall truncates the pulse: the next period starts anyway.
    Corners of period k are computed as ``s = delay + k*period``, ``s + rise``, ``+ width``, ``+ fall``
    in both evaluation and ``breakpoints``, so a solver landing on a breakpoint sees the exact corner.
    """

    def __init__(self, low: float = 0.0, high: float | None = None, delay: float = 0.0,
                 rise: float = 0.0, fall: float = 0.0, width: float = math.inf,
                 period: float = math.inf):
        if high is None:
            raise TypeError("Pulse() needs 'high'")
        self.low, self.high, self.delay = float(low), float(high), float(delay)
        self.rise, self.fall, self.width, self.period = float(rise), float(fall), float(width), float(period)
        for key in ("rise", "fall", "width"):
            v = getattr(self, key)
            if not v >= 0.0:
                raise ValueError(f"pulse {key} must be >= 0, not {v}")
        if not self.period > 0.0:
            raise ValueError(f"pulse period must be > 0, not {self.period}")
        if not (math.isfinite(self.delay) and math.isfinite(self.rise) and math.isfinite(self.fall)):
            raise ValueError("pulse delay, rise and fall must be finite")

    def _corners(self, s):
        """Rise end, fall start and fall end of the periods starting at s."""
        c1 = s + self.rise
        c2 = c1 + self.width
        return c1, c2, c2 + self.fall

    def _eval(self, t, order, left):
        if order >= 2:
            return 0.0
        d, p = self.delay, self.period
        if math.isinf(p):
            s = np.full_like(t, d)
        else:  # period index k with s_k <= t < s_k+1 (left: s_k < t <= s_k+1), s_k = d + k*p exactly
            k = np.maximum(np.floor((t - d) / p), 0.0)
            for _ in range(3):
                lo, hi = d + k * p, d + (k + 1.0) * p
                below = (t <= lo) if left else (t < lo)
                above = (t > hi) if left else (t >= hi)
                k = np.maximum(k - below + above, 0.0)
            s = d + k * p
        c1, c2, c3 = self._corners(s)
        lt = np.less_equal if left else np.less
        conds = [lt(t, d), lt(t, c1), lt(t, c2), lt(t, c3)]
        lo_, hi_ = self.low, self.high
        if order == 0:
            choices = [lo_, _lerp(lo_, hi_, (t - s) / (c1 - s)), hi_, _lerp(hi_, lo_, (t - c2) / (c3 - c2))]
        else:
            rise = (hi_ - lo_) / self.rise if self.rise > 0 else 0.0
            fall = (lo_ - hi_) / self.fall if self.fall > 0 else 0.0
            choices = [0.0, rise, 0.0, fall]
        return np.select(conds, [np.broadcast_to(c, t.shape) for c in choices], default=lo_ if order == 0 else 0.0)

    def _scalar(self, t, order, left):
        """One time: the same arithmetic as the array path, without arrays (the solver's hot path)."""
        if order >= 2:
            return 0.0
        d, p = self.delay, self.period
        if (t <= d) if left else (t < d):
            return self.low if order == 0 else 0.0
        if math.isinf(p):
            s = d
        else:
            k = max(math.floor((t - d) / p), 0.0)
            for _ in range(3):
                lo, hi = d + k * p, d + (k + 1.0) * p
                below = (t <= lo) if left else (t < lo)
                above = (t > hi) if left else (t >= hi)
                k = max(k - below + above, 0.0)
            s = d + k * p
        c1, c2, c3 = self._corners(s)
        lt = (lambda a, b: a <= b) if left else (lambda a, b: a < b)
        lo_, hi_ = self.low, self.high
        if lt(t, c1):
            return float(_lerp(lo_, hi_, (t - s) / (c1 - s))) if order == 0 else (
                (hi_ - lo_) / self.rise if self.rise > 0 else 0.0)
        if lt(t, c2):
            return hi_ if order == 0 else 0.0
        if lt(t, c3):
            return float(_lerp(hi_, lo_, (t - c2) / (c3 - c2))) if order == 0 else (
                (lo_ - hi_) / self.fall if self.fall > 0 else 0.0)
        return lo_ if order == 0 else 0.0

    def _periods(self, t_stop):
        """The first and last period index (floats) whose corners may fall in (0, t_stop]."""
        d, p = self.delay, self.period
        return max(0.0, math.floor(-d / p) - 1.0), math.floor((t_stop - d) / p) + 1.0

    def _offsets(self) -> int:
        """Distinct corners per period (the start, the ends of rise, width and fall)."""
        offs = {0.0, self.rise, self.rise + self.width, self.rise + self.width + self.fall}
        return len({o for o in offs if o < self.period})

    def count_breakpoints(self, t_stop):
        if math.isinf(self.period):
            return len(self.breakpoints(t_stop))
        k0, k1 = self._periods(t_stop)
        if k1 < k0:
            return 0
        if (k1 - k0 + 1.0) * 4 <= LIST_MAX:       # few: exactly
            return sum(c.size for c in self.breakpoint_chunks(t_stop))
        inside = (t_stop - max(self.delay, 0.0)) / self.period + 1.0
        return int(min(max(inside, 0.0) * self._offsets(), 2.0 ** 62))

    def breakpoints(self, t_stop):
        """A list, as every waveform's; beyond LIST_MAX of them a LazyBreakpoints, which
        generates them when iterated or sliced (a 3 ps period over a second asked for
        terabytes)."""
        if not math.isinf(self.period):
            k0, k1 = self._periods(t_stop)
            if (k1 - k0 + 1.0) * self._offsets() > LIST_MAX:
                return LazyBreakpoints(self, t_stop)
        return [x for c in self.breakpoint_chunks(t_stop) for x in c.tolist()]

    def breakpoint_chunks(self, t_stop):
        """Corners period by period, PULSE_CHUNK periods at a time (the same arithmetic as
        evaluation: s = delay + k*period, then + rise, + width, + fall)."""
        d, p = self.delay, self.period
        if math.isinf(p):
            chunks = [(np.array([d]), np.array([math.inf]))]
        else:
            k0, k1 = self._periods(t_stop)
            chunks = self._period_chunks(k0, k1)
        last = -math.inf
        for s, nxt in chunks:
            with np.errstate(invalid="ignore"):
                c1, c2, c3 = self._corners(s)
                pts = np.concatenate([s] + [c[c < nxt] for c in (c1, c2, c3)])
            pts = pts[np.isfinite(pts) & (pts > 0.0) & (pts <= t_stop)]
            pts = np.unique(pts)
            pts = pts[pts > last]      # a period's corners lie in [s_k, s_k+1): only s repeats
            if pts.size:
                last = float(pts[-1])
                yield pts

    def _period_chunks(self, k0, k1):
        """(s, next s) for the periods k0..k1, PULSE_CHUNK at a time."""
        d, p = self.delay, self.period
        k = k0
        while k <= k1:
            ks = np.arange(k, min(k + PULSE_CHUNK, k1 + 1.0))
            if not ks.size or k + PULSE_CHUNK == k:   # indices beyond 2**53: no distinct periods
                return
            yield d + ks * p, d + (ks + 1.0) * p
            k += PULSE_CHUNK


PULSE_CHUNK = 4096       # periods of a pulse train generated at a time


class PWL(Waveform):
    """Piecewise-linear through (times, values); ends held; two equal times make a jump (later value wins)."""

    _error = ValueError
    _what = "pwl"

    def __init__(self, times, values):
        T = np.asarray(times, dtype=float).ravel()
        V = np.asarray(values, dtype=float).ravel()
        if T.size != V.size:
            raise self._error(f"{self._what}: {T.size} times but {V.size} values")
        if T.size == 0:
            raise self._error(f"{self._what}: needs at least one point")
        if not (np.all(np.isfinite(T)) and np.all(np.isfinite(V))):
            raise self._error(f"{self._what}: times and values must be finite numbers")
        bad = np.nonzero(np.diff(T) < 0)[0]
        if bad.size:
            i = int(bad[0]) + 1
            raise self._error(f"{self._what}: times must not decrease, but point {i + 1} "
                              f"(t = {T[i]:g}) comes after t = {T[i - 1]:g}")
        self.times, self.values = T, V

    @classmethod
    def from_points(cls, points):
        """Build from [[t, value], ...] pairs (the netlist's `points:` list)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        return cls(pts[:, 0], pts[:, 1])

    def _eval(self, t, order, left):
        T, V = self.times, self.values
        n = T.size
        if order >= 2 or (n == 1 and order == 1):
            return 0.0
        if n == 1:
            return V[0]
        i = np.searchsorted(T, t, side="left" if left else "right")
        inside = (i > 0) & (i < n)
        j = np.clip(i, 1, n - 1)
        t0, t1, v0, v1 = T[j - 1], T[j], V[j - 1], V[j]
        if order == 1:
            return np.where(inside, (v1 - v0) / (t1 - t0), 0.0)
        return np.where(inside, _lerp(v0, v1, (t - t0) / (t1 - t0)), np.where(i == 0, V[0], V[-1]))

    def breakpoints(self, t_stop):
        return _window(self.times, t_stop)

    def __repr__(self) -> str:
        return f"{type(self).__name__}(<{self.times.size} points>)"


class TableError(InputError, ValueError):
    """A table (CSV) file that cannot be used; `line` is its 1-based line number when one is to blame."""

    def __init__(self, message: str, line: int | None = None, path: str | None = None):
        super().__init__(message, Pos(str(path), line or 0, 1 if line else 0) if path else None)
        self.line, self.path = line, path

    def __str__(self) -> str:
        where = f"{self.path}:{self.line}: " if self.path and self.line else (
            f"{self.path}: " if self.path else (f"line {self.line}: " if self.line else ""))
        return where + self.message


class Table(PWL):
    """Linear interpolation of a time/value table (from `read_table`, already in SI); ends held."""

    _error = TableError
    _what = "table"


MAX_TABLE_BYTES = csvio.MAX_BYTES   # a table's file is read up to this size (100 MiB; netsim.model.table_file)


class CrankSlider(Waveform):
    """Slider position x = R cos(th) + sqrt(l^2 - R^2 sin^2 th), th = speed*t + phase; exact derivatives.

    Derivatives of any order come from truncated Taylor series (jets) in th: u = l^2 - R^2 sin^2 th is
    l^2 - R^2/2 + (R^2/2) cos 2th, whose coefficients are closed-form, and sqrt(u) by the usual recurrence.
    """

    def __init__(self, crank: float, rod: float, speed: float, phase: float = 0.0):
        self.crank, self.rod, self.speed, self.phase = float(crank), float(rod), float(speed), float(phase)
        if not self.crank >= 0.0:
            raise ValueError(f"crank_slider: crank must be >= 0, not {self.crank}")
        if not self.rod >= self.crank:
            raise ValueError(f"crank_slider: the rod ({self.rod:g}) is shorter than the crank ({self.crank:g})")

    def _eval(self, t, order, left):
        return self._core(t, order, np)

    def _scalar(self, t, order, left):
        try:
            return float(self._core(t, order, math))
        except (ValueError, ZeroDivisionError):
            return None

    def _core(self, t, order, m):
        """The jet evaluation, with `m` the math module for floats or numpy for arrays."""
        R, l, w = self.crank, self.rod, self.speed
        th = w * t + self.phase
        s, c = m.sin(th), m.cos(th)
        u0 = (l - R * s) * (l + R * s)
        if order == 0:
            return R * c + m.sqrt(u0)
        s2, c2 = m.sin(2.0 * th), m.cos(2.0 * th)
        r = [m.sqrt(u0)]  # Taylor coefficients of sqrt(u(th + h)) in h
        fact = 1.0
        for k in range(1, order + 1):
            fact *= k
            uk = 0.5 * R * R * 2.0 ** k * _sin_shift(c2, -s2, k) / fact  # cos(2th + k*pi/2) * 2^k / k!
            acc = uk - sum(r[j] * r[k - j] for j in range(1, k))
            r.append(acc / (2.0 * r[0]))
        xk = R * _sin_shift(c, -s, order) / fact + r[order]
        return fact * xk * w ** order


class Derived(Waveform):
    """`gain` times the `derivative`-th exact time derivative of `base` (derivative applied first)."""

    def __init__(self, base: Waveform, derivative: int = 0, gain: float = 1.0):
        if isinstance(derivative, bool) or derivative not in (0, 1, 2):
            raise ValueError(f"derivative must be 1 or 2 (or 0 for none), not {derivative!r}")
        self.base, self.derivative, self.gain = base, int(derivative), float(gain)

    def _eval(self, t, order, left):
        return self.gain * np.asarray(self.base(t, order + self.derivative, left))

    def _scalar(self, t, order, left):
        return self.gain * self.base(t, order + self.derivative, left)

    def breakpoints(self, t_stop):
        return self.base.breakpoints(t_stop)

    def breakpoint_chunks(self, t_stop):
        return self.base.breakpoint_chunks(t_stop)

    def count_breakpoints(self, t_stop):
        return self.base.count_breakpoints(t_stop)

    def antijump(self, t, order: int):
        """Jump at t (a float, or an array of times) of the order-th antiderivative (order < 0)
        of this derivative: for a displacement source's velocity (order -1) the displacement's
        own jump Δw, the strength of the Dirac impulse the velocity carries there."""
        k = order + self.derivative
        if k < 0:
            inner = self.base.antijump(t, k) if isinstance(self.base, Derived) else np.zeros_like(t, float)
        else:
            inner = np.asarray(self.base(t, k), float) - np.asarray(self.base(t, k, left=True), float)
        out = self.gain * inner
        return float(out) if np.ndim(t) == 0 else out
