"""The network's side of a frequency analysis: which source is the input (`pick_source`),
what it drives (`drive_label`), which probe is the output (`output_probe`), the units of
their ratio (`ratio_unit`) and the words for a network's stages (`stage_labels`: the
library's element types by kind, so an RLC network's stage is not called a mass).

Input convention
----------------
The input of G(s) is the source's *drive*: the across variable an across source imposes
(velocity, voltage) or the through variable a through source drives (force, current), i.e.
the column of B. A ``displacement_source`` therefore counts as the velocity it imposes,
``v(rail) = s·Y(s)``: for the rail model ``--output v(body)`` gives v(body)/v(rail), which is
exactly the paper's eq. (22) X1(s)/Y(s) (a ratio of velocities equals the ratio of the
displacements), ``--output x(body)`` gives X1/(s·Y) (one more pole, at 0), and the electrical
mobility analog (a voltage source, 1 V per m/s) has the very same G(s) probe by probe. With
``input_as="waveform"`` the input is instead the source's own waveform quantity (the
displacement Y for a displacement_source: G is multiplied by s); then x(body) gives eq. (22).
"""
from __future__ import annotations

from ..errors import InputError, Pos
from ..model.kinds import ACROSS_SOURCE, SOURCES, A, D, T

STAGE_ROLES = {"mass": A, "spring": T, "damper": D}   # a stage's role -> the kind playing it


def sources(net) -> list:
    """The source elements of a network, in netlist order (= the columns of B)."""
    return [el for el in net.elements.values() if el.kind in SOURCES]


def pick_source(net, name=None, pos: Pos | None = None):
    """The source named `name`, or the network's only source; InputError otherwise.

    Returns
    -------
    (Element, int)
        The source and its column of B.
    """
    srcs = sources(net)
    names = [e.name for e in srcs]
    pos = pos or net.where()
    if name is None:
        if len(srcs) == 1:
            return srcs[0], 0
        if not srcs:
            raise InputError("the network has no source, so it has no transfer function",
                             net.where(), "add a source such as a force_source or voltage_source")
        raise InputError(f"the network has {len(srcs)} sources ({', '.join(names)}): say which"
                         " one is the input", pos, f"use --input {names[0]} (or input: {names[0]})")
    if name not in names:
        from ..read.spelling import suggest

        what = "is not a source" if name in net.elements else "is not an element"
        raise InputError(f"input '{name}' {what}; sources: {', '.join(names) or 'none'}", pos,
                         suggest(name, names))
    return srcs[names.index(name)], names.index(name)


def drive_label(net, src) -> tuple:
    """(probe text, ASCII unit) of what a source drives, in its domain's own symbols: the
    across it imposes for an across source (``v(in)``, ``w(shaft)``, ``p(ch)``), its through
    variable for a through source (``f(F1)``, ``i(I1)``, ``tau(M)``, ``q(Q)``)."""
    from ..model.library import domains

    dom = domains()[src.domain]
    if src.kind == ACROSS_SOURCE:
        p, n = src.nodes
        sym = dom.across.get("symbol") or "v"
        return (f"{sym}({p})" if n == "ground" else f"{sym}({p},{n})"), dom.probe_unit("v")
    return f"{dom.through.get('symbol') or 'f'}({src.name})", dom.probe_unit("f")


def output_probe(net, output, pos, src=None):
    """The output Probe; default: the first probe of the netlist that is not the input itself
    (a probe of the nodes an across source drives)."""
    from ..model.analyses import resolve_probe

    if output is None:
        if not net.probes:
            raise InputError("no output probe given and the netlist has none", pos,
                             "use --output v(NODE)")
        driven = set(src.nodes) if src is not None and src.kind == ACROSS_SOURCE else set()
        for pr in net.probes:
            if not (pr.ref.is_node and set(pr.ref.targets) <= driven | {"ground"}):
                return pr
        return net.probes[0]
    if hasattr(output, "ref"):
        return output
    return resolve_probe(net, output, pos or Pos("<command line>"))


def ratio_unit(out: str, inp: str) -> str:
    """``out/inp``, each side in parentheses where it holds a product or quotient
    (``(rad/s)/V``, ``m/(m/s)``); "1" for equal units."""
    if out == inp:
        return "1"
    if not inp:
        return out
    num = f"({out})" if "/" in out else out
    return f"{num}/({inp})" if any(c in inp for c in "*/") else f"{num}/{inp}"


def stage_labels(domain: str) -> dict:
    """The words for a stage of `domain` (a `stages` entry's element's domain): each role
    ("mass", "spring", "damper") -> the library's element type of that kind there, e.g.
    {"mass": "capacitor", "spring": "inductor", "damper": "resistor"} for electrical.

    A domain with no type (or several) of a kind keeps the role's own word.
    """
    from ..model.library import domains

    types = domains()[domain].types
    out = {}
    for role, kind in STAGE_ROLES.items():
        names = [name for name, t in types.items() if t.kind == kind]
        out[role] = names[0] if len(names) == 1 else role
    return out
