"""The warnings of `netsim check`: things that are legal in a netlist but probably not meant.

Each function takes a loaded network and returns a list of `netsim.errors.Note` (the
position, the message, a hint), in the order `netsim check` prints them:

* a parameter that nothing uses;
* a node that only one element touches (a connection missing?), or one joined only by
  dissipators (an algebraic node; a tiny store there makes the system stiff);
* a value more than `SUSPICIOUS` times away from the median of its element type;
* time scales that span more than `STIFF_RATIO` (a stiff system);
* an across source that is non-zero at t = 0 directly across an across store (the source
  wins at t = 0, no impulse is simulated), or one whose waveform jumps while its
  derivative drives the node (an impulse);
* a thermal network that would start at 0 K (ground is absolute zero: a heat capacity with
  no initial temperature starts there);
* too few output points to see anything, or very many; very many smooth segments.
"""
from __future__ import annotations

import math

from ..errors import Note
from ..model import kinds
from .check_states import states
from .si import fmt

SUSPICIOUS = 1000.0     # a value this many times away from its type's median is suspicious
STIFF_RATIO = 1e4       # time scales spanning more than this make the system stiff
MIN_POINTS, MANY_POINTS = 20, 1_000_000   # output points: too few to see, very many
# keys whose values are names or files, never expressions over parameters
_NOT_VALUES = {"type", "nodes", "part", "ports", "shape", "file", "domain", "method", "input",
               "output", "outputs", "derivative", "control", "inductors"}


def where(net, el, key=None):
    """Where a warning about element `el` should point (see `Network.where_element`)."""
    return net.where_element(el, key)


def _expr_names(raw, names) -> set:
    """Parameter names a raw YAML value reads (strings parsed as expressions, recursively)."""
    from ..read.expr import ExprError, parse

    if isinstance(raw, str):
        try:
            return parse(raw, names).names()
        except ExprError:
            return set()
    out = set()
    if isinstance(raw, dict):
        table = raw.get("shape") == "table"
        for k, v in raw.items():
            if k not in _NOT_VALUES and not (table and k in ("time", "value")):
                out |= _expr_names(v, names)
    elif isinstance(raw, list):
        for v in raw:
            out |= _expr_names(v, names)
    return out


def _law_variable(entry) -> set:
    """{the variable} of an element entry that gives a law (B1: x or v, which hides a
    parameter of that name there, so the law does not use it), else the empty set. (A
    parameter the entry reads outside its law is found apart, in its other keys.)"""
    from ..model.library import element_types

    et = element_types().get(entry.get("type")) if isinstance(entry, dict) else None
    if et is None or not et.law or et.law not in entry:
        return set()
    var = kinds.KINDS[et.kind].law_of
    rest = {k: v for k, v in entry.items() if k != et.law}
    return {var} - _expr_names(rest, {var})


def unused_parameters(net) -> list:
    """Warnings for parameters that no element, analysis, scale or other parameter reads."""
    doc, names = net.doc, set(net.parameters)
    params = doc.get("parameters") or {}
    used = set()
    for k, v in params.items():
        used |= _expr_names(v, names) - {k}
    for key in ("analyses", "scale"):
        if key in doc:
            used |= _expr_names(doc[key], names)
    elems = doc.get("elements")
    for entry in (elems.values() if isinstance(elems, dict) else ()):
        used |= _expr_names(entry, names) - _law_variable(entry)
    for ins in (doc.get("analyses") or {}).values() if isinstance(doc.get("analyses"), dict) else ():
        if isinstance(ins, dict) and isinstance(ins.get("initial"), dict):
            used |= _expr_names(list(ins["initial"].values()), names)
    return [Note(params.where_key(k), f"parameter '{k}' is not used by any element, analysis or"
                 " other parameter", "fine if it is there for information")
            for k in params if k not in used]


def node_warnings(net) -> list:
    """Nodes touched by one element only, and nodes joined only by D-kind elements."""
    touching = {n: [] for n in net.nodes}
    for el in net.elements.values():
        for n in dict.fromkeys(el.nodes):     # a coupler's four nodes may repeat one
            if n in touching:
                touching[n].append(el)
    out = []
    for n, els in touching.items():
        if len(els) == 1:
            el = els[0]
            out.append(Note(where(net, el, "nodes"), f"node '{n}' is connected to {el.name} only",
                            "is a connection missing? a misspelt node name makes a new node"))
        elif all(e.kind == kinds.D for e in els):
            names = ", ".join(e.name for e in els)
            types = "/".join(sorted({e.etype.name + "s" for e in els}))
            out.append(Note(where(net, els[0], "nodes"),
                            f"node '{n}' is joined only by {types} ({names}): its across variable"
                            " follows the others instantly (an algebraic node, no state)",
                            "right for a massless joint; a small mass or capacitor added there"
                            " instead would make the system stiff"))
    return out


