"""An FMI 2.0 Model Exchange FMU of a linear network (`netsim fmu`).

The FMU is the network's exact reduced state-space model (`netsim.analysis.statespace`:
ẋ = A·x + B·v, y = C·x + D·v, input derivatives removed by a change of state), with

- the probes as its outputs (named as netsim writes them, ``v(body)``, with their units);
- the parameters fixed: their values are compiled into A, B, C, D (listed in comments);
- the start state from the netlist's transient (its ``initial:`` included), as `netsim run`;
- each source's drive compiled to C (`netsim.report.fmu_waves`: exact for every shape netsim
  has), its breakpoints in (0, stop] reported as time events so that the solver stops on
  them; or, for a source named in `external`, an FMU input variable (causality input) that
  carries the drive (a displacement source's velocity), its waveform dropped.

A drive's Dirac impulse (the velocity of a displacement that jumps by ΔY) is a jump of the
states by B·ΔY at that event. A network with nonlinear laws or switched elements has no such
model: an InputError at the element (exit 2), as is a drive with the derivative of an
impulse. An output that follows a drive's rate takes the drive's derivative as the input
(`rate_model`), where the drive is compiled and smooth enough; else it is refused too. `fmu_spec` builds the
description, `build_fmu` compiles and zips it (`netsim.report.fmu_build`).
"""
from __future__ import annotations

import hashlib
import os
import re
import time
import uuid
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, Pos

MAX_EVENTS = 2_000_000      # time events an FMU may carry (a fast pulse train over a long run)


@dataclass
class FmuSource:
    """One input of the model: a source's drive, compiled (`cfunc`) or an FMU input
    (`external`: its position among the FMU inputs)."""

    name: str
    label: str
    unit: str
    external: int | None = None
    cfunc: str = ""
    how: str = ""


@dataclass
class FmuSpec:
    """Everything an FMU of a network is made of (SI numbers, names, C of the waveforms)."""

    name: str
    identifier: str
    title: str
    file: str
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    x0: np.ndarray
    nominal: np.ndarray
    u0: np.ndarray
    sources: list
    outputs: list
    output_units: list
    output_notes: list
    events: np.ndarray
    jump_at: np.ndarray         # the events (indices) where the states jump, by
    jumps: np.ndarray           # these rows: B·Δw of a drive's Dirac impulse Δw·δ
    stop: float | None          # the transient's (None: the netlist has none)
    step: float | None
    rtol: float | None
    parameters: list
    waves_c: str
    notes: list = field(default_factory=list)
    guid: str = ""
    note: str = ""


@dataclass
class FmuResult:
    """What `build_fmu` wrote."""

    path: str
    spec: FmuSpec
    seconds: float
    compiler: str
    library: str


def identifier(name: str) -> str:
    """A C identifier from a netlist name (the FMU's modelIdentifier and library name)."""
    ident = re.sub(r"[^A-Za-z0-9_]", "_", name) or "model"
    return ident if re.match(r"[A-Za-z_]", ident) else "m_" + ident


def check_linear(net) -> None:
    """InputError at the first element with a nonlinear law or switched modes."""
    from ..model.kinds import SWITCHED

    for el in net.elements.values():
        if el.law is not None:
            raw = el.raw if hasattr(el.raw, "keys") else {}
            key = next((k for k in (el.etype.law, "model") if k and k in raw), None)
            what = f"{key}: {raw[key]}" if key == "model" else key or el.etype.name
            raise InputError(f"fmu: {el.name} has a nonlinear law ({what}): an FMU is"
                             " written for linear networks only", net.where_element(el, key),
                             "netsim run simulates it; a law linear in its variable (k1*x) or a"
                             " parameter value gives an FMU")
        if el.kind in SWITCHED:
            raise InputError(f"fmu: {el.name} is a switched element ({el.etype.name}): an FMU"
                             " is written for linear networks only", el.pos,
                             "netsim run simulates it with its events")


