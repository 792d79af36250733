"""Values in a netlist: numbers, quantities with units and expressions, checked against a unit.

Every evaluation knows the YAML position of the value, so a mistake is reported as
`FILE:LINE:COL: error: ...` at the node that holds it.
"""
from __future__ import annotations

import difflib
import math

from .errors import InputError, Pos

_INF = math.inf


def suggest(word: str, choices) -> str | None:
    """A 'did you mean ...?' hint for a misspelt name, or None."""
    close = difflib.get_close_matches(str(word), [str(c) for c in choices], n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else None


class Values:
    """Evaluates raw YAML values in a fixed parameter environment (name -> pint Quantity)."""

    def __init__(self, env: dict | None = None):
        self.env = env if env is not None else {}
        self._cache: dict = {}

    def quantity(self, raw, pos: Pos, what: str):
        """The pint Quantity of a raw value (number or expression string)."""
        from .expr import ExprError, evaluate

        if isinstance(raw, bool) or raw is None or isinstance(raw, (dict, list)):
            shown = "nothing" if raw is None else ("a mapping" if isinstance(raw, dict)
                                                    else "a list" if isinstance(raw, list) else repr(raw))
            raise InputError(f"{what}: expected a value such as 400 or \"400 N/m\", got {shown}", pos)
        try:
            return evaluate(raw, self.env)
        except ExprError as exc:
            msg = exc.message if hasattr(exc, "message") else str(exc)
            hint = None
            if "undefined" in msg and "did you mean" not in msg:
                hint = "parameters must be defined above the place they are used"
            raise InputError(f"{what}: {msg}", pos, hint) from None

    def si_known(self, raw, unit: str, positive: bool = False, nonnegative: bool = False):
        """The SI magnitude of `raw` if it is quick to tell and passes the checks, else None
        (then `si` says what is wrong, at its position): a value already evaluated here, or
        a plain number (SI as it stands)."""
        tr = type(raw)
        if tr is not float and tr is not int and tr is not str:
            return None
        key = (raw, unit, positive, nonnegative)
        try:
            return self._checked[key]
        except KeyError:
            pass
        except AttributeError:
            self._checked = {}
        if tr is str:
            return None
        from .units import number_to_si

        try:
            val = number_to_si(raw, unit)
        except (OverflowError, ValueError):
            return None
        if val != val or val in (_INF, -_INF) or (positive and val <= 0) or (nonnegative and val < 0):
            return None
        if len(self._checked) < 100_000:
            self._checked[key] = val
        return val

    def si(self, raw, pos: Pos, what: str, unit: str, positive: bool = False,
           nonnegative: bool = False) -> float:
        """The SI magnitude of a raw value whose unit must fit `unit` (a bare number is SI)."""
        # the environment is fixed once parameters are evaluated, so equal text means equal value
        key = (raw, unit) if isinstance(raw, (int, float, str)) and not isinstance(raw, bool) else None
        if key is not None and key in self._cache:
            val = self._cache[key]
        else:
            from .units import DimensionError, to_si

            q = self.quantity(raw, pos, what)
            try:
                val = float(to_si(q, unit))
            except DimensionError as exc:
                raise InputError(
                    f"{what}: expected a value in {exc.expected}, got {exc.given}", pos) from None
            if key is not None:
                self._cache[key] = val
        check_number(val, pos, what, positive, nonnegative)
        if key is not None:
            try:
                checked = self._checked
            except AttributeError:
                checked = self._checked = {}
            if len(checked) < 100_000:
                checked[key + (positive, nonnegative)] = val
        return val


def check_number(val: float, pos: Pos, what: str, positive=False, nonnegative=False):
    """Reject NaN, infinities and values of the wrong sign with a message that says which."""
    if math.isnan(val):
        raise InputError(f"{what}: the value is not a number (NaN)", pos)
    if math.isinf(val):
        raise InputError(f"{what}: the value is infinite", pos)
    if positive and val <= 0:
        raise InputError(f"{what}: must be positive, got {val:g}", pos)
    if nonnegative and val < 0:
        raise InputError(f"{what}: must not be negative, got {val:g}", pos)
