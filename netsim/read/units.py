"""Units for netsim: one lazily created pint registry and SI conversions.

pint is imported on the first call of :func:`ureg`, never at import time, so
commands that need no units (``netsim --help``) stay fast.

Unit text follows pint's grammar with a few additions, all handled by
:func:`parse_unit`: ``·`` or ``⋅`` multiply, ``^`` is a power, ``µ``/``μ``/``u``
are micro, ``Ω`` (and the ohm sign ``Ω``) or ``ohm`` is the ohm, ``g`` is the
gram and ``rpm`` revolutions per minute.

Angles need care: pint treats the radian as dimensionless, so ``20 rad/s``
and ``20 Hz`` have the same dimension.  netsim tells them apart by the power
of ``radian`` in the root units (:func:`radian_power`): ``rpm``, ``rad/s``,
``deg/s`` and ``turn/s`` are angular, ``Hz`` and ``1/s`` are not.  Where a value
is checked against a unit (:func:`to_si`), the radian is dimensionless, as in every
textbook (``m*wn**2`` with ``wn: 20 rad/s`` is N/m, ``1/wn`` is seconds), with one
exception: a rate written in hertz and an angular one are never taken for each other
(20 rad/s is no 20 Hz, 1 Hz no 1 rad/s).  A sine's frequency and a crank's speed
convert with their 2π (:func:`frequency_hz`, :func:`angular_speed`).

Every value's SI magnitude must be a normal float (:func:`netsim.read.si.check_range`): a
unit such as ``km^103`` whose factor is beyond the float range, or a magnitude below the
smallest normal float (``1e-310``), is refused before any arithmetic meets it.

Physical constants that pint defines as units (``c``, ``e``, ``k``, ``R``,
``h_bar``... -- every symbol of pint's ``constants_en.txt`` except ``atm``
and standard gravity) are *not* units in netsim (:func:`is_unit_name`), so
``500 N/m * k`` multiplies by a parameter ``k`` instead of Boltzmann's
constant.
"""
from __future__ import annotations

import math
import threading
from typing import Any

__all__ = [
    "DimensionError", "RangeError", "ureg", "Quantity", "parse_unit", "is_unit_name",
    "radian_power", "is_angular", "is_plain_rate", "to_si", "frequency_hz", "angular_speed",
    "angle_rad", "unit_text", "TINY",
]

_REGISTRY: Any = None
_REGISTRY_LOCK = threading.Lock()
_UNIT_CACHE: dict[str, Any] = {}
_NAME_CACHE: dict[str, bool] = {}
_RAD_CACHE: dict[Any, int] = {}
_TEXT_CACHE: dict[Any, str] = {}
_SI_CACHE: dict[tuple[Any, str], Any] = {}
_CONSTANT_SYMBOLS: frozenset[str] = frozenset()

# Symbols of pint's constants file that are ordinary units of measure.
_KEEP_AS_UNITS = frozenset({
    "standard_atmosphere", "atm", "atmosphere",
    "standard_gravity", "g_0", "g0", "g_n", "gravity",
})
_FALLBACK_CONSTANTS = frozenset({"pi", "π", "c", "c_0", "e", "k", "k_B", "R", "N_A", "ℎ", "hbar"})
_TWO_PI = 2.0 * math.pi
TINY = 2.2250738585072014e-308      # the smallest normal float (sys.float_info.min)
_NORMALIZE = str.maketrans({"·": "*", "⋅": "*", "\u2126": "Ω"})


class RangeError(ValueError):
    """A value whose SI magnitude is no normal float: its unit's factor overflows
    (``1 km^103``), or the magnitude is beyond ±1.8e308 or below 2.2e-308 (``1e-310``)."""


class DimensionError(ValueError):
    """A quantity's dimension does not fit the parameter it is given for.

    Attributes
    ----------
    expected : str
        The unit the parameter needs, as written by the caller (``"N/m"``).
    given : str
        The unit of the offending quantity, short form (``"N*s/m"``).
    """

    def __init__(self, expected: str, given: str):
        self.expected = expected or "dimensionless"
        self.given = given or "dimensionless"
        super().__init__(f"expected {self.expected}, given {self.given}")


