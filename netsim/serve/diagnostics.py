"""What the playground's editor shows: errors and warnings as diagnostics, parameters as sliders.

A diagnostic is the JSON form of one `FILE:LINE:COL: error: MESSAGE (HINT)` line that the
command line prints: ``{"line", "col", "severity", "message", "hint"}``, 1-based, from the
error's own `Pos` (netsim puts every input error at its YAML node, so the editor's marker
lands where `netsim check` points). Several errors (`InputErrors`) give several diagnostics;
a simulation error (`SimulationError`: a singular network, a solver failure) is one too, at
its position, or at the netlist's first line when it has none. Messages are
passed as netsim wrote them (the page shows them as text, never as HTML).

`parameters` lists a netlist's `parameters:` for the sliders: each with its text as
written, its value and unit as written (``57.53`` and ``N*s/m`` for ``57.53 N*s/m``; a
parameter written as an expression over others gets its value in SI), and a slider range
of a decade either side of the value (the page may send any value back through `set`).
"""
from __future__ import annotations

import math
import re

from ..errors import InputErrors, NetsimError, Note

_NUMBER_UNIT = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def diagnostic(line, col, severity: str, message: str, hint=None) -> dict:
    """One diagnostic (line and col at least 1)."""
    return {"line": max(int(line or 1), 1), "col": max(int(col or 1), 1), "severity": severity,
            "message": str(message), "hint": None if hint is None else str(hint)}


def from_error(exc: NetsimError) -> list:
    """The diagnostics of a netsim error: one per error it holds, at its position (the first
    line when it has none); severity "error"."""
    errors = exc.errors if isinstance(exc, InputErrors) else [exc]
    out = []
    for e in errors:
        pos = e.pos
        line, col = (pos.line, pos.col) if pos is not None and pos.line else (1, 1)
        out.append(diagnostic(line, col, "error", e.message, e.hint))
    return out


def from_notes(notes) -> list:
    """The diagnostics of warnings (`netsim.errors.Note`): severity "warning"."""
    out = []
    for n in notes or ():
        if isinstance(n, Note):
            pos = n.pos
            line, col = (pos.line, pos.col) if pos is not None and pos.line else (1, 1)
            out.append(diagnostic(line, col, "warning", n.message, n.hint))
    return out


def _written(raw) -> tuple:
    """(number, unit text) of a value written as ``NUMBER UNIT``, or None."""
    if isinstance(raw, bool):
        return None
    if isinstance(raw, (int, float)):
        return float(raw), ""
    m = _NUMBER_UNIT.match(str(raw))
    if not m or not re.fullmatch(r"[A-Za-z_µΩ°%][A-Za-z_0-9µΩ°%*/^.\-() ]*|", m.group(2)):
        return None
    return float(m.group(1)), m.group(2)


def slider_range(value: float) -> tuple:
    """(min, max) of a slider: a decade either side of `value` (its sign kept); ±1 around 0."""
    if not math.isfinite(value):
        return (None, None)
    if value == 0:
        return (-1.0, 1.0)
    lo, hi = abs(value) / 10, abs(value) * 10
    return (lo, hi) if value > 0 else (-hi, -lo)


def parameters(net) -> list:
    """The netlist's parameters for the sliders: name, text as written, value, unit, min, max,
    and `line` (where it is written, 1-based) and `expression` (True when it is computed
    from others, so its unit is SI)."""
    from ..read.si import si_unit

    raw = net.doc.get("parameters") if hasattr(net.doc, "get") else None
    out = []
    for name, q in net.parameters.items():
        text = raw.get(name) if hasattr(raw, "get") else None
        written = _written(text) if text is not None else None
        line = None
        if hasattr(raw, "where") and name in raw:
            line = raw.where(name).line or None
        if written is not None:
            value, unit = written
            expression = False
        else:
            try:
                unit = si_unit(q)
                value = float(q.to(unit).magnitude) if unit else float(getattr(q, "magnitude", q))
            except Exception:        # noqa: BLE001 - an offset unit (degC): its magnitude as given
                value, unit = float(getattr(q, "magnitude", math.nan)), str(getattr(q, "units", ""))
            expression = True
        lo, hi = slider_range(value)
        out.append({"name": name, "text": None if text is None else str(text), "value": value,
                    "unit": unit, "min": lo, "max": hi, "line": line, "expression": expression})
    return out
