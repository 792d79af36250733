"""Progress on stderr, for the commands that run long: `netsim run`'s simulation and `netsim sweep`.

The library reports progress through a plain callback (a simulation calls it with the time
it has reached, a sweep with the points finished and failed); the command line hands it a
`Progress`, which draws the line: rewritten in place on a terminal, and, where asked, one
line per tenth of the work in a log (stderr not a terminal). Only the standard library is
imported (`netsim --help` stays fast).
"""
from __future__ import annotations

import sys
import time


class Progress:
    """A progress line of work done out of `total`, drawn by `describe(progress) -> str`.

    Parameters
    ----------
    total : float
        The whole work: a simulation's stop time, a sweep's number of points.
    describe : callable
        The text of the line from this object (`done`, `total`, `failed`, `elapsed`, `eta`).
    enabled : bool
        Draw anything at all (counting goes on either way).
    stream : file, optional
        Where to draw (default: `sys.stderr` as it is when drawing).
    delay : float
        Draw nothing until the work has run this long (s): a short run shows no line.
    width : int
        On a terminal, pad the line to this width (it overwrites a longer line before it).
    keep : bool
        On a terminal, end the line with a new line once the work is done (else `clear()`
        wipes it).
    tenths : bool
        Off a terminal, write a line each time the work passes a tenth (else nothing).
    """

    def __init__(self, total: float, describe, enabled: bool = True, stream=None, delay: float = 0.0,
                 width: int = 0, keep: bool = False, tenths: bool = False):
        self.total, self.describe, self.enabled = total, describe, enabled
        self._stream, self.delay, self.width, self.keep, self.tenths = stream, delay, width, keep, tenths
        self.tty = self.stream.isatty()
        self.done, self.failed, self.steps = 0, 0, 0
        self.t0, self.shown, self._tenth = time.monotonic(), False, -1

    @property
    def stream(self):
        """Where the line goes."""
        return self._stream or sys.stderr

    @property
    def elapsed(self) -> float:
        """Seconds since the work began."""
        return time.monotonic() - self.t0

    @property
    def eta(self) -> float:
        """Seconds still to go at the rate of the updates so far (NaN before any)."""
        el = self.elapsed
        rate = self.steps / el if el > 0 else 0.0
        return (self.total - self.done) / rate if rate > 0 else float("nan")

    def __call__(self, done: float, failed: int = 0) -> None:
        """The work has reached `done` (`failed` of it failed): count it and draw the line."""
        self.done, self.failed = done, failed
        self.steps += 1
        if not self.enabled or self.elapsed <= self.delay:
            return
        text = self.describe(self)
        if self.tty:
            end = "\n" if self.keep and self.done >= self.total else ""
            self.stream.write("\r" + text.ljust(self.width) + end)
        elif self.tenths and (10 * self.done) // self.total != self._tenth:
            self._tenth = (10 * self.done) // self.total
            self.stream.write(text + "\n")
        else:
            return
        self.stream.flush()
        self.shown = True

    def clear(self) -> None:
        """Wipe a line left on the terminal (after a simulation)."""
        if self.shown and self.tty and not self.keep:
            self.stream.write("\r" + " " * 60 + "\r")
            self.stream.flush()


def simulating(p: Progress) -> str:
    """`netsim run`'s line: the simulated time reached, of the stop time."""
    frac = min(max(p.done / p.total, 0.0), 1.0)
    return f"simulating: t = {p.done:.4g} s of {p.total:g} s ({100 * frac:3.0f}%)"


def simulation_progress(t_stop: float, enabled: bool) -> Progress:
    """The progress of a simulation to `t_stop` (s): on a terminal, once it runs over 2 s."""
    return Progress(t_stop, simulating, enabled, delay=2.0)


def sweeping(p: Progress) -> str:
    """`netsim sweep`'s line: points finished, failed, seconds so far and an estimate of the rest."""
    return (f"sweep: {p.done}/{p.total} points" + (f", {p.failed} failed" if p.failed else "")
            + f", {p.elapsed:.0f} s" + (f", ~{p.eta:.0f} s left" if p.done < p.total else ""))


def sweep_progress(points: int, enabled: bool = True, stream=None) -> Progress:
    """The progress of a sweep of `points`: a live line on a terminal, a line per 10 % otherwise."""
    return Progress(points, sweeping, enabled, stream, width=70, keep=True, tenths=True)
