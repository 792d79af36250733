"""A switched element's entry (extension B2) -> its values in SI, its waveform, or its law.

A switched type (a stop, a friction, a diode, a switch) has several parameters, listed in
its type's `parameters:` mapping in `components/` (the format is described there, in
translational.yaml): each one's unit, default, sign, whether it is a waveform or a word and
which model it belongs to. This module reads an element's entry by that data, then makes the
checks that join parameters, by kind (never by type name): a stop's range, a friction's
breakaway, an ideal diode's and a switch's two resistances. A diode with `model: shockley`
is a smooth law (B1) instead: a D-kind law element.
"""
from __future__ import annotations

import dataclasses
import math
import re

from ..errors import InputError
from ..read.spelling import suggest
from ..read.values import Values
from . import kinds

LAW_OF_MODEL = {"shockley": "is*(exp(v/(n*vt)) - 1)"}   # a word model that is a B1 law
_DEFAULTS = Values({})          # defaults are evaluated alone: netlist parameters cannot hide units


def switched_element(el, spec, vals: Values, what: str, base_dir: str) -> None:
    """Fill a switched element from its netlist entry, in place.

    Parameters
    ----------
    el : netsim.model.network.Element
        The element; gets `values` (name -> SI float, absent bounds ±inf, an absent r_off
        inf), `waveform` (a switch's `closed`, dimensionless) or, for a diode with
        `model: shockley`, the law kind and `law`.
    spec : LMap
        Its entry (keys already checked against its type's parameter names).
    vals : Values
        The netlist's parameters, to evaluate the values in.
    what : str
        ``"element NAME"``, for messages.
    base_dir : str
        The folder a waveform's table file is relative to.

    Raises
    ------
    InputError
        At the offending key: a value of the wrong unit or sign, a required one missing, a
        key of another model, an unknown model word, or a cross-check (lower ≥ upper,
        static < coulomb, r_off ≤ r_on, a stop without bounds).
    """
    et = el.etype
    params = dict(et.params)
    model = _model(params, spec, what)
    values = {}
    for name, ps in et.params:
        if "word" in ps:
            continue
        belongs = ps.get("for")
        if belongs is not None and belongs != model:
            if name in spec:
                raise _other_model(params, name, belongs, model, spec, what)
            continue
        if ps.get("waveform"):
            _waveform(el, name, ps, spec, vals, what, base_dir)
            continue
        value = _value(name, ps, spec, vals, what, values)
        if value is not None:
            values[name] = value
    for name, ps in et.params:          # the parameters that default to another one's value
        if "same_as" in ps and name not in values and (ps.get("for") in (None, model)):
            values[name] = values[str(ps["same_as"])]
    _CHECKS.get(et.kind, _no_check)(values, spec, what)
    if model in LAW_OF_MODEL:
        _law(el, model, values, spec, what)
        return
    el.values = values


def _model(params: dict, spec, what: str):
    """The element's word of its type's word parameter (a diode's `model`), or None."""
    for name, ps in params.items():
        if "word" not in ps:
            continue
        words = [str(w) for w in ps["word"]]
        if name not in spec:
            return str(ps.get("default", words[0]))
        given = spec[name]
        if not isinstance(given, str) or given not in words:
            shown = given if isinstance(given, str) else repr(given)
            raise InputError(f"{what} {name}: unknown {name} '{shown}'", spec.where(name),
                             suggest(shown, words) or "one of " + ", ".join(words))
        return given
    return None


def _other_model(params: dict, name: str, belongs: str, model: str, spec, what: str):
    """The error of a key that belongs to another model than the element's."""
    word = next(n for n, ps in params.items() if "word" in ps)
    own = [n for n, ps in params.items() if ps.get("for") == model]
    return InputError(f"{what}: '{name}' belongs to {word} {belongs}, this one is {model}",
                      spec.where_key(name),
                      f"with {word}: {model} it takes " + ", ".join(own) if own else None)


def _value(name: str, ps, spec, vals: Values, what: str, got: dict):
    """One parameter in SI: given (unit and sign checked), its default, or None (a
    `same_as` one, filled later); a required one missing is an error at the entry."""
    unit = str(ps.get("unit", ""))
    sign = ps.get("sign")
    if name in spec:
        return vals.si(spec[name], spec.where(name), f"{what} {name}", unit,
                       positive=sign == "positive", nonnegative=sign == "nonnegative")
    if ps.get("required"):
        raise InputError(f"{what}: missing parameter '{name}'" + (f" ({unit})" if unit else ""),
                         spec.pos)
    if "default" in ps:
        d = ps["default"]
        if isinstance(d, float) and math.isinf(d):
            return d
        return _DEFAULTS.si(d, ps.where("default"), f"default of {name}", unit)
    return None


def _waveform(el, name: str, ps, spec, vals: Values, what: str, base_dir: str) -> None:
    """A waveform parameter (a switch's `closed`) as a source's waveform, in its unit."""
    from .sources import build_waveform

    if name not in spec:
        if ps.get("required"):
            raise InputError(f"{what}: missing '{name}' (a waveform: {el.etype.name} closed where"
                             " it is > 0.5)" if name == "closed" else
                             f"{what}: missing '{name}' (a waveform)", spec.pos,
                             f"e.g. {name}: {{shape: step, at: 1 ms, value: 1}}")
        return
    el.waveform = build_waveform(spec[name], spec.where(name), vals, str(ps.get("unit", "")),
                                 f"{what} {name}", base_dir)


