"""SI units and magnitudes of quantities: the readable SI unit of a dimension (`si_unit`) and
the check that a value's SI magnitude is a normal float (`check_range`).

netsim states every parameter in SI units (``N/m``, ``N*s/m``, ``F``); these two say which
unit a quantity's dimension reads as and refuse magnitudes the arithmetic cannot carry.
"""
from __future__ import annotations

import math
from typing import Any

from .units import (TINY, RangeError, _is_hertz, _rate_power, parse_unit, radian_power, unit_text,
                    ureg)

__all__ = ["si_unit", "check_range"]

_BASE_CACHE: dict[Any, Any] = {}


def check_range(q: Any) -> float:
    """The SI magnitude of `q`, which must be a normal float (or zero); RangeError otherwise.

    A unit whose factor to SI overflows (``km^103``), a magnitude beyond ±1.8e308 in SI units
    (``1e300 Gm^3``) and one below the smallest normal float (``1e-310``: the arithmetic
    loses its precision there, and scaling by its inverse overflows) are refused."""
    if not hasattr(q, "_units"):
        mag = float(q)
        factor = 1.0
    else:
        key = q._units
        factor = _BASE_CACHE.get(key)
        if factor is None:
            try:
                factor = float(ureg().get_base_units(q.units)[0])
            except OverflowError:
                factor = math.inf
            if len(_BASE_CACHE) < 10_000:
                _BASE_CACHE[key] = factor
        if not math.isfinite(factor):
            raise RangeError(f"the unit {unit_text(q)} is beyond the float range"
                             " (its factor to SI units overflows)")
        mag = float(q.magnitude)
    si = mag * factor
    if not math.isfinite(si):
        if math.isfinite(mag):
            raise RangeError(f"{_shown(q)} is beyond the float range in SI units (±1.8e308)")
        return si                       # NaN or infinite: the caller says which
    if si != 0.0 and abs(si) < TINY:
        raise RangeError(f"{_shown(q)} is below the smallest normal float (2.2e-308 in SI"
                         " units)")
    return si


def _shown(q: Any) -> str:
    """A value as an error message shows it: ``1e-310 N/m``, ``1e-310``."""
    if not hasattr(q, "_units"):
        return f"{float(q):g}"
    text = unit_text(q)
    return f"{float(q.magnitude):g}" + ("" if text == "dimensionless" else f" {text}")


# Readable SI units, in order of preference: the library's parameters, across and through
# quantities first (so kg/s is N*s/m and kg/s^2 is N/m).
_SI_NAMES = ("kg", "N/m", "N*s/m", "F", "H", "ohm", "V", "A", "m/s", "N", "m", "m/s^2", "V*s",
             "V/s", "A*s", "A/s", "N*s", "N/s", "s", "W", "J", "Pa", "S", "m^2", "m^3",
             "kg*m^2", "N*m", "K")
_SI_BY_DIM: dict = {}
_BASE_SYMBOLS = (("[mass]", "kg"), ("[length]", "m"), ("[time]", "s"), ("[current]", "A"),
                 ("[temperature]", "K"), ("[substance]", "mol"), ("[luminosity]", "cd"))


def si_unit(q: Any) -> str:
    """The SI unit of a quantity's dimension, as netsim writes it (``"N/m"`` for kN/m or for
    ``kg*rad**2/s**2``, ``"N*s/m"`` for ``kg**0.5*kN**0.5/m**0.5``; ``""`` for a plain number).

    Rates keep what they are: ``rad/s`` for angular ones (rpm too), ``Hz`` for a rate in
    hertz, ``s^-1`` for a plain 1/s; a dimensionless angle is ``rad``. Every result may
    follow a number in an expression (``800 N/m``, ``20 s^-1``)."""
    units = getattr(q, "units", None)
    if units is None:
        if not hasattr(q, "_units"):
            return ""
        units = q
    reg = ureg()
    dim = reg.Quantity(1.0, units).dimensionality
    rad = radian_power(units)
    if not dim:
        return "" if rad == 0 else ("rad" if rad == 1 else f"rad^{rad}")
    n = _rate_power(dim)
    if n:
        p = "" if n == 1 else f"^{n}"
        if rad == n:
            return f"rad{p}/s{p}"
        if rad == 0:
            return f"Hz{p}" if _is_hertz(units) else f"s^-{n}"
    if not _SI_BY_DIM:
        for text in _SI_NAMES:
            _SI_BY_DIM.setdefault(reg.Quantity(1.0, parse_unit(text)).dimensionality, text)
    text = _SI_BY_DIM.get(dim)
    if text is not None:
        return text
    up = [sym + (f"^{_num(dim[d])}" if dim[d] != 1 else "")
          for d, sym in _BASE_SYMBOLS if dim.get(d, 0) > 0]
    down = [sym + (f"^{_num(-dim[d])}" if dim[d] != -1 else "")
            for d, sym in _BASE_SYMBOLS if dim.get(d, 0) < 0]
    if not up:                      # 1/m: m^-1, which may follow a number
        return "·".join(f"{sym}^{_num(dim[d])}" for d, sym in _BASE_SYMBOLS if dim.get(d, 0))
    return "·".join(up) + "".join("/" + d for d in down)


def _num(x) -> str:
    """A power as short text: 2, 0.5."""
    return f"{x:g}"
