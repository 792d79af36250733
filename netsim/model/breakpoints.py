"""Breakpoints too many to hold: a waveform's corners in (0, t_stop], generated as they are read.

A fast pulse train over a long run has more corners than memory (a 3 ps period over a
second: terabytes); `Pulse.breakpoints` then returns a `LazyBreakpoints`, which the solver
and check iterate or slice like the list every other waveform returns.
"""
from __future__ import annotations

import itertools
from collections.abc import Sequence

LIST_MAX = 2 ** 20       # breakpoints() returns a list up to about this many, else a LazyBreakpoints


class LazyBreakpoints(Sequence):
    """A waveform's breakpoints in (0, t_stop], too many to hold: generated chunk by chunk
    when iterated, sliced from the front (``[:1000]`` generates a thousand). Its length is
    counted by generating them all (without keeping them)."""

    def __init__(self, wave, t_stop: float):
        self.wave, self.t_stop = wave, float(t_stop)
        self._len = None

    def __iter__(self):
        return self.wave.iter_breakpoints(self.t_stop)

    def __len__(self) -> int:
        if self._len is None:
            self._len = sum(c.size for c in self.wave.breakpoint_chunks(self.t_stop))
        return self._len

    def __bool__(self) -> bool:
        return next(iter(self), None) is not None

    def __getitem__(self, i):
        if isinstance(i, slice):
            if (i.step or 1) > 0 and (i.start or 0) >= 0 and i.stop is not None and i.stop >= 0:
                return list(itertools.islice(self, i.start or 0, i.stop, i.step or 1))
            idx = range(*i.indices(len(self)))
            if not idx:
                return []
            lo = min(idx[0], idx[-1])
            part = list(itertools.islice(self, lo, max(idx[0], idx[-1]) + 1))
            return [part[j - lo] for j in idx]
        i = int(i)
        if i < 0:
            i += len(self)
        for x in itertools.islice(self, i, i + 1) if i >= 0 else ():
            return x
        raise IndexError("breakpoint index out of range")

    def __repr__(self) -> str:
        return f"LazyBreakpoints({self.wave!r}, t_stop={self.t_stop!r})"