def time_scales(net) -> list:
    """(seconds, node, what) of each node: A/D relaxation, 1/omega of A/T, D/T relaxation."""
    sums = {n: {k: 0.0 for k in kinds.PASSIVE} for n in net.nodes}
    st = states(net)
    fixed = {name for _, name in st["fixed_across"] + st["fixed_through"]}
    for el in net.elements.values():
        if el.kind in kinds.PASSIVE and el.p and el.name not in fixed:
            c = el.p if el.kind == kinds.A else 1.0 / el.p
            for n in el.nodes:
                if n in sums:
                    sums[n][el.kind] += c
    out = []
    for n, s in sums.items():
        a, t, d = s[kinds.A], s[kinds.T], s[kinds.D]
        if a and d:
            out.append((a / d, n, "store against dissipation"))
        if a and t:
            out.append((math.sqrt(a / t), n, "oscillation, 1/omega"))
        if not a and t and d:
            out.append((d / t, n, "massless joint, dissipator against store"))
    return [x for x in out if x[0] > 0 and math.isfinite(x[0])]


def stiffness(net) -> list:
    """A warning when the node time scales span more than STIFF_RATIO (for a network with
    couplers, controlled sources or couplings, the time scales of the exact reduction)."""
    st = states(net)
    if st["method"] == "reduction":
        return _stiff_reduced(net, st["scales"])
    ts = time_scales(net)
    if len(ts) < 2:
        return []
    lo, hi = min(ts), max(ts)
    if hi[0] / lo[0] <= STIFF_RATIO:
        return []
    at = next((e for e in net.elements.values() if lo[1] in e.nodes), None)
    pos = where(net, at) if at else net.where()
    return [Note(pos, f"time scales span {hi[0] / lo[0]:.3g}x, from {fmt(lo[0], 's')} at node"
                 f" '{lo[1]}' ({lo[2]}) to {fmt(hi[0], 's')} at node '{hi[1]}': the system is stiff",
                 "check the values at those nodes; a tiny mass or capacitor can simply go, netsim"
                 " handles massless nodes exactly")]


def _stiff_reduced(net, scales) -> list:
    """The stiffness warning from the time scales 1/|λ| of the reduced system's eigenvalues
    (node sums mean nothing across a gear or a motor)."""
    if len(scales) < 2 or scales[-1] / scales[0] <= STIFF_RATIO:
        return []
    lo, hi = scales[0], scales[-1]
    return [Note(net.where(), f"time scales span {hi / lo:.3g}x, from {fmt(lo, 's')} to"
                 f" {fmt(hi, 's')} (eigenvalues of the reduced system): the system is stiff",
                 "check the values of the smallest stores; netsim handles massless nodes exactly")]


def suspicious_values(net) -> list:
    """Values more than SUSPICIOUS times away from the median of their element type."""
    by_type = {}
    for el in net.elements.values():
        if el.etype.param and el.value and el.value > 0:
            by_type.setdefault(el.etype.name, []).append(el)
    out = []
    lim = math.log10(SUSPICIOUS)
    for tname, els in by_type.items():
        if len(els) < 2:
            continue
        logs = sorted(math.log10(e.value) for e in els)
        mid = len(logs) // 2
        med = logs[mid] if len(logs) % 2 else 0.5 * (logs[mid - 1] + logs[mid])
        unit = els[0].etype.unit
        if len(els) == 2:
            a, b = sorted(els, key=lambda e: e.value)
            if math.log10(b.value / a.value) > lim:
                out.append(Note(where(net, b, b.etype.param),
                                f"{b.name} = {fmt(b.value, unit)} is {b.value / a.value:.3g}x"
                                f" {a.name} = {fmt(a.value, unit)}: is one of them in the wrong unit?"))
            continue
        for e in els:
            dev = math.log10(e.value) - med
            if abs(dev) > lim:
                ratio = 10 ** abs(dev)
                out.append(Note(where(net, e, e.etype.param),
                                f"{e.name} = {fmt(e.value, unit)} is {ratio:.3g}x"
                                f" {'larger' if dev > 0 else 'smaller'} than the typical {tname}"
                                f" here ({fmt(10 ** med, unit)}): a wrong unit prefix?"))
    return out


def source_at_start(net) -> list:
    """Across sources that are non-zero at t = 0 directly across an A-kind element."""
    from ..model.library import domains

    out = []
    for src in net.elements.values():
        if src.kind != kinds.ACROSS_SOURCE or src.waveform is None:
            continue
        try:
            v0 = float(src.waveform(0.0, src.etype.derivative))
        except Exception:  # noqa: BLE001 - a waveform the engine rejects later
            continue
        if v0 == 0.0 or not math.isfinite(v0):
            continue
        for el in net.elements.values():
            if el.kind == kinds.A and set(el.nodes) == set(src.nodes):
                unit = domains()[src.domain].across["unit"]
                out.append(Note(where(net, src, "waveform"),
                                f"{src.name} is {v0:.4g} {unit} at t = 0, directly"
                                f" across {el.name}: the source wins at t = 0 (no impulse is simulated)",
                                "start the waveform at 0 to see the network take it up"))
    return out + thermal_at_zero(net)


