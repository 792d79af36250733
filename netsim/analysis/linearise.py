"""A network linearised at a point (contract extension B3): what tf, ac and modes analyse
when the network has laws or switched elements.

`linearised(net, point)` is a copy of the network in which every law element is the linear
element of its type with the law's exact slope at the point (`Kind.law_gives` says how the
slope gives the kind's coefficient p, as `netsim.model.laws` does for a law that is linear),
and every switched element is its mode's linear element. The elements are found by kind in
`netsim.model.library` (the domain's type of kind T, D, or its across / through source),
never by type name:

====================  ===========================================================
element in mode       small-signal element (same name, same nodes)
====================  ===========================================================
law, slope s ≠ 0      the type's passive kind with p from s (negative s: legal, a
                      negative stiffness; its modes say unstable)
law, slope 0          open: a through source of 0
stop, contact         a spring of k ∥ (b > 0) a damper of b, named ``NAME[b]``
stop, free            open: a through source of 0
friction, stuck       short: an across source of 0 (its f is the holding force)
friction, sliding     a damper of b (b = 0: open)
diode / switch        r_on or r_off as a resistor; r = 0: short; r = ∞: open
====================  ===========================================================

A switch is in the state its ``closed`` gives at t = 0. The point is any object with the
fields of `netsim.analysis.operating_point.OperatingPoint` that this module reads:
``modes`` {E: MODE} and ``law_slopes`` {E: dg/dz} (or ``law_args`` {E: z}); `rest_point`
makes the rest state's. `linearise_for` is what the frequency commands call.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from ..errors import InputError, Pos, SimulationError
from ..model import kinds as K

__all__ = ["RestPoint", "Linearisation", "rest_point", "linearised", "linearise", "linearise_for",
           "linear_io", "needs_linearising", "slope_symbol", "AT_CHOICES"]

AT_CHOICES = ("operating_point", "rest")
_PASSIVE_OF = {law: passive for passive, law in K.LAWS.items()}    # LAW_T -> T, ...


@dataclass
class RestPoint:
    """The rest state as a point: every across, integral and through 0, each law's argument 0,
    each switched element in the mode the rest state gives it (`rest_modes`)."""

    across: dict = field(default_factory=dict)
    integral: dict = field(default_factory=dict)
    through: dict = field(default_factory=dict)
    modes: dict = field(default_factory=dict)
    law_slopes: dict = field(default_factory=dict)
    law_args: dict = field(default_factory=dict)


@dataclass
class Linearisation:
    """A linearised network and what it was linearised at.

    Attributes
    ----------
    net : Network
        The linear copy (`linearised`).
    at : str
        ``"operating_point"`` or ``"rest"``.
    slopes : dict
        Law element name -> (its slope's symbol ``dF_K1/dx``, the slope in SI, its unit).
    args : dict
        Law element name -> (its variable, its argument z at the point in SI, its unit).
    modes : dict
        Switched element name -> the mode it is linearised in.
    split : dict
        Element name -> the element added beside it (a damped stop in contact: ``S1[b]``).
    """

    net: object
    at: str
    slopes: dict
    args: dict
    modes: dict
    split: dict

    def line(self) -> str:
        """The first line of a report: ``linearised at the operating point: K1 x = 0.01 m,
        dF_K1/dx = 1000 N/m; S1 contact``."""
        items = []
        for name, (sym, s, unit) in self.slopes.items():
            var, z, zunit = self.args.get(name, ("", None, ""))
            shown = self.at != "rest" and z is not None
            arg = [f"{var} = {z:.6g} {zunit}".rstrip()] if shown else []
            items.append(f"{name} " + ", ".join(arg + [f"{sym} = {s:.6g} {unit}".rstrip()]))
        items += [f"{name} {mode}" for name, mode in self.modes.items()]
        where = "the operating point" if self.at == "operating_point" else "rest"
        return f"linearised at {where}: " + ("; ".join(items) or "nothing to linearise")

    def to_dict(self) -> dict:
        """The JSON fields: ``linearised_at`` and ``point``, the laws' slopes and arguments
        and the switched elements' modes there (SI)."""
        point = {"law_slopes": {n: s for n, (_sym, s, _u) in self.slopes.items()},
                 "law_args": {n: z for n, (_v, z, _u) in self.args.items() if z is not None},
                 "modes": dict(self.modes)}
        return {"linearised_at": self.at, "point": {k: v for k, v in point.items() if v}}

    def symbols(self) -> dict:
        """Element name -> (symbol text, slope): for `tf --symbolic`."""
        return {n: (sym, s) for n, (sym, s, _u) in self.slopes.items()}

    def check_probe(self, probe, pos: Pos | None = None) -> None:
        """An element probe of an element the linearisation split in two (a damped stop in
        contact: spring ∥ damper) would read one of them only: an input error."""
        ref = probe.ref
        if ref.letter in "fxa" and not ref.is_node and ref.targets[0] in self.split:
            name, other = ref.targets[0], self.split[ref.targets[0]]
            a, b = (self.net.elements[n].etype.name for n in (name, other))
            raise InputError(f"probe {probe.text}: at this point {name} is linearised as a"
                             f" {a} {name} ∥ a {b} {other}, so its {ref.letter}(...) is the"
                             " sum of two elements' probes", pos or probe.pos,
                             "probe the nodes across it instead")


def needs_linearising(net) -> bool:
    """True when the network has a law element or a switched element."""
    return any(el.kind in _PASSIVE_OF or el.kind in K.SWITCHED for el in net.elements.values())


def rest_modes(net) -> dict:
    """Each switched element's mode at rest (every across, integral and through 0): a stop is
    in contact when 0 lies beyond its range, a friction stuck, a diode on when vf < 0, a
    switch as its ``closed`` at t = 0."""
    from ..engine.switched.stamp import values

    out = {}
    for el in net.elements.values():
        if el.kind not in K.SWITCHED:
            continue
        v, modes = values(el), K.KINDS[el.kind].modes
        if el.kind == K.STOP:
            out[el.name] = "contact" if (v["upper"] < 0 or v["lower"] > 0) else "free"
        elif el.kind == K.FRICTION:
            out[el.name] = "stuck"
        elif el.kind == K.DIODE:
            out[el.name] = "on" if v["vf"] < 0 else "off"
        elif el.kind == K.SWITCH:
            out[el.name] = _switch_mode(el)
        else:                                       # (a future switched kind: its first mode)
            out[el.name] = modes[0]
    return out


def _switch_mode(el) -> str:
    """A switch's state at t = 0: closed where its waveform is > 0.5."""
    return "closed" if float(el.waveform(0.0)) > 0.5 else "open"


def rest_point(net) -> RestPoint:
    """The rest state of `net` as a point: each law's slope at argument 0 (its exact
    derivative, `LawCode`), the switched elements' `rest_modes`."""
    slopes, args = {}, {}
    for el in net.elements.values():
        if el.kind in _PASSIVE_OF:
            args[el.name] = 0.0
            slopes[el.name] = float(el.law(0.0)[1])
    return RestPoint(modes=rest_modes(net), law_slopes=slopes, law_args=args)


def slope_symbol(el) -> str:
    """The name of a law element's slope: ``dF_K1/dx`` (a spring's force law), ``dI_D1/dv``
    (a resistor's current, a Shockley diode), ``dQ_C1/dv`` (a capacitor's charge): the
    through symbol of its domain (or Q for an integral law) over its variable."""
    from ..model.library import domains

    kind = K.KINDS[el.kind]
    dom = domains()[el.etype.domain]
    if kind.law_gives == "integral":
        head = "Q"
    else:
        sym = str(dom.through.get("symbol") or "f")
        head = sym[:1].upper() + sym[1:]
    return f"d{head}_{el.name}/d{kind.law_of}"


def _slope_units(el) -> tuple:
    """(variable, its unit, the slope's unit) of a law element."""
    from ..model.laws import law_units

    var, var_unit, out_unit = law_units(el.etype)
    return var, var_unit, f"{out_unit}/{var_unit}" if var_unit else out_unit


def _type_of_kind(domain: str, kind: str, unit: str | None = None):
    """The library's type of `kind` in `domain` (a source: driven by its waveform itself, not
    controlled); with `unit`, the one whose parameter has that unit first."""
    from ..model.library import domains

    cands = [t for t in domains()[domain].types.values()
             if t.kind == kind and not t.control and not t.derivative and not t.params]
    if unit is not None:
        cands = sorted(cands, key=lambda t: str(t.unit) != str(unit))
    if not cands:
        raise SimulationError(f"the {domain} domain has no element type of kind {kind}, which"
                              " the linearisation needs")
    return cands[0]


def _with_slope(el, etype, slope: float):
    """`el` as the linear element of type `etype` (a passive kind) whose law has slope
    `slope` (through per variable, or integral per across): p from the slope as for a linear
    law, the type's parameter from p."""
    integral = K.KINDS[etype.kind].law_gives == "integral"
    # p = slope (an integral law) or 1/slope; the parameter is 1/p (reciprocal) or p: written
    # without the round trip through p, so a stop's k = 5e4 stays 5e4 exactly
    value = slope if integral != etype.reciprocal else 1.0 / slope
    return dataclasses.replace(el, etype=etype, value=value, law=None, waveform=None)


def _source(el, kind: str):
    """`el` as a source of 0 of its domain: `kinds.THROUGH_SOURCE` (open) or
    `kinds.ACROSS_SOURCE` (short)."""
    from ..model.waveforms import Constant

    et = _type_of_kind(el.etype.domain, kind)
    return dataclasses.replace(el, etype=et, value=None, law=None, waveform=Constant(0.0))


def _law_linear(el, slope: float):
    """A law element with slope `slope` at the point: its passive kind's element, or open."""
    if not math.isfinite(slope):
        raise SimulationError(f"element {el.name}: its law's slope at the point is {slope}"
                              " (not finite): it has no linearisation there")
    if slope == 0.0:
        return [_source(el, K.THROUGH_SOURCE)]
    etype = dataclasses.replace(el.etype, kind=_PASSIVE_OF[el.kind])
    return [_with_slope(el, etype, slope)]


def _param_unit(el, name: str) -> str:
    """The unit of a switched type's parameter `name`."""
    return str(dict(el.etype.params).get(name, {}).get("unit", ""))


def _switched_linear(el, mode: str) -> list:
    """A switched element in `mode` as its mode's linear element(s) (the module's table)."""
    from ..engine.switched.stamp import values

    v, dom = values(el), el.etype.domain
    if el.kind == K.STOP:
        if mode == "free":
            return [_source(el, K.THROUGH_SOURCE)]
        spring = _with_slope(el, _type_of_kind(dom, K.T, _param_unit(el, "k")), v["k"])
        if not v["b"]:
            return [spring]
        damper = _with_slope(el, _type_of_kind(dom, K.D, _param_unit(el, "b")), v["b"])
        return [spring, dataclasses.replace(damper, name=f"{el.name}[b]")]
    if el.kind == K.FRICTION:
        if mode == "stuck":
            return [_source(el, K.ACROSS_SOURCE)]
        if not v["b"]:
            return [_source(el, K.THROUGH_SOURCE)]
        return [_with_slope(el, _type_of_kind(dom, K.D, _param_unit(el, "b")), v["b"])]
    if el.kind in (K.DIODE, K.SWITCH):
        r = v["r_on"] if mode in ("on", "closed") else v["r_off"]
        if r == 0.0:
            return [_source(el, K.ACROSS_SOURCE)]
        if math.isinf(r):
            return [_source(el, K.THROUGH_SOURCE)]
        return [_with_slope(el, _type_of_kind(dom, K.D, _param_unit(el, "r_on")), 1.0 / r)]
    raise SimulationError(f"element {el.name}: no linearisation of a {el.kind} element")


def _slope_at(el, point) -> float:
    """The slope of `el`'s law at the point: `point.law_slopes`, else the exact derivative
    at `point.law_args`."""
    slopes = getattr(point, "law_slopes", None) or {}
    if el.name in slopes:
        return float(slopes[el.name])
    args = getattr(point, "law_args", None) or {}
    if el.name in args:
        return float(el.law(float(args[el.name]))[1])
    raise SimulationError(f"element {el.name}: the point gives no slope of its law")


def _mode_at(el, point) -> str:
    """The mode `el` is linearised in: a switch's at t = 0, else the point's."""
    if el.kind == K.SWITCH:
        return _switch_mode(el)
    modes = getattr(point, "modes", None) or {}
    if el.name not in modes:
        raise SimulationError(f"element {el.name}: the point gives no mode for it")
    return str(modes[el.name]).rstrip("+-")


def linearise(net, point, at: str = "operating_point") -> Linearisation:
    """`linearised` with what it was linearised at (`Linearisation`)."""
    elements, slopes, args, modes, split = {}, {}, {}, {}, {}
    for name, el in net.elements.items():
        if el.kind in _PASSIVE_OF:
            s = _slope_at(el, point)
            var, var_unit, unit = _slope_units(el)
            slopes[name] = (slope_symbol(el), s, unit)
            z = (getattr(point, "law_args", None) or {}).get(name)
            args[name] = (var, None if z is None else float(z), var_unit)
            new = _law_linear(el, s)
        elif el.kind in K.SWITCHED:
            modes[name] = _mode_at(el, point)
            new = _switched_linear(el, modes[name])
        else:
            new = [el]
        for e in new:
            if e.name in elements or (e.name != name and e.name in net.elements):
                raise InputError(f"element {name}: the linearisation needs the name {e.name}"
                                 " for its damper, which the netlist uses", net.where_element(el))
            elements[e.name] = e
        if len(new) > 1:
            split[name] = new[1].name
    lin = dataclasses.replace(net, elements=elements)
    return Linearisation(lin, at, slopes, args, modes, split)


def linearised(net, point):
    """A copy of `net` linearised at `point`: every law element its linear element with the
    law's exact slope there, every switched element its mode's linear element.

    Parameters
    ----------
    net : Network
        A loaded network.
    point : OperatingPoint or RestPoint
        Its ``modes`` {E: MODE} and ``law_slopes`` {E: dg/dz} (or ``law_args``).

    Returns
    -------
    Network
        The copy (its elements replaced; the original is untouched).
    """
    return linearise(net, point).net


def linear_io(net, at, inp, out, pos: Pos | None = None) -> tuple:
    """What a frequency analysis from a source to a probe of `net` works on: (its
    linearisation or None, the network to analyse, the input source's name, the output).

    A linear network is analysed as it is (`at` ignored, `inp` and `out` returned as given).
    One with laws or switched elements is linearised (`linearise_for`); its input is then
    resolved on the netlist's own network, so the sources of 0 that stand for open or
    shorted elements are never the default input, and an output the linearisation would
    split is an input error (`Linearisation.check_probe`). `out` may be a list of probes
    (texts or Probes): a list of Probes comes back.
    """
    lin = linearise_for(net, at, pos)
    if lin is None:
        return None, net, inp, out
    from .drive import output_probe, pick_source

    src, _j = pick_source(net, inp, pos)
    outs = out if isinstance(out, (list, tuple)) else [out]
    probes = [output_probe(lin.net, o, pos, src) for o in outs]
    for o, probe in zip(outs, probes):
        lin.check_probe(probe, pos if o is not None and not hasattr(o, "ref") else None)
    return lin, lin.net, src.name, probes if isinstance(out, (list, tuple)) else probes[0]


def linearise_for(net, at: str | None, pos: Pos | None = None) -> Linearisation | None:
    """The linearisation the frequency commands analyse, or None for a linear network
    (which they analyse as it is, whatever `at` says).

    Parameters
    ----------
    net : Network
    at : {"operating_point", "rest"} or None
        None: the operating point.
    pos : Pos, optional
        Where `at` was given, for messages.
    """
    if not needs_linearising(net):
        return None
    at = at or "operating_point"
    if at not in AT_CHOICES:
        raise InputError(f"--at must be one of {', '.join(AT_CHOICES)}, not {at!r}", pos)
    if at == "rest":
        return linearise(net, rest_point(net), "rest")
    try:
        from .operating_point import operating_point
    except ModuleNotFoundError as exc:  # (until that module is there)
        if exc.name != f"{__package__}.operating_point":
            raise
        raise SimulationError("the operating point is not available in this version of"
                              " netsim", pos, "use --at rest") from None
    return linearise(net, operating_point(net), "operating_point")
