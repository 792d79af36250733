"""The pieces of an FMU's model that are not its matrices (`netsim fmu`,
`netsim.report.fmu`): the model itself where an output follows a drive's rate
(`rate_model`), the span of the time events (`event_horizon`), the state jumps of a drive's
impulses (`impulse_jumps`) and the states' nominal sizes (`state_scales`).
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError, Pos

MAX_EVENTS = 2_000_000      # time events an FMU may carry (a fast pulse train over a long run)

def rate_model(net, names, ext, tr, most: int = 3):
    """`state_space` of the network from all its sources; where an output follows a drive's
    rate (the voltage of an inductor fed by a current source) and every drive is compiled,
    the model whose inputs are the drives' N-th derivatives (``derivative=N``, the least N
    that is proper, up to `most`): the drives and their lower derivatives are then states
    (an integrator chain from their values at 0) and the C computes the N-th derivative
    exactly. That needs drives without jumps below order N (no state could take them);
    else, or with an FMU input among them, the InputError names the output."""
    from ..analysis.statespace import state_space

    first = None
    for n in range(most + 1):
        try:
            model = state_space(net, input=names, derivative=n)
        except InputError as exc:
            if "improper" not in exc.message:
                raise
            first = first or exc
            if ext:
                break
            continue
        if n == 0 or _smooth_below(model.waves, n, tr):
            return model
        break
    raise InputError(f"fmu: {first.message}", first.pos or _probes_pos(net),
                     "leave that probe out of the FMU (--probe to choose the outputs)"
                     + (", or compile its source into it (no --input)" if ext else "")) from None


def _smooth_below(waves, n: int, tr) -> bool:
    """Are the drives continuous with their derivatives below order n at every breakpoint
    (and free of impulses)?"""
    from ..engine.signals import Inputs

    stop = tr.stop if tr is not None else 1e300
    if Inputs(waves).has_impulses(stop):
        return False
    for w in waves:
        pts = w.breakpoints(stop)
        if len(pts) > MAX_EVENTS:
            return False
        if any(np.any(w.jumps(t, n - 1)) for t in pts):
            return False
    return True


def event_horizon(net, tr, waves) -> float:
    """The time up to which the waveforms' breakpoints are the FMU's events: the transient's
    stop; without a transient, just past the last breakpoint (InputError for too many, as a
    periodic pulse has without an end)."""
    far = 1e300
    counts = [w.count_breakpoints(tr.stop if tr is not None else far) for w in waves]
    if sum(counts) > MAX_EVENTS:
        span = f"0..{tr.stop:g} s" if tr is not None else "the waveforms (with no transient"\
            " analysis, every breakpoint is an event)"
        raise InputError(f"fmu: more than {MAX_EVENTS} breakpoints in {span}: too many time"
                         " events for an FMU", net.where(),
                         None if tr is not None else "add analyses: {transient: {stop: ...}}:"
                         " its stop bounds the events")
    if tr is not None:
        return float(tr.stop)
    last = max((max(w.breakpoints(far), default=0.0) for w in waves), default=0.0)
    return 2.0 * last + 1.0


def impulse_jumps(net, inputs, events, B, names, stop):
    """The state jumps at the events where a drive carries a Dirac impulse Δw·δ (the
    velocity of a displacement that jumps by Δw): ẋ = A·x + B·v integrates it to
    x(t+) = x(t−) + B·Δw, which the FMU applies when it handles that event (netsim's
    integrators do the same, from `Inputs.impulses`). Returns (event indices, jumps).

    Raises
    ------
    InputError
        A drive with the derivative of an impulse (a second-derivative source of a waveform
        that jumps), which the state-space form cannot take.
    """
    n = B.shape[0]
    if not inputs.waves or not inputs.has_impulses(stop):
        return np.zeros(0, int), np.zeros((0, n))
    at, rows = [], []
    for i, t in enumerate(events.tolist()):
        imp = inputs.impulses(t, 2)
        if np.any(imp[1]):
            bad = names[int(np.flatnonzero(imp[1])[0])]
            raise InputError(f"fmu: the drive of {bad} carries the derivative of a Dirac"
                             f" impulse at t = {t:g} s (its waveform jumps), which an FMU"
                             " cannot take", net.where_element(net.elements[bad]),
                             "give the waveform a ramp instead of a jump")
        if np.any(imp[0]):
            at.append(i)
            rows.append(B @ imp[0])
    return np.array(at, int), np.array(rows, float).reshape(len(at), n)


def _probes_pos(net) -> Pos:
    """Where the netlist's probes are written (else the netlist)."""
    try:
        return net.doc.where("probes")
    except (AttributeError, KeyError, TypeError):
        return net.where()


def state_scales(model, stop: float, x0, jumps=((), ()), samples: int = 2000) -> np.ndarray:
    """Each state's size over 0..stop (the FMU's nominals, which scale the solver's absolute
    tolerance): the peak of |x| on a coarse exact-discretised run (inputs held over each of
    `samples` steps, the `jumps` (times, rows) added at the step they fall in), at least
    1e-12 of the largest; 1 for a network whose states stay 0."""
    from scipy.linalg import expm

    n, m = model.A.shape[0], model.B.shape[1]
    if n == 0:
        return np.zeros(0)
    x = np.asarray(x0, float).copy()
    peak = np.abs(x)
    if n <= 400:
        h = stop / samples
        M = np.zeros((n + m, n + m))
        M[:n, :n], M[:n, n:] = model.A * h, model.B * h
        E = expm(M)
        Ad, Bd = E[:n, :n], E[:n, n:]
        t = (np.arange(samples) + 0.5) * h
        V = model.input_signal(t) if m else np.zeros((0, samples))
        kicks = {}
        for tj, row in zip(*jumps):
            kicks.setdefault(min(int(tj / h), samples - 1), []).append(row)
        for k in range(samples):
            for row in kicks.get(k, ()):
                x = x + row
            x = Ad @ x + Bd @ V[:, k]
            np.maximum(peak, np.abs(x), out=peak)
    top = float(peak.max()) if np.all(np.isfinite(peak)) else 0.0
    if not top > 0.0:
        return np.ones(n)
    return np.maximum(peak, 1e-12 * top)