def thermal_at_zero(net) -> list:
    """Heat capacities whose node the transient starts at 0 K: in the thermal domain ground is
    absolute zero (so that T reads in kelvin), and a store without an `initial:` value starts
    at 0, which is legal but almost never meant (a Simscape or Modelica user gives every
    thermal mass a start temperature). A node held by a temperature source, or given by a
    `v`/`T` of itself in `initial:`, is not flagged. (Called from `source_at_start`: both are
    about the state the run starts from.)"""
    tr = net.analyses.get("transient")
    if tr is None:
        return []
    given = {pr.ref.targets[0] for pr, _, _ in tr.initial
             if pr.ref.letter == "v" and not pr.ref.element and len(pr.ref.targets) == 1}
    held = {n for s in net.elements.values() if s.kind == kinds.ACROSS_SOURCE and "ground" in s.nodes
            for n in s.nodes}
    cold = [el for el in net.elements.values()
            if el.kind == kinds.A and el.domain == "thermal"
            and any(n != "ground" and n not in given and n not in held for n in el.nodes)]
    if not cold:
        return []
    nodes = list(dict.fromkeys(n for el in cold for n in el.nodes if n != "ground"))
    spec = tr_spec(net)
    pos = spec.where("initial") if spec is not None and "initial" in spec else (tr.pos or net.where())
    names = ", ".join(el.name for el in cold)
    return [Note(pos, f"the thermal network starts at 0 K: {names} ({', '.join(nodes)}) has no"
                      " initial temperature, and ground is absolute zero",
                 f"give it one, e.g. initial: {{T({nodes[0]}): 20 degC}}")]


def tr_spec(net):
    """The netlist's `transient:` mapping (for positions), or None."""
    an = net.doc.get("analyses")
    spec = an.get("transient") if hasattr(an, "get") else None
    return spec if hasattr(spec, "where") else None


def impulses(net) -> list:
    """Across sources whose waveform jumps while its derivative drives the node (a displacement
    step): the network takes an impulse there, as the textbook base-step response."""
    import itertools

    import numpy as np

    from ..model.library import domains
    from ..model.waveforms import Derived

    tr = net.analyses.get("transient")
    stop = tr.stop if tr is not None else None
    out = []
    for src in net.elements.values():
        d = src.etype.derivative if src.waveform is not None else 0
        if src.kind != kinds.ACROSS_SOURCE or not d or stop is None:
            continue
        bps = np.fromiter(itertools.islice(src.waveform.iter_breakpoints(stop), 1000), float)
        bps = bps[(bps > 0) & (bps < stop)]
        dws = Derived(src.waveform, derivative=d).antijump(bps, -1)
        hit = np.flatnonzero(dws)
        if hit.size:
            b, dw = bps[hit[0]], dws[hit[0]]
            unit = domains()[src.domain].across["unit"].split("/")[0]
            out.append(Note(where(net, src, "waveform"),
                            f"{src.name} jumps by {dw:.4g} {unit} at t = {b:.6g} s: springs on its"
                            " node deflect at once and dampers pass an impulse (b times the jump)"))
    return out


def run_size(net) -> list:
    """Too few output points to see anything, or very many (memory, CSV)."""
    tr = net.analyses.get("transient")
    if tr is None:
        return []
    from ..model.analyses import grid_points

    points = grid_points(tr.start, tr.step, tr.stop)
    probes = max(len(net.probes), 1)
    pos = tr.pos or net.where()
    if points < MIN_POINTS:
        return [Note(pos, f"only {points} output points from {tr.start:g} to {tr.stop:g} s: curves"
                          " and RMS values will be coarse", f"a step of {tr.stop / 200:.3g} s gives 200")]
    if points > MANY_POINTS:
        mem = points * (probes + 1) * 8 * 3
        csv = points * (probes + 1) * 22
        return [Note(pos, f"{points:.3g} output points × {probes} probes: about {mem / 2**20:,.0f} MiB"
                          f" of memory and a {csv / 2**20:,.0f} MiB CSV", "a larger step keeps it small")]
    return []


def segments(net) -> list:
    """How many smooth segments between source breakpoints (pulse corners, pwl points) a run
    will have, when very many (transient.MANY_SEGMENTS); beyond transient.MAX_SEGMENTS the
    run is refused (an InputError at the waveform), as `netsim run` refuses it."""
    from ..engine.transient import MANY_SEGMENTS, refuse_many_segments

    tr = net.analyses.get("transient")
    if tr is None:
        return []
    n, srcs = refuse_many_segments(net, tr.stop)
    if n <= MANY_SEGMENTS:
        return []
    c, el = srcs[0]
    return [Note(where(net, el, "waveform"), f"the run will integrate about {n:,} smooth segments"
                 f" between source breakpoints one by one ({el.name}'s waveform has {c:,}): it"
                 " will be slow", "a larger period or a shorter stop")]
