"""Values in a netlist: numbers, quantities with units and expressions, checked against a unit.

Every evaluation knows the YAML position of the value, so a mistake is reported as
`FILE:LINE:COL: error: ...` at the node that holds it.
"""
from __future__ import annotations

import math

from ..errors import InputError, Pos
from .units import TINY

_INF = math.inf


def _range_hint(exc=None) -> str:
    """What to do about a value outside the float range."""
    if exc is not None and str(exc).startswith("the unit"):
        return "a unit's powers must stay small enough for its factor to SI to be a float"
    return "values must lie within about 1e-300 .. 1e300 in SI units"


class Values:
    """Evaluates raw YAML values in a fixed parameter environment (name -> pint Quantity).

    `warnings` collects what is legal but probably not meant (`errors.Note`s, e.g. a sine's
    frequency given as a plain 1/s); values evaluated for one netlist share one list."""

    def __init__(self, env: dict | None = None, warnings: list | None = None):
        self.env = env if env is not None else {}
        self.warnings = warnings if warnings is not None else []
        self._cache: dict = {}

    def warn(self, pos: Pos, message: str, hint: str | None = None) -> None:
        """Add a warning, printed as `FILE:LINE:COL: warning: MESSAGE (hint)`."""
        from ..errors import Note

        self.warnings.append(Note(pos, message, hint))

    def quantity(self, raw, pos: Pos, what: str):
        """The pint Quantity of a raw value (number or expression string); its SI magnitude
        must be a normal float (or zero, NaN, infinite: `check_number` says which)."""
        from .expr import ExprError, evaluate
        from .si import check_range
        from .units import RangeError

        if isinstance(raw, bool) or raw is None or isinstance(raw, (dict, list)):
            shown = "nothing" if raw is None else ("a mapping" if isinstance(raw, dict)
                                                    else "a list" if isinstance(raw, list) else repr(raw))
            raise InputError(f"{what}: expected a value such as 400 or \"400 N/m\", got {shown}", pos)
        try:
            q = evaluate(raw, self.env)
        except ExprError as exc:
            msg = exc.message if hasattr(exc, "message") else str(exc)
            hint = getattr(exc, "hint", None)
            if "undefined" in msg and not hint:
                hint = "parameters must be defined above the place they are used"
            raise InputError(f"{what}: {msg}", pos, hint) from None
        try:
            check_range(q)
        except RangeError as exc:
            raise InputError(f"{what}: {exc}", pos, _range_hint(exc)) from None
        return q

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
        if val != val or val in (_INF, -_INF) or (positive and val <= 0) or (nonnegative and val < 0) \
                or (val and -TINY < val < TINY):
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
            from .spelling import case_hint
            from .units import DimensionError, RangeError, to_si

            q = self.quantity(raw, pos, what)
            try:
                val = float(to_si(q, unit))
            except DimensionError as exc:
                raise InputError(f"{what}: expected a value in {exc.expected}, got {exc.given}",
                                 pos, case_hint(exc.given, unit)) from None
            except RangeError as exc:
                raise InputError(f"{what}: {exc}", pos, _range_hint(exc)) from None
            if key is not None:
                self._cache[key] = val
        check_number(val, pos, what, positive, nonnegative, unit)
        if key is not None:
            try:
                checked = self._checked
            except AttributeError:
                checked = self._checked = {}
            if len(checked) < 100_000:
                checked[key + (positive, nonnegative)] = val
        return val


def check_number(val: float, pos: Pos, what: str, positive=False, nonnegative=False, unit=""):
    """Reject NaN, infinities, magnitudes below the smallest normal float (whose arithmetic
    loses precision, and whose inverse overflows) and values of the wrong sign, with a
    message that says which; `unit` is the SI unit `val` is in, for the message."""
    if math.isnan(val):
        raise InputError(f"{what}: the value is not a number (NaN)", pos)
    if math.isinf(val):
        raise InputError(f"{what}: the value is infinite", pos)
    if val and -TINY < val < TINY:
        shown = f"{val:g}" + (f" {unit}" if unit else "")
        raise InputError(f"{what}: {shown} is below the smallest normal float (2.2e-308)", pos,
                         _range_hint(None))
    if positive and val <= 0:
        raise InputError(f"{what}: must be positive, got {val:g}", pos)
    if nonnegative and val < 0:
        raise InputError(f"{what}: must not be negative, got {val:g}", pos)