def fmu_spec(net, external=(), pos: Pos | None = None) -> FmuSpec:
    """The FMU of a loaded network.

    Parameters
    ----------
    net : Network
        Linear, with probes (the outputs); its transient analysis, if any, gives the start
        state, the span of the time events and the default experiment.
    external : sequence of str
        Sources exposed as FMU inputs instead of their waveforms.
    pos : Pos, optional
        Where `external` was written (the command line), for messages.

    Raises
    ------
    InputError
        Laws, switched elements, no probes, an unknown source, an output that
        follows an input's rate, a drive with the derivative of an impulse, too many events.
    """
    from ..analysis.drive import pick_source, sources
    from ..analysis.statespace import state_space
    from ..engine.signals import Inputs
    from .fmu_waves import CWaves
    from .spice_waves import describe

    check_linear(net)
    tr = net.analyses.get("transient")
    if not net.probes:
        raise InputError("fmu: the netlist has no probes, and they are the FMU's outputs",
                         net.where(), "add probes: [v(NODE), ...] or give --probe")
    ext = list(dict.fromkeys(external))
    for name in ext:
        pick_source(net, name, pos or Pos("<command line>"))
    names = [s.name for s in sources(net)]
    model = rate_model(net, names, ext, tr)
    cols = [j for j, nm in enumerate(names) if nm not in ext]
    internal = [model.waves[j] for j in cols]
    inputs = Inputs(internal)
    horizon = event_horizon(net, tr, internal)
    events = np.asarray(inputs.breakpoints(horizon) if internal else [], float)
    jump_at, jumps = impulse_jumps(net, inputs, events, model.B[:, cols], [names[j] for j in cols],
                                   horizon)
    cw = CWaves(tr.stop if tr is not None else None, tr.rtol if tr is not None else None)
    srcs = []
    for j, (nm, label, unit, w, q) in enumerate(zip(names, model.input_labels, model.input_units,
                                                    model.waves, model.orders)):
        if nm in ext:
            srcs.append(FmuSource(nm, label, unit, external=ext.index(nm)))
            continue
        n_notes = len(cw.notes)
        fn = cw.input_function(j, w, q, f"{label} of source {nm}")
        how = cw.notes[-1] if len(cw.notes) > n_notes else f"{describe(w)} compiled to C exactly"
        srcs.append(FmuSource(nm, label, unit, cfunc=fn, how=how))
    x0 = np.asarray(model.x0, float)
    if tr is not None and getattr(tr, "equilibrium", False):
        x0 = x0 + equilibrium_shift(net, tr, model.outputs, x0.size)
    u = model.input_signal(np.array([0.0]))[:, 0]
    u0 = np.array([u[names.index(nm)] for nm in ext], float)
    nominal = state_scales(model, tr.stop, x0, (events[jump_at], jumps)) if tr is not None \
        else np.ones(x0.size)
    spec = FmuSpec(
        name=net.name, identifier=identifier(net.name), title=net.title or net.name,
        file=os.path.basename(str(net.file)), A=model.A, B=model.B, C=model.C, D=model.D,
        x0=x0, nominal=nominal, u0=u0, sources=srcs,
        outputs=list(model.outputs), output_units=list(model.output_units),
        output_notes=[f"probe {p} of {net.name}" for p in model.outputs], events=events,
        jump_at=jump_at, jumps=jumps,
        stop=float(tr.stop) if tr is not None else None,
        step=float(tr.step) if tr is not None else None,
        rtol=float(tr.rtol) if tr is not None else None,
        parameters=[(k, str(v)) for k, v in net.parameters.items()], waves_c=cw.text(),
        notes=list(cw.notes))
    spec.note = _note(spec)
    return spec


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


def _note(spec: FmuSpec) -> str:
    """The modelDescription's comment: what the FMU is and what is fixed."""
    pars = ", ".join(f"{k} = {v}" for k, v in spec.parameters) or "none"
    ins = "; ".join(f"{s.name} ({s.label}): " + ("FMU input" if s.external is not None else s.how)
                    for s in spec.sources) or "none"
    span = f"(0, {spec.stop:g}] s" if spec.stop is not None else "t > 0"
    return (f"netsim fmu of {spec.file}: the exact reduced state-space model, {spec.A.shape[0]}"
            f" states. Parameters fixed (compiled into A, B, C, D): {pars}. Inputs: {ins}."
            f" Time events: {len(spec.events)} waveform breakpoints in {span}.")


def equilibrium_shift(net, tr, outputs, n: int) -> np.ndarray:
    """What ``transient: {initial: equilibrium}`` adds to the start state: the reduced start
    from the static equilibrium (as `netsim run` starts, `engine.static_modes.
    start_at_equilibrium`) less the one from rest. `state_space` starts from rest (its x0 is
    that start less the inputs' share, which does not depend on where the stores start), so
    the difference carries over to its coordinates as it is.

    (When `netsim.analysis.statespace.state_space` honours `equilibrium` itself this is to
    go: tests/report/test_fmu.py's rail2dof_gravity case then fails, by twice the shift.)
    """
    from ..engine.reduce import consistent_start
    from ..engine.signals import Inputs, prepare
    from ..engine.static_modes import start_at_equilibrium
    from ..model.analyses import resolve_probe

    probes = [resolve_probe(net, p, net.where()) for p in outputs]
    prep = prepare(net, probes, tr.initial)
    red, system = prep.red, prep.system
    need = max(len(red.Wk), len(red.Hk))
    inputs = Inputs(system.inputs)
    ud = [inputs.at(0.0, k) for k in range(need)]
    rest = consistent_start(red, system.x0, ud, system.e0)
    start_at_equilibrium(net, system, tr.initial)
    eq = consistent_start(red, system.x0, ud, system.e0)
    shift = np.zeros(n)
    shift[:rest.size] = eq - rest
    return shift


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


def build_fmu(net, path: str, external=(), *, cc: str | None = None,
              pos: Pos | None = None) -> FmuResult:
    """Write the FMU of `net` to `path` (a .fmu zip, atomically).

    Parameters
    ----------
    net : Network
    path : str
        The .fmu file.
    external : sequence of str
        Sources exposed as FMU inputs.
    cc : str, optional
        The C compiler (default: $CC, else cc, gcc or clang on the PATH).

    Returns
    -------
    FmuResult
        The path, the spec, the build time (s), the compiler and the library's member name.
    """
    from .fmu_build import write_fmu
    from .fmu_c import c_source
    from .fmu_xml import model_description

    t0 = time.perf_counter()
    spec = fmu_spec(net, external, pos)
    spec.guid = "@GUID@"
    draft = c_source(spec)
    spec.guid = "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, "netsim-fmu:" + hashlib.sha256(
        draft.encode()).hexdigest())) + "}"
    source = c_source(spec)
    info = write_fmu(path, model_description(spec), source, spec.identifier, cc)
    return FmuResult(path, spec, time.perf_counter() - t0, info["compiler"], info["library"])