def _import_pint():
    """pint, imported without its optional dask and xarray support: pint looks for them at
    import, and with dask installed (the test and sweep extra) that alone cost 0.15-0.25 s
    of every `netsim run`. netsim never gives pint dask or xarray arrays."""
    import sys

    blocked = [m for m in ("dask", "xarray") if m not in sys.modules]
    for m in blocked:
        sys.modules[m] = None            # makes `import dask` inside pint fail at once
    try:
        import pint
    finally:
        for m in blocked:
            if sys.modules.get(m, 0) is None:
                del sys.modules[m]
    return pint


def ureg() -> Any:
    """Return netsim's single `pint.UnitRegistry`, creating it on first use.

    Created under a lock: threads that ask at once (the playground's first requests, while
    it warms up) must share one registry, since pint refuses arithmetic between quantities
    of two."""
    global _REGISTRY, _CONSTANT_SYMBOLS
    if _REGISTRY is None:
        with _REGISTRY_LOCK:
            if _REGISTRY is None:
                pint = _import_pint()
                try:  # pint's cache of parsed definitions: 0.03 s instead of 0.2 s at every start
                    reg = pint.UnitRegistry(cache_folder=":auto:")
                except Exception:  # an unwritable cache folder must not stop netsim
                    reg = pint.UnitRegistry()
                _CONSTANT_SYMBOLS = _read_constant_symbols()
                _REGISTRY = reg
    return _REGISTRY


def _read_constant_symbols() -> frozenset[str]:
    """Names and aliases of pint's physical constants, which netsim never takes as units."""
    try:
        from importlib import resources

        text = resources.files("pint").joinpath("constants_en.txt").read_text(encoding="utf-8")
    except Exception:  # pragma: no cover - pint packaged without its data file
        return _FALLBACK_CONSTANTS
    names: set[str] = set()
    for line in text.splitlines():
        line = line.split("#", 1)[0]
        if "=" not in line or line.lstrip().startswith("@"):
            continue
        parts = [p.strip() for p in line.split("=")]
        names.add(parts[0])
        names.update(p for p in parts[2:] if p and p != "_")
    return frozenset(names - _KEEP_AS_UNITS) | _FALLBACK_CONSTANTS


def _normalize(text: str) -> str:
    """Rewrite netsim's unit spellings (``·``, ``^``, ohm sign) into pint's."""
    if "^" in text:
        text = text.replace("**", "^").replace("^", "**")
    return text.translate(_NORMALIZE).strip()


def parse_unit(text: str) -> Any:
    """Return the `pint.Unit` for unit text like ``"N*s/m"``; cached, raises ValueError if unknown."""
    unit = _UNIT_CACHE.get(text)
    if unit is None:
        reg = ureg()
        norm = _normalize(text)
        try:
            unit = reg.parse_units(norm) if norm else reg.dimensionless
        except Exception as exc:
            raise ValueError(f"unknown unit '{text}'") from exc
        if len(_UNIT_CACHE) > 10_000:
            _UNIT_CACHE.clear()
        _UNIT_CACHE[text] = unit
    return unit


def is_unit_name(word: str) -> bool:
    """Tell whether one word (``"mm"``, ``"kΩ"``, ``"m²"``) is a unit pint knows and netsim accepts."""
    known = _NAME_CACHE.get(word)
    if known is None:
        reg = ureg()
        if word in _CONSTANT_SYMBOLS:
            known = False
        else:
            try:
                reg.parse_units(_normalize(word))
                known = True
            except Exception:
                known = False
        _NAME_CACHE[word] = known
    return known


def Quantity(mag: float, unit: Any = "") -> Any:
    """Build a pint Quantity of magnitude `mag` in `unit` (text or `pint.Unit`)."""
    return ureg().Quantity(mag, parse_unit(unit) if isinstance(unit, str) else unit)


