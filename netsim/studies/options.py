"""The value parsers of the studies' options: what `--map`, `--unit`, `--window`, `--bandpass`,
`--shift` mean, and a value in a parameter's SI unit (`value_in`, `param_unit`), which
`--vary` (sweep.parse_vary) and `--free` (fit.parse_free) are read with.

They live in the studies, not in the command line, because the studies read these values
themselves (`sweep.build` takes `--vary` texts, `fit.fit` takes `--free` items) and the Python
API takes the same texts; a mistake in a value is an InputError at `<command line>` (`CLI`).
Only the standard library is imported at the top: pint loads inside the parsers that need units.
"""
from __future__ import annotations

import re

from ..errors import InputError, Pos

CLI = Pos("<command line>")   # where a mistake in an option's value is reported
_NUMBER = re.compile(r"^\s*[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?\s*$")


def param_unit(net, name: str) -> str:
    """The SI unit of a parameter, in which a bare number is taken (as `--set` takes it):
    ``N/m`` for ``k: 0.8 kN/m``, ``N*s/m`` for ``c: 2*zeta*sqrt(k*m)``, ``rad/s`` for
    ``speed: 74 rpm``; "" for a plain number."""
    from ..read.si import si_unit

    return si_unit(net.parameters[name])


def value_in(text: str, unit: str, what: str) -> float:
    """A value text in a parameter's SI unit `unit`: a bare number is SI already, a value
    with a unit is converted (``0.8 kN/m`` -> 800 for ``N/m``)."""
    from ..read.expr import evaluate
    from ..read.units import DimensionError, RangeError, to_si

    text = text.strip()
    if _NUMBER.match(text):
        return float(text)
    try:
        q = evaluate(text, {})
    except Exception:
        raise InputError(f"{what}: cannot read {text!r}", CLI, "write a number, or a number"
                         " with a unit such as 45 N*s/m") from None
    try:
        if not unit:
            return float(q.to_base_units().magnitude) if hasattr(q, "units") else float(q)
        return to_si(q, unit)
    except DimensionError as exc:
        raise InputError(f"{what}: {text} does not fit the parameter's unit {exc.expected}", CLI) from None
    except (RangeError, OverflowError) as exc:
        raise InputError(f"{what}: {text}: {exc}", CLI) from None


def split_items(items) -> list:
    """Split repeated/comma-separated CLI items, keeping commas inside parentheses."""
    out = []
    for item in items or []:
        depth, cur = 0, ""
        for ch in item:
            depth += ch == "("
            depth -= ch == ")"
            if ch == "," and depth == 0:
                out.append(cur.strip())
                cur = ""
            else:
                cur += ch
        if cur.strip():
            out.append(cur.strip())
    return out


def parse_map(items) -> list:
    """`["a(body)=acc_z", ...]` -> [("a(body)", "acc_z"), ...]."""
    pairs = []
    for item in split_items(items):
        probe, sep, col = item.partition("=")
        if not sep or not probe.strip() or not col.strip():
            raise InputError(f"--map {item!r}: write PROBE=COLUMN, e.g. --map \"a(body)=acc_z\"", CLI)
        pairs.append((probe.strip(), col.strip()))
    return pairs


def parse_units(items) -> dict:
    """`["acc_z=g_n"]` -> {"acc_z": "g_n"}."""
    out = {}
    for item in split_items(items):
        col, sep, unit = item.partition("=")
        if not sep or not col.strip():
            raise InputError(f"--unit {item!r}: write COLUMN=UNIT, e.g. --unit acc_z=m/s^2", CLI)
        out[col.strip()] = unit.strip()
    return out


def time_value(text, what: str) -> float | None:
    """A time in s from `1.5` or `1500 ms` (None for empty text)."""
    from ..read.expr import evaluate
    from ..read.units import DimensionError, to_si

    text = str(text).strip() if text is not None else ""
    if not text:
        return None
    try:
        return float(text)
    except ValueError:
        pass
    try:
        return to_si(evaluate(text, {}), "s")
    except DimensionError:
        raise InputError(f"{what}: {text!r} is not a time", CLI) from None
    except Exception:
        raise InputError(f"{what}: cannot read {text!r}", CLI, "write e.g. 1.5 or 1500 ms") from None


def parse_window(text) -> tuple:
    """`"T0:T1"` (s, or with time units; either side may be empty) -> (t0 or None, t1 or None)."""
    if not text:
        return (None, None)
    lo, sep, hi = text.partition(":")
    if not sep:
        raise InputError(f"--window {text!r}: write T0:T1, e.g. --window 1:6", CLI)
    a, b = time_value(lo, "--window"), time_value(hi, "--window")
    if a is not None and b is not None and b <= a:
        raise InputError(f"--window {text!r}: T1 must be after T0", CLI)
    return (a, b)


def parse_bandpass(text) -> tuple | None:
    """`"F1:F2"` in Hz (F1 empty or 0: low-pass; F2 empty: high-pass) -> (f1, f2) or None."""
    if not text:
        return None
    lo, sep, hi = text.partition(":")
    try:
        f1 = float(lo) if lo.strip() else 0.0
        f2 = float(hi) if hi.strip() else None
    except ValueError:
        raise InputError(f"--bandpass {text!r}: write F1:F2 in Hz, e.g. 0.2:30", CLI) from None
    if not sep or f1 < 0 or (f2 is not None and f2 <= f1) or (f1 == 0 and f2 is None):
        raise InputError(f"--bandpass {text!r}: write F1:F2 in Hz with 0 <= F1 < F2", CLI)
    return (f1, f2)
