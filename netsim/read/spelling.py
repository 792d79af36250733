"""Did-you-mean hints: the closest of the names a misspelt one may mean, and unit spellings.

One helper, `suggest`, for every "did you mean ...?" of netsim (element types, keys,
parameters, functions, units); `unit_hint` and `case_hint` know the unit spellings people
reach for (``kOhm``, ``1k``, ``mh`` for mH).
"""
from __future__ import annotations

import difflib
import math

from .units import is_unit_name, parse_unit, ureg

__all__ = ["suggest", "unit_hint", "case_hint"]


def suggest(word: str, choices, fold: bool = False, cutoff: float = 0.6) -> str | None:
    """A 'did you mean ...?' hint for a misspelt name, or None.

    Parameters
    ----------
    word : str
        The name as written (anything else is shown as text).
    choices : iterable
        The names it may have meant (a mapping: its keys).
    fold : bool
        With `fold`, a choice that differs from `word` only in letter case wins (``nf`` ->
        ``nF``; of several, the one that keeps the most letters as written: ``MOhm`` ->
        ``Mohm``, not ``mohm``), before the closest spelling.
    cutoff : float
        How alike the closest spelling must be (`difflib.get_close_matches`; 0.6 for
        netlist names, 0.5 for an expression's parameters and functions).
    """
    word = str(word)
    choices = [str(c) for c in choices]
    if fold:
        low = word.casefold()
        same = [c for c in choices if c.casefold() == low and c != word]
        if same:
            best = max(same, key=lambda c: sum(a == b for a, b in zip(c, word)))
            return f"did you mean '{best}'?"
    close = difflib.get_close_matches(word, choices, n=1, cutoff=cutoff)
    return f"did you mean '{close[0]}'?" if close else None


_HINT_SYMBOLS = ("g", "m", "s", "sec", "min", "h", "A", "K", "N", "Pa", "J", "W", "V", "F", "H",
                 "ohm", "S", "Hz", "rad", "deg", "rpm", "rps", "turn", "revolution", "L", "T",
                 "Wb", "C", "bar", "mol", "t")
_HINT_PREFIXES = ("", "p", "n", "u", "µ", "m", "c", "d", "k", "M", "G")
_HINT_NAMES: list = []
_SPICE = {"k": 1e3, "meg": 1e6, "Meg": 1e6, "MEG": 1e6, "K": 1e3}


def _hint_names() -> list:
    """The unit spellings a hint may suggest: SI prefixes on the usual symbols, as pint takes them."""
    if not _HINT_NAMES:
        for sym in _HINT_SYMBOLS:
            for pre in _HINT_PREFIXES:
                word = pre + sym
                if (pre == "" or sym not in ("sec", "min", "rpm", "rps", "turn", "revolution",
                                             "deg", "h", "bar", "t")) and is_unit_name(word):
                    _HINT_NAMES.append(word)
    return _HINT_NAMES


def unit_hint(word: str, number: str | None = None) -> str | None:
    """A hint for a unit word pint does not know (``kOhm`` -> did you mean 'kohm'?), or None.

    `number` is the number the word follows, if any (``1k``: SPICE's suffix, 1000)."""
    if word in _SPICE and number is not None:
        try:
            x = float(number) * _SPICE[word]
        except ValueError:
            x = None
        if x is not None and math.isfinite(x):
            unit = "kohm" if _SPICE[word] == 1e3 else "Mohm"
            exp = "e3" if _SPICE[word] == 1e3 else "e6"
            return f"write {x:g} (or {number}{exp}), or {number} {unit}"
    if word.lower() in ("rev", "revs"):
        n = number or "1"
        return f"write rpm ({n} rpm) or revolution/min"
    return suggest(word, _hint_names(), fold=True)


def case_hint(given: str, expected: str) -> str | None:
    """A hint when a unit pint knows has the wrong dimension but another case of it fits
    (``mh`` is the millihour: for ``H``, did you mean 'mH'?), or None."""
    import itertools
    import re

    try:
        want = ureg().Quantity(1.0, parse_unit(expected)).dimensionality
    except ValueError:
        return None
    parts = re.split(r"([*/]|\*\*-?[0-9.]+|\^-?[0-9.]+)", given)
    options = []
    for part in parts:
        if part and re.fullmatch(r"[^\W\d]\w*", part):
            low = part.lower()
            options.append([part] + [c for c in _hint_names() if c.lower() == low and c != part])
        else:
            options.append([part])
    for combo in itertools.islice(itertools.product(*options), 1, 65):
        text = "".join(combo)
        try:
            if ureg().Quantity(1.0, parse_unit(text)).dimensionality == want:
                return f"did you mean '{text}'?"
        except ValueError:
            continue
    return None