def _as_quantity(q: Any) -> Any:
    """Wrap a plain number as a dimensionless Quantity; pass Quantities through."""
    if hasattr(q, "units"):
        return q
    return Quantity(float(q))


def radian_power(units: Any) -> int:
    """Power of ``radian`` in the root units of `units` (a Unit or a Quantity): 1 for rad/s, 0 for Hz."""
    units = getattr(units, "units", units)
    key = units._units
    power = _RAD_CACHE.get(key)
    if power is None:
        reg = ureg()
        try:
            power = reg.get_root_units(units)[1]._units.get("radian", 0)
        except OverflowError:       # kg**103 in grams: unit by unit, without the factor
            power = sum(reg.get_root_units(reg.Unit(name))[1]._units.get("radian", 0) * p
                        for name, p in units._units.items())
        _RAD_CACHE[key] = power
    return power


def is_angular(q: Any) -> bool:
    """True when `q`'s unit involves an angle (rad, deg, turn, rpm...), which pint calls dimensionless."""
    if not hasattr(q, "_units"):
        return False  # a plain number
    return radian_power(q) > 0


def unit_text(q: Any) -> str:
    """Short readable unit of a Quantity or Unit (``"N*s/m"``; ``"dimensionless"`` for none)."""
    units = getattr(q, "units", None)
    if units is None:
        units = q if hasattr(q, "_units") else parse_unit("")
    key = units._units
    text = _TEXT_CACHE.get(key)
    if text is None:
        text = format(units, "~C") or "dimensionless"
        _TEXT_CACHE[key] = text
    return text


def _is_hertz(units: Any) -> bool:
    """True when `units` is written with a hertz (``Hz``, ``kHz``...): a cycle rate."""
    return any("hertz" in name for name in units._units)


def _rate_power(dim: Any) -> int:
    """n for a pure rate dimension 1/[time]**n (frequencies, angular speeds), else 0."""
    if len(dim) == 1 and "[time]" in dim and dim["[time]"] < 0:
        return -dim["[time]"]
    return 0


def _conversion(units: Any, expected: str) -> Any:
    """(scale, offset) mapping a magnitude in `units` to `expected`, or the DimensionError to raise.

    The radian is dimensionless (``kg*rad**2/s**2`` is N/m), except between a rate in hertz
    and an angular one (rad/s, rpm), which are never taken for each other; a bare angle is
    no value for a unit with a dimension."""
    reg = ureg()
    target = parse_unit(expected)
    given_dim = reg.Quantity(1.0, units).dimensionality
    target_dim = reg.Quantity(1.0, target).dimensionality
    g_rad, t_rad = radian_power(units), radian_power(target)
    if not given_dim:
        if target_dim:
            if g_rad:
                return DimensionError(expected, unit_text(units))
            target = reg.dimensionless  # a dimensionless value is taken as SI
    elif given_dim != target_dim:
        return DimensionError(expected, unit_text(units))
    elif g_rad != t_rad and _rate_power(target_dim) and (
            (g_rad and (t_rad or _is_hertz(target))) or (t_rad and _is_hertz(units))):
        return DimensionError(expected, unit_text(units))      # rad/s is no Hz, Hz no rad/s
    zero = reg.Quantity(0.0, units).to(target).magnitude
    one = reg.Quantity(1.0, units).to(target).magnitude
    return (one - zero, zero)


