"""What `netsim check` says of laws and switched elements (contract extension B).

* A law element (B1) is listed with its law as written (`law_text`), from its own entry
  (for an element of a part, the part's entry: `Element.raw` is that); a law that is linear
  in its variable is the linear element, listed with its value and its law.
* A switched element (B2) is listed with the values its entry gives, in their units, from
  its type's `parameters:` data (`switched_text`): ``k 1e+05 N/m, upper 5 mm``,
  ``closed: pulse waveform``; with the mode `initial: state(E)` starts it in.
* The states of a switched network depend on the modes (`EFFECT` says how, kind by kind):
  `netsim.report.check_states.mode_states` counts them in the modes the run starts in.

Light at import (no numpy): `netsim.report.check_text` imports it.
"""
from __future__ import annotations

import math
import re

from ..model import kinds
from .si import fmt as _si_fmt

# what each switched kind does to the states, in words (`netsim check` prints the ones met)
EFFECT = {
    kinds.STOP: "a stop adds its deflection d = x(p) - x(n) as a state (a spring's, in contact)",
    kinds.FRICTION: "a stuck friction fixes v(p) - v(n) = 0 (an across source) and may remove"
                    " a state",
    kinds.DIODE: "a conducting ideal diode with r_on = 0 fixes v(p) - v(n) = vf and may remove"
                 " a state",
    kinds.SWITCH: "a closed switch with r_on = 0 fixes v(p) - v(n) = 0 and may remove a state",
}


def fmt(value: float, unit: str) -> str:
    """`netsim.report.si.fmt`, with a length below 1 m in mm or um (a stop's ``upper 5 mm``)
    and exponents written short (``1e5 N/m``)."""
    if unit == "m" and value and math.isfinite(value) and abs(value) < 1:
        scale, pre = (1e-3, "mm") if abs(value) >= 1e-3 else (1e-6, "um")
        text = f"{value / scale:.4g} {pre}"
    else:
        text = _si_fmt(value, unit)
    return re.sub(r"e([+-])0*(\d)", lambda m: "e" + ("-" if m[1] == "-" else "") + m[2], text)


def _raw(el) -> dict:
    """The element's entry as written (a mapping; {} when there is none)."""
    return el.raw if hasattr(el.raw, "get") else {}


def is_switched(el) -> bool:
    """Is `el` a switched element (stop, friction, ideal diode, switch)?"""
    return bool(kinds.KINDS[el.kind].modes)


def is_law(el) -> bool:
    """Does `el` carry a law (B1): a nonlinear law kind, or a law written for a linear
    element (``force: k1*x``), or a diode with a smooth word model (Shockley)?"""
    key = el.etype.law
    return el.kind in kinds.LAWS.values() or bool(key and key in _raw(el))


def law_of(el) -> str:
    """The law as written (``k1*x + k3*x^3``), or the law a word model stands for (a
    Shockley diode's ``is*(exp(v/(n*vt)) - 1)``); '' when there is none."""
    key = el.etype.law
    raw = _raw(el)
    if key and key in raw:
        return str(raw[key])
    model = raw.get("model")
    if isinstance(model, str):
        from ..model.switched import LAW_OF_MODEL

        return LAW_OF_MODEL.get(model, "")
    return ""


def law_text(el) -> str:
    """What `check` lists for a law element: ``force: k1*x + k3*x^3 (nonlinear law)``; a
    linear law with the value it stands for (``400 N/m, force: k1*x (linear law)``); a
    Shockley diode with its model, law and parameters."""
    key, law = el.etype.law, law_of(el)
    if el.values and not key or (key and key not in _raw(el)):     # a word model's law
        model = _raw(el).get("model", "?")
        return f"{model}: {law}" + (f", {given}" if (given := switched_text(el)) else "")
    if el.law is None and el.value is not None:
        return f"{fmt(el.value, el.etype.unit)}, {key}: {law} (linear law)"
    return f"{key}: {law} (nonlinear law)"


