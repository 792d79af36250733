"""The netlist's `parameters:`: evaluated in order, each over the ones above it, with the
command line's overrides (`--set NAME=VALUE`) applied."""
from __future__ import annotations

import re

from ..errors import InputError
from ..read.spelling import suggest
from ..read.values import Values
from ..read.yamlpos import LMap

RESERVED = {"pi", "e", "sqrt", "exp", "log", "sin", "cos", "tan", "abs", "min", "max"}
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z_0-9]*$")


def parameters(doc: LMap, overrides: dict) -> dict:
    """Evaluate `parameters:` in order, each over the ones above it, with overrides applied."""
    raw = doc.get("parameters") or LMap()
    if not isinstance(raw, LMap):
        raise InputError("'parameters' must be a mapping of name -> value", doc.where("parameters"))
    if raw.mark is None:
        raw.pos = doc.pos
    for k in overrides:
        if k not in raw:
            raise InputError(f"--set {k}: the netlist has no parameter '{k}'", raw.pos,
                             suggest(k, raw) or "parameters: " + (", ".join(map(str, raw)) or "none"))
    env: dict = {}
    vals = Values(env)
    for k, v in raw.items():
        kp = raw.where_key(k)
        if not isinstance(k, str) or not _IDENT.match(k):
            raise InputError(f"parameter name '{k}' must be an identifier (letters, digits, _)", kp)
        if k in RESERVED:
            raise InputError(f"'{k}' is a constant or function name and cannot be a parameter", kp)
        if k in overrides:
            env[k] = _override(vals, k, overrides[k], v, raw.where(k))
        else:
            env[k] = vals.quantity(v, raw.where(k), f"parameter {k}")
    return env


def _override(vals: Values, name: str, text, written, pos):
    """The value of `--set NAME=TEXT`: a plain number (no unit, no angle) is in the SI unit of
    the parameter as the netlist writes it (`--set k=800` for `k: 0.8 kN/m` is 800 N/m, as
    `--vary k=800` is), so expressions over it keep their dimensions."""
    from ..read.si import si_unit
    from ..read.units import Quantity, radian_power

    q = vals.quantity(text, pos, f"--set {name}")
    if getattr(q, "dimensionless", True) and not radian_power(q):
        try:
            unit = si_unit(vals.quantity(written, pos, f"parameter {name}"))
        except InputError:
            unit = ""           # the netlist's own value is broken: the override stands alone
        if unit:
            q = Quantity(float(q.to("").magnitude), unit)
    return q
