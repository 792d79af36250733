"""Values as text with an SI prefix (``7.94 mF``, ``400 N/m``, ``2 g``): what `netsim check`
lists and what `netsim draw` writes beside each symbol. Pure Python, no unit library."""
from __future__ import annotations

import math

_PREFIXES = [(1e9, "G"), (1e6, "M"), (1e3, "k"), (1.0, ""), (1e-3, "m"), (1e-6, "u"),
             (1e-9, "n"), (1e-12, "p")]
_PREFIXABLE = {"F", "H", "ohm", "V", "A", "s", "Hz", "g"}   # simple units take a prefix


def fmt(value: float, unit: str) -> str:
    """A value with its unit, with an SI prefix for simple units.

    Parameters
    ----------
    value : float or None
        The value in SI (None: shown as ``?``).
    unit : str
        Its ASCII unit; a compound one (``N/m``) is written after the value unprefixed,
        a mass below 1 g in grams.

    Returns
    -------
    str
        E.g. ``7.94 mF``, ``400 N/m``, ``0.5 g``; four significant digits.
    """
    if value is None:
        return "?"
    if unit == "kg" and 0 < abs(value) < 1e-3:
        return fmt(value * 1e3, "g")
    if unit in _PREFIXABLE and value != 0 and math.isfinite(value):
        for scale, pre in _PREFIXES:
            if abs(value) >= scale * 0.9999999:
                return f"{value / scale:.4g} {pre}{unit}"
        return f"{value / 1e-12:.4g} p{unit}"
    return f"{value:.4g} {unit}".rstrip()