def _wave(raw) -> str:
    """A waveform as written, in a few words (``pulse waveform``, ``constant 1``)."""
    if isinstance(raw, dict):
        return f"{raw.get('shape', '?')} waveform"
    return f"constant {raw}"


def given_values(el) -> list:
    """(name, SI value or None, unit, text) of each parameter the entry gives, in the
    type's order: a waveform's text is ``pulse waveform``, a word's the word."""
    raw, values = _raw(el), dict(el.values or {})
    out = []
    for name, ps in el.etype.params:
        if name not in raw:
            continue
        unit = str(ps.get("unit", ""))
        if ps.get("waveform"):
            out.append((name, None, unit, f"{name}: {_wave(raw[name])}"))
        elif "word" in ps:
            out.append((name, None, unit, f"{name} {raw[name]}"))
        elif name in values:
            v = values[name]
            shown = fmt(v, unit) if math.isfinite(v) else f"{v} {unit}".rstrip()
            out.append((name, v, unit, f"{name} {shown}"))
    return out


def switched_text(el) -> str:
    """The values a switched element's entry gives, in units: ``k 1e+05 N/m, upper 5 mm``
    (``defaults`` when it gives none); no word model (a Shockley diode lists it apart)."""
    parts = [text for name, _, _, text in given_values(el) if name != "model"]
    return ", ".join(parts) if parts or el.kind not in kinds.SWITCHED else "defaults"


def initial_mode(el, net) -> str | None:
    """The mode `initial: state(E)` of the transient gives `el`, or None."""
    tr = net.analyses.get("transient")
    return (getattr(tr, "modes", None) or {}).get(el.name)


def value_text(el, net) -> str | None:
    """`check`'s value of a law or a switched element (None for any other element)."""
    if is_switched(el):
        start = initial_mode(el, net)
        return switched_text(el) + (f"; starts {start} (initial)" if start else "")
    if is_law(el):
        return law_text(el)
    return None


def element_dict(el, net) -> dict:
    """The keys `check --json` adds for a law or a switched element: ``law`` (the text),
    ``law_key``, ``linear``; ``modes`` (its kind's), ``values`` {name: SI} and ``units``
    of the finite values it gives, a waveform's text, ``initial_mode``."""
    out = {}
    if is_law(el):
        out.update(law=law_of(el), law_key=el.etype.law or None,
                   linear=el.law is None and el.value is not None)
    if el.values or is_switched(el):
        given = given_values(el)
        out["values"] = {n: v for n, v, _, _ in given if v is not None and math.isfinite(v)}
        out["units"] = {n: u for n, v, u, _ in given if v is not None and math.isfinite(v)}
        out.update({n: t.split(": ", 1)[1] for n, v, _, t in given if v is None and ": " in t})
    if is_switched(el):
        out["modes"] = list(kinds.KINDS[el.kind].modes)
        out["initial_mode"] = initial_mode(el, net)
    return out


def mode_effects(net) -> list:
    """`EFFECT`'s sentence of each switched kind the network has, in the kinds' order."""
    have = {el.kind for el in net.elements.values()}
    return [text for kind, text in EFFECT.items() if kind in have]


# what a law element is among the states, by its law kind (B1: a law keeps its kind's store)
LAW_STATE = {
    kinds.LAW_T: "through stores, their state the integral x of the across difference"
                 " (through = g(x))",
    kinds.LAW_A: "across stores, their state the across difference v (integral of the"
                 " through = c(v))",
    kinds.LAW_D: "no state (through = h(v), as a dissipator)",
}


def law_states(net) -> dict:
    """{law kind: [element names]} of the network's nonlinear law elements, in `LAW_STATE`'s
    order (what `check` says of them under its states)."""
    out = {}
    for el in net.elements.values():
        if el.kind in LAW_STATE:
            out.setdefault(el.kind, []).append(el.name)
    return {k: out[k] for k in LAW_STATE if k in out}
