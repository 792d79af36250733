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
(`netsim.report.fmu_model.rate_model`), where the drive is compiled and smooth enough;
else it is refused too. `fmu_spec` builds the description (with `netsim.report.fmu_model`:
events, jumps, start, nominals), `build_fmu` compiles and zips it (`netsim.report.fmu_build`).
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
    from ..engine.signals import Inputs
    from .fmu_model import event_horizon, impulse_jumps, rate_model, state_scales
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
    x0 = np.asarray(model.x0, float)     # the transient's start (its equilibrium too)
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


def _note(spec: FmuSpec) -> str:
    """The modelDescription's comment: what the FMU is and what is fixed."""
    pars = ", ".join(f"{k} = {v}" for k, v in spec.parameters) or "none"
    ins = "; ".join(f"{s.name} ({s.label}): " + ("FMU input" if s.external is not None else s.how)
                    for s in spec.sources) or "none"
    span = f"(0, {spec.stop:g}] s" if spec.stop is not None else "t > 0"
    return (f"netsim fmu of {spec.file}: the exact reduced state-space model, {spec.A.shape[0]}"
            f" states. Parameters fixed (compiled into A, B, C, D): {pars}. Inputs: {ins}."
            f" Time events: {len(spec.events)} waveform breakpoints in {span}.")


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