def _law(el, model: str, values: dict, spec, what: str) -> None:
    """A word model that is a smooth law of the across difference v (a Shockley diode): the
    element becomes a D-kind copy of its type, which `law_from_text` compiles the law for
    (giving the law kind, LAW_D), its constants the element's parameters alone."""
    from ..read.units import Quantity
    from .laws import law_from_text

    units = {name: str(ps.get("unit", "")) for name, ps in el.etype.params}
    env = {name: Quantity(v, units[name]) for name, v in values.items()}
    el.etype = dataclasses.replace(el.etype, kind=kinds.D)
    el.values = values
    law_from_text(el, LAW_OF_MODEL[model], env, spec.where("model"), what)


def _where(spec, *names):
    """The position of the first of `names` that the entry gives (else the entry's)."""
    for n in names:
        if n in spec:
            return spec.where(n)
    return spec.pos


def _stop(values: dict, spec, what: str) -> None:
    """A stop has a lower or an upper bound (or both), lower < upper."""
    lo, hi = values["lower"], values["upper"]
    if math.isinf(lo) and math.isinf(hi):
        raise InputError(f"{what}: a stop needs 'lower', 'upper' or both", spec.pos,
                         "the deflection of p relative to n at which a contact begins: below lower,"
                         " above upper")
    if lo >= hi:
        raise InputError(f"{what}: lower ≥ upper ({lo:g} ≥ {hi:g} in SI): the free range is"
                         " empty", _where(spec, "upper", "lower"),
                         "lower < upper: the stop is free between them")


def _friction(values: dict, spec, what: str) -> None:
    """A friction's breakaway is at least its sliding force: static ≥ coulomb."""
    if values["static"] < values["coulomb"]:
        raise InputError(f"{what}: static < coulomb ({values['static']:g} < "
                         f"{values['coulomb']:g} in SI)", _where(spec, "static", "coulomb"),
                         "the breakaway force 'static' is at least the sliding force"
                         " 'coulomb' (leave static out for static = coulomb)")


def _resistances(values: dict, spec, what: str) -> None:
    """On (closed) conducts better than off (open): r_off > r_on."""
    if "r_on" not in values:            # (a Shockley diode has neither)
        return
    if values["r_off"] <= values["r_on"]:
        raise InputError(f"{what}: r_off ≤ r_on ({values['r_off']:g} ≤ {values['r_on']:g}"
                         " ohm)", _where(spec, "r_off", "r_on"),
                         "r_on is the resistance when conducting, r_off (default inf) when not")


def _no_check(values: dict, spec, what: str) -> None:
    """A kind without cross-checks."""


_CHECKS = {kinds.STOP: _stop, kinds.FRICTION: _friction, kinds.DIODE: _resistances,
           kinds.SWITCH: _resistances}


# --- initial modes (B2): `initial: {state(E): MODE}` of a transient --------------------------

STATE_PATTERN = r"^\s*state\s*\(\s*([^()\s][^()]*?)\s*\)\s*$"   # (also the JSON Schema's)
_STATE = re.compile(STATE_PATTERN)
SET_BY_TIME = (kinds.SWITCH,)   # kinds whose mode the time fixes (a waveform): never `initial`


def initial_words() -> tuple:
    """Every mode word `initial: {state(E): MODE}` may set, over the switched kinds."""
    out = []
    for k in kinds.SWITCHED:
        if k not in SET_BY_TIME:
            out += [m for m in kinds.KINDS[k].modes if m not in out]
    return tuple(out)


def state_target(key) -> str | None:
    """The element name of an `initial:` key ``state(E)``, or None for any other key."""
    m = _STATE.match(key) if isinstance(key, str) else None
    return m.group(1) if m else None


def initial_mode(net, name: str, mode, key_pos, value_pos) -> str:
    """The mode word `initial: {state(NAME): mode}` sets, checked against the element.

    Parameters
    ----------
    net : netsim.model.network.Network
        The network the element must be in.
    name : str
        The element named in ``state(...)``.
    mode : object
        The value as written: one of the element's kind's modes.
    key_pos, value_pos : Pos
        Where the key and its value are, for messages.

    Raises
    ------
    InputError
        At the key: no such element, not a switched one, or a switch (its waveform fixes its
        state); at the value: a word that is not one of its kind's modes.
    """
    el = net.elements.get(name)
    switched = [e.name for e in net.elements.values() if e.kind in kinds.SWITCHED]
    if el is None:
        raise InputError(f"initial state({name}): no element '{name}'", key_pos,
                         suggest(name, switched) or (
                             "switched elements: " + ", ".join(switched) if switched else
                             "the network has no switched element (stop, friction, diode)"))
    if el.kind not in kinds.SWITCHED:
        law = " (a Shockley diode is a smooth law)" if el.kind == kinds.LAW_D and el.values else ""
        raise InputError(f"initial state({name}): {name} is a {el.etype.name}{law}, not a"
                         " switched element; it has no modes", key_pos,
                         suggest(name, switched) if switched else None)
    if el.kind in SET_BY_TIME:
        wave = next((n for n, ps in el.etype.params if ps.get("waveform")), "waveform")
        raise InputError(f"initial state({name}): a {el.etype.name}'s state is fixed by its"
                         f" waveform '{wave}'", key_pos,
                         f"set the value of '{wave}' at t = 0 instead")
    modes = kinds.KINDS[el.kind].modes
    if not isinstance(mode, str) or mode not in modes:
        shown = mode if isinstance(mode, str) else repr(mode)
        raise InputError(f"initial state({name}): a {el.etype.name} has no mode '{shown}'",
                         value_pos, suggest(shown, modes) or "modes: " + ", ".join(modes))
    return mode