def to_si(q: Any, expected: str) -> float:
    """SI magnitude of `q` for a parameter whose unit is `expected` (``"N/m"``, ``""``...).

    Parameters
    ----------
    q : pint.Quantity or float
        The value; a plain number or a dimensionless quantity is taken as SI
        already, except that an angle (``90 deg``) for a dimensionless or
        angle parameter is converted to radians.
    expected : str
        The parameter's unit in pint's grammar (``·`` and ``^`` allowed).

    Returns
    -------
    float
        The magnitude in `expected`.

    Raises
    ------
    DimensionError
        When the dimensions differ, or when an angular quantity (``rad/s``) is given for a
        unit in hertz (``Hz``) or a rate in hertz for an angular unit; the radian is
        otherwise dimensionless (``kg*rad**2/s**2`` fits ``N/m``).
    RangeError
        When the unit's conversion factor is beyond the float range.
    """
    if not hasattr(q, "units"):
        return float(q)
    key = (q._units, expected)
    conv = _SI_CACHE.get(key)
    if conv is None:
        try:
            conv = _conversion(q.units, expected)
        except OverflowError:
            raise RangeError(f"the unit {unit_text(q)} is beyond the float range") from None
        if len(_SI_CACHE) > 10_000:
            _SI_CACHE.clear()
        _SI_CACHE[key] = conv
    if isinstance(conv, DimensionError):
        raise DimensionError(conv.expected, conv.given)
    scale, offset = conv
    return float(q.magnitude) * scale + offset if offset else float(q.magnitude) * scale


_NUMBER_CONV: dict = {}


def number_to_si(x, expected: str) -> float:
    """`to_si` of a bare number (int or float), as the expression reader would give it,
    without making a Quantity: a bare number is SI, so this is usually `float(x)`.
    ValueError if it is not finite (the expression reader refuses it); OverflowError for an
    int too large for a float, as `math.isfinite` raises."""
    v = float(x)
    if not math.isfinite(v):
        raise ValueError("not a finite number")
    conv = _NUMBER_CONV.get(expected)
    if conv is None:
        q = Quantity(1.0)
        to_si(q, expected)                 # fills the conversion cache
        conv = _SI_CACHE[(q._units, expected)]
        if isinstance(conv, DimensionError):
            raise ValueError("a bare number does not fit")
        if len(_NUMBER_CONV) < 1000:
            _NUMBER_CONV[expected] = conv
    scale, offset = conv
    return v * scale + offset if offset else v * scale


def _kind(q: Any) -> tuple[Any, int]:
    """The dimensionality and radian power of `q`, for the frequency/angle readers."""
    return q.dimensionality, radian_power(q)


def _rate(q: Any, expected: str, from_angular, from_cycles) -> float:
    """A rate read from an angular quantity (rad/s, rpm: its rad/s through `from_angular`) or
    from a rate in cycles (Hz, 1/s: its Hz through `from_cycles`); a bare number as it is."""
    q = _as_quantity(q)
    dim, rad = _kind(q)
    if not dim and rad == 0:
        return float(q.to("").magnitude)
    if dim == ureg().hertz.dimensionality:
        if rad == 1:
            return from_angular(float(q.to("rad/s").magnitude))
        if rad == 0:
            return from_cycles(float(q.to("Hz").magnitude))
    raise DimensionError(expected, unit_text(q))


def frequency_hz(q: Any) -> float:
    """Cycles per second of a sine's `frequency`: Hz as is, angular (rad/s, rpm) divided by 2π."""
    return _rate(q, "Hz", lambda w: w / _TWO_PI, float)


def angular_speed(q: Any) -> float:
    """Radians per second of a crank speed θ̇: rpm, rad/s, deg/s; Hz or 1/s read as rev/s; bare rad/s."""
    return _rate(q, "rad/s", float, lambda f: f * _TWO_PI)


def angle_rad(q: Any) -> float:
    """Radians of an angle (``90 deg`` -> π/2); a bare number is radians."""
    q = _as_quantity(q)
    dim, rad = _kind(q)
    if dim or rad not in (0, 1):
        raise DimensionError("rad", unit_text(q))
    return float(q.to("rad").magnitude)


def is_plain_rate(q: Any) -> bool:
    """True for a plain 1/s: a rate neither angular (rad/s, rpm) nor written in hertz, such as
    ``sqrt(k/m)``; a sine's frequency reads it as Hz, a crank's speed as revolutions per second."""
    if not hasattr(q, "_units"):
        return False
    units = getattr(q, "units", q)
    return (_rate_power(ureg().Quantity(1.0, units).dimensionality) == 1
            and radian_power(units) == 0 and not _is_hertz(units))
