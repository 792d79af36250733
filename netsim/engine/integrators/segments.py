"""Integrate between breakpoints, apply the jump, restart: the one loop of every integrator.

A source's waveform is smooth between its breakpoints (pulse corners, pwl points, a step);
at a breakpoint the drive, or one of its derivatives, jumps. Every integrator therefore
runs on the smooth stretches one after the other: `segments` cuts [0, t_stop] at the
inputs' breakpoints (read lazily, as the stretches are integrated) and says which output
times each stretch records; `piecewise` runs an integrator's `enter` (the state just after
the stretch's start: the jump of the reduced ODE, or the sparse steppers' restart onto the
constraints) and `advance` (the stretch itself) on each.
"""
from __future__ import annotations

import itertools
from typing import NamedTuple

import numpy as np


class Segment(NamedTuple):
    """One smooth stretch [a, b] between breakpoints, the i-th of the run; `sel` marks the
    output times it records (a slice of the sorted grid, a mask of an unsorted one, None
    without a grid): right-continuous, a sample on a jump belongs to the stretch after it."""

    index: int
    a: float
    b: float
    sel: object


def segments(inputs, grid, t_stop):
    """The smooth stretches of a run to `t_stop`, in order (a generator of `Segment`).

    Parameters
    ----------
    inputs : signals.Inputs
        The drives; their breakpoints in (0, t_stop) are read as the stretches are reached.
    grid : array_like or None
        The output times (within [0, t_stop]); None when the integrator walks the grid
        itself.
    t_stop : float
        The end of the run: the last stretch ends there and records a sample at t_stop.
    """
    if grid is not None:
        grid = np.asarray(grid, float)
        ordered = grid.size < 2 or not np.any(grid[1:] < grid[:-1])
    a = 0.0
    ends = itertools.chain(((b, False) for b in inputs.iter_breakpoints(t_stop)), [(t_stop, True)])
    for i, (b, last) in enumerate(ends):
        if grid is None:
            sel = None
        elif ordered:
            sel = slice(int(np.searchsorted(grid, a, "left")),
                        int(np.searchsorted(grid, b, "right" if last else "left")))
        else:
            sel = (grid >= a) & ((grid <= b) if last else (grid < b))
        yield Segment(i, a, b, sel)
        a = b


def piecewise(inputs, grid, t_stop, state, enter, advance):
    """Run an integrator over [0, t_stop], stretch by stretch; the final state.

    For each `Segment` s: ``state = advance(enter(state, s), s)``, where `enter` gives the
    state just after s.a (the jump the inputs cause there; at s.index 0 the start) and
    `advance` integrates to s.b, recording the output times of s.sel.
    """
    for seg in segments(inputs, grid, t_stop):
        state = advance(enter(state, seg), seg)
    return state
