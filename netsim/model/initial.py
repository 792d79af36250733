"""A transient's `initial:`: the values it sets on states, the switched elements' modes
(`state(E): MODE`, B2) and `equilibrium` (B3), each checked where it is written."""
from __future__ import annotations

from ..errors import InputError, Pos
from ..read.spelling import suggest
from .kinds import A, LAW_A, T
from .library import domains
from .probes import GROUND

EQUILIBRIUM = "equilibrium"     # `initial: equilibrium`: start from the operating point (B3)
STORES = (A, LAW_A)             # what an across value may be set on: an across store


def read_initial(net, tr, spec, vals, resolve_probe) -> None:
    """`initial:`: probe values, switched elements' modes (``state(E): MODE``, B2) and
    ``equilibrium`` (B3: the word alone, or ``equilibrium: true`` among the values).
    `resolve_probe(net, text, pos)` reads a probe (analyses', passed in: it reads this)."""
    from .switched import initial_mode, state_target

    init = spec.get("initial") or {}
    if isinstance(init, str) and init.strip() == EQUILIBRIUM:
        tr.equilibrium = True
        return
    if not isinstance(init, dict):
        raise InputError("transient initial: expected a mapping such as {v(body): 0.1 m/s}"
                         " or the word equilibrium", spec.where("initial"),
                         suggest(init, (EQUILIBRIUM,)) if isinstance(init, str) else None)
    for text, value in init.items():
        p = init.where_key(text)
        if text == EQUILIBRIUM:
            if not isinstance(value, bool):
                raise InputError(f"initial {EQUILIBRIUM}: expected true or false", init.where(text))
            tr.equilibrium = value
            continue
        name = state_target(text)
        if name is not None:
            if name in tr.modes:
                raise InputError(f"initial state({name}): given twice", p)
            tr.modes[name] = initial_mode(net, name, value, p, init.where(text))
            continue
        pr = resolve_probe(net, text, p)
        _check_initial(net, pr, p)
        tr.initial.append((pr, vals.si(value, init.where(text), f"initial {pr.text}", pr.unit), p))


def _check_initial(net, pr, pos: Pos):
    """Initial values are allowed on states only: v of an A-kind node, f of a T-kind element, x."""
    ref = pr.ref
    if len(ref.targets) == 2:
        if ref.letter != "v" or not any(e.kind in STORES and set(e.nodes) == set(ref.targets)
                                        for e in net.elements.values()):
            raise InputError(f"initial {ref.text}: a difference can be set only as v(a,b) across"
                             f" a {_a_names(net)} between a and b", pos)
        return
    if not ref.element and ref.targets == (GROUND,):
        raise InputError(f"initial {ref.text}: ground is the reference (across 0, displacement 0)"
                         " and has no state", pos, "set the node the element is on instead")
    if ref.element and ref.letter == "x":
        return   # the integral of a through variable (charge, impulse) starts at this value
    if ref.letter == "a":
        raise InputError(f"initial {ref.text}: an acceleration is not a state", pos,
                         "set v(node) or x(node) instead")
    if ref.letter == "v":
        node = ref.targets[0]
        if not any(e.kind in STORES and node in e.nodes for e in net.elements.values()):
            raise InputError(f"initial {ref.text}: node '{node}' carries no {_a_names(net)}, so its"
                             " across variable is not a state", pos)
    if ref.letter == "f":
        el = net.elements[ref.targets[0]]
        if el.kind != T:
            raise InputError(f"initial {ref.text}: {el.name} is a {el.etype.name}; only"
                             " T-kind elements (springs, inductors) hold an initial through value", pos)


def _a_names(net) -> str:
    names = sorted({e.name for d in domains().values() for e in d.types.values() if e.kind == A})
    return "/".join(names)


def check_preload(net, tr):
    """Giving f(K) and an initial displacement of an end of K says the pre-load twice."""
    xs = {pr.ref.targets[0] for pr, _, _ in tr.initial if pr.ref.letter == "x"}
    for pr, _, pos in tr.initial:
        if pr.ref.letter == "f":
            el = net.elements[pr.ref.targets[0]]
            both = [n for n in el.nodes if n in xs]
            if both:
                raise InputError(f"initial {pr.text}: x({both[0]}) is set too, which already fixes the"
                                 f" initial force of {el.name} as p·(x0(p) − x0(n))", pos)
