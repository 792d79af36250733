"""Text that reads back as what it stands for, for the netlists `netsim dual` writes: a
node name, plain data as YAML flow, a quantity exactly, and the parameters a network was
loaded with overrides of."""
from __future__ import annotations

import json
import re

from ..model.probes import GROUND


def overridden(net) -> dict:
    """The parameters whose value is not what the netlist's text gives, because the network
    was loaded with overrides (`--set`, `load(..., overrides=...)`): name -> text of the value.

    The network keeps the values, not the overrides: each parameter's text is evaluated again
    over the loaded values of the parameters above it, and compared with its loaded value."""
    from ..read.values import Values

    raw = net.doc.get("parameters") or {}
    env, out = {}, {}
    for k in raw:
        have = net.parameters.get(k)
        if have is None:
            continue
        try:
            again = Values(env).quantity(raw[k], net.where(), f"parameter {k}")
            same = again.units == have.units and again.magnitude == have.magnitude
        except Exception:   # the netlist's own text need not even be valid when overridden
            same = False
        env[k] = have
        if not same:
            out[k] = quantity_text(have, net.parameters)
    return out


def quantity_text(q, env=None) -> str:
    """Text that reads back as exactly the Quantity `q` (`45.0 N·s·m^-1`), short where it can be.

    Units are joined by `·`, so no parameter name in `env` can capture a part of them."""
    from ..read.expr import evaluate
    from ..read.units import ureg

    mag = q.magnitude
    num = repr(mag) if isinstance(mag, int) else repr(float(mag))
    items = list(q._units.items())
    if not items:
        return num
    reg = ureg()

    def text(symbols: bool) -> str:
        parts = []
        for unit, power in items:
            u = reg.get_symbol(unit) if symbols else unit
            parts.append(u if power == 1 else f"{u}^{power:g}")
        return f"{num} {'·'.join(parts)}"

    for symbols in (True, False):
        t = text(symbols)
        try:
            back = evaluate(t, dict(env or {}))
        except Exception:
            continue
        if back.units == q.units and back.magnitude == mag:
            return t
    base = q.to_base_units()                  # e.g. an offset unit (°C): SI, as exact as it gets
    return quantity_text(base, env) if base.units != q.units else text(False)


def node_text(n) -> str:
    """A node name as YAML reads it back (JSON-quoted unless it is a plain word)."""
    return "ground" if n == GROUND else json.dumps(n) if not str(n).replace("_", "").isalnum() else str(n)


def flow(v) -> str:
    """A YAML flow rendering of plain data (strings JSON-quoted, which YAML reads back)."""
    if isinstance(v, dict):
        key = lambda k: str(k) if re.fullmatch(r"[A-Za-z_][A-Za-z_0-9]*", str(k)) else json.dumps(str(k))  # noqa: E731
        return "{" + ", ".join(f"{key(k)}: {flow(x)}" for k, x in v.items()) + "}"
    if isinstance(v, list):
        return "[" + ", ".join(flow(x) for x in v) + "]"
    if isinstance(v, bool) or v is None:
        return json.dumps(v)
    if isinstance(v, (int, float)):
        return repr(v)
    return json.dumps(str(v), ensure_ascii=False)     # (a unit's · and µ as written)


def parameter_lines(src) -> list:
    """The `parameters:` section of an analog of `src`: its parameters as written, each one
    it was loaded with an override of written with its new value and the old in a comment
    (none when it has no parameters)."""
    import json

    params = src.doc.get("parameters") or {}
    if not params:
        return []
    changed = overridden(src)
    L = [f"parameters:                 # as in {src.name}"
         + (" (with the overrides it was loaded with)" if changed else "")]
    for k, v in params.items():
        if k in changed:
            was = " ".join(flow(v).split())
            L.append(f"  {k}: {json.dumps(changed[k], ensure_ascii=False)}"
                     f"   # overridden (the netlist has {was})")
        else:
            L.append(f"  {k}: {flow(v)}")
    return L
