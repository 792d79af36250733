"""From a source's `waveform:` entry (with units and positions) to a `Waveform` in SI.

The maths of each shape lives in `waveforms` (a delay on any shape in `delayed`); here are the keys each shape takes, their
defaults and dimensions, and the check that `derivative` and `gain` turn the waveform's
unit into the source's.
"""
from __future__ import annotations

import math
import os
import re

from ..errors import InputError
from ..read.spelling import suggest
from ..read.values import Values

# key -> (role, default); role 'value' shares the waveform's own unit.
SHAPES = {
    "constant": {"value": ("value", None), "delay": ("time", 0.0)},
    "step": {"value": ("value", None), "at": ("time", 0.0), "initial": ("value", 0.0),
             "delay": ("time", 0.0)},
    "sine": {"amplitude": ("value", None), "frequency": ("frequency", None),
             "phase": ("angle", 0.0), "offset": ("value", 0.0), "delay": ("time", 0.0)},
    "pulse": {"low": ("value", 0.0), "high": ("value", None), "delay": ("time", 0.0),
              "rise": ("time", 0.0), "fall": ("time", 0.0), "width": ("time", math.inf),
              "period": ("time", math.inf)},
    "pwl": {"points": ("points", None), "delay": ("time", 0.0)},
    "table": {"file": ("file", None), "time": ("column", None), "value": ("column", None),
              "delay": ("time", 0.0)},
    "crank_slider": {"crank": ("length", None), "rod": ("length", None),
                     "speed": ("speed", None), "phase": ("angle", 0.0), "delay": ("time", 0.0)},
}
# Every shape takes `delay` (issue 14, A4): a sine's and a pulse's is their own key (the
# shape starts at `delay`); the others are wrapped in `delayed.Delayed`.
OWN_DELAY = {"sine", "pulse"}
COMMON = {"shape", "gain", "derivative"}


def _dims(q):
    return q.dimensionality


def build_waveform(raw, pos, vals: Values, unit: str, what: str, base_dir: str):
    """The source's waveform in SI units of `unit` (before the element's own derivative)."""
    from . import waveforms as wf
    from ..read.units import Quantity

    if not isinstance(raw, dict):  # a number or a value with units: a constant
        return wf.Constant(vals.si(raw, pos, what, unit))
    shape = raw.get("shape")
    if shape is None:
        raise InputError(f"{what}: a waveform mapping needs 'shape:'", raw.pos,
                         "one of " + ", ".join(SHAPES))
    if not isinstance(shape, str) or shape not in SHAPES:
        raise InputError(f"{what}: unknown waveform shape '{shape}'", raw.where("shape"),
                         suggest(shape, SHAPES) or "one of " + ", ".join(SHAPES))
    keys = SHAPES[shape]
    for k in raw:
        if k not in keys and k not in COMMON:
            raise InputError(f"{what}: '{shape}' has no key '{k}'", raw.where_key(k),
                             suggest(k, list(keys) + list(COMMON)) or "keys: " + ", ".join(keys))
    for k, (_, default) in keys.items():
        if default is None and k not in raw and not (shape == "table" and k != "file"):
            raise InputError(f"{what}: '{shape}' needs '{k}'", raw.pos)

    ws = f"{what} {shape}"
    values_q = {}   # the 'value'-role keys, as quantities, to fix the waveform's unit
    si = {}
    for k, (role, default) in keys.items():
        if k not in raw:
            if role not in ("column",):
                si[k] = default
            continue
        v, p = raw[k], raw.where(k)
        if role == "value":
            values_q[k] = (vals.quantity(v, p, f"{ws} {k}"), p)
        elif role == "time":
            si[k] = vals.si(v, p, f"{ws} {k}", "s", nonnegative=True)
        elif role == "length":
            si[k] = vals.si(v, p, f"{ws} {k}", "m", positive=True)
        elif role in ("frequency", "speed", "angle"):
            from ..read.units import DimensionError, angle_rad, angular_speed, frequency_hz

            fn = {"frequency": frequency_hz, "speed": angular_speed, "angle": angle_rad}[role]
            q = vals.quantity(v, p, f"{ws} {k}")
            try:
                si[k] = float(fn(q))
            except DimensionError as exc:
                raise InputError(f"{ws} {k}: expected a value in {exc.expected}, got {exc.given}",
                                 p) from None
            from ..read.values import check_number
            check_number(si[k], p, f"{ws} {k}", nonnegative=role == "frequency")
            if role != "angle":
                _plain_rate_warning(vals, q, v, p, f"{ws} {k}", role)
        elif role in ("file", "column"):
            if not isinstance(v, (str, int)) or isinstance(v, bool):
                raise InputError(f"{ws} {k}: expected a name", p)
            si[k] = str(v)

    wave_q = None  # a quantity carrying the waveform's own unit
    if shape == "pwl":
        wave, wave_q = _pwl(raw, vals, ws)
    elif shape == "table":
        wave, wave_q = _table(raw, si, ws, base_dir)
    else:
        wave_q = _common_unit(values_q, ws)
        base = {k: float(q.to_base_units().magnitude) for k, (q, _) in values_q.items()}
        for k, (q, p) in values_q.items():
            from ..read.values import check_number
            check_number(base[k], p, f"{ws} {k}")
        args = {**si, **base}
        try:
            if shape == "constant":
                wave = wf.Constant(args["value"])
            elif shape == "step":
                wave = wf.Step(args["value"], at=args["at"], initial=args["initial"])
            elif shape == "sine":
                wave = wf.Sine(args["amplitude"], args["frequency"], phase=args["phase"],
                               offset=args["offset"], delay=args["delay"])
            elif shape == "pulse":
                wave = wf.Pulse(low=args["low"], high=args["high"], delay=args["delay"],
                                rise=args["rise"], fall=args["fall"], width=args["width"],
                                period=args["period"])
                if args["period"] < args["rise"] + args["width"] + args["fall"]:
                    raise ValueError("period is shorter than rise + width + fall")
            else:
                if si["rod"] < si["crank"]:
                    raise InputError(f"{ws}: the rod ({si['rod']:g} m) is shorter than the crank"
                                     f" ({si['crank']:g} m); the mechanism cannot turn",
                                     raw.where("rod"))
                wave = wf.CrankSlider(si["crank"], si["rod"], si["speed"], phase=si["phase"])
                wave_q = Quantity(1.0, "m")
        except ValueError as exc:
            raise InputError(f"{ws}: {exc}", raw.pos) from None
    if shape not in OWN_DELAY and shape != "constant" and si["delay"] > 0.0:
        from .delayed import Delayed    # (a delayed constant is the same constant)

        wave = Delayed(wave, si["delay"])

    deriv = raw.get("derivative", 0)
    if deriv not in (0, 1, 2) or isinstance(deriv, bool):
        raise InputError(f"{what}: 'derivative' must be 1 or 2", raw.where("derivative"))
    gain_q = vals.quantity(raw["gain"], raw.where("gain"), f"{what} gain") if "gain" in raw else Quantity(1.0, "")
    result = wave_q / Quantity(1.0, "s") ** deriv * gain_q
    target = Quantity(1.0, unit)
    # (bare numbers are SI: of whatever unit the gain and the derivative make fit the source)
    if not wave_q.dimensionless and not result.dimensionless \
            and result.dimensionality != target.dimensionality:
        hint = None
        if result.dimensionality == (target * Quantity(1.0, "s")).dimensionality:
            hint = "add 'derivative: 1'"
        raise InputError(
            f"{what}: the waveform gives {_ustr(wave_q / Quantity(1.0, 's') ** deriv)}"
            f"{' times the gain' if 'gain' in raw else ''}, but the source needs {unit}",
            raw.pos, hint)
    gain = float(gain_q.to_base_units().magnitude)
    if deriv or gain != 1.0:
        wave = wf.Derived(wave, derivative=deriv, gain=gain)
    return wave


# `.../(2*pi)`, `.../2/pi`, `.../pi`: a rate divided by 2π by hand, cycles per second already
_BY_TWO_PI = re.compile(r"/\s*\(?\s*(?:2\s*\*?\s*)?(?:pi|π)\b|/\s*2\s*/\s*(?:pi|π)\b")


def _plain_rate_warning(vals: Values, q, raw, pos, what: str, role: str) -> None:
    """Warn about a sine frequency or crank speed given as a plain 1/s (``sqrt(k/m)`` of k in
    N/m): it is read as cycles (revolutions) per second, while such a rate is most often an
    angular one. A frequency divided by 2π in its expression is taken as meant."""
    from ..read.units import is_plain_rate

    if not is_plain_rate(q):
        return
    if role == "frequency" and isinstance(raw, str) and _BY_TWO_PI.search(raw):
        return
    cycles = "cycles per second (Hz)" if role == "frequency" else "revolutions per second"
    vals.warn(pos, f"{what}: a plain 1/s is taken as {cycles}, not as rad/s",
              "if it is an angular frequency (as sqrt(k/m) is), multiply by 1 rad or give it in"
              " rad/s; else give it in Hz")


def _ustr(q) -> str:
    from ..read.units import unit_text

    return unit_text(q) or "a plain number"


def _common_unit(values_q: dict, ws: str):
    """The one unit shared by a shape's value keys (low/high, amplitude/offset, ...)."""
    from ..read.units import Quantity

    first = None
    for k, (q, p) in values_q.items():
        if first is None:
            first = (k, q)
        elif not q.dimensionless and not first[1].dimensionless and q.dimensionality != first[1].dimensionality:
            raise InputError(f"{ws}: '{k}' is in {_ustr(q)} but '{first[0]}' in {_ustr(first[1])}", p)
        elif first[1].dimensionless and not q.dimensionless:
            first = (k, q)
    return Quantity(1.0, first[1].to_base_units().units) if first else Quantity(1.0, "")


def _pwl(raw, vals: Values, ws: str):
    from . import waveforms as wf

    pts = raw["points"]
    if not isinstance(pts, list) or not pts:
        raise InputError(f"{ws}: 'points' must be a list of [t, value] pairs", raw.where("points"))
    times, qs = [], {}
    for i, pair in enumerate(pts):
        p = pts.where(i)
        if not isinstance(pair, list) or len(pair) != 2:
            raise InputError(f"{ws}: point {i + 1} must be a pair [t, value]", p)
        t = vals.si(pair[0], pair.where(0), f"{ws} point {i + 1} time", "s")
        if times and t < times[-1]:
            raise InputError(f"{ws}: point {i + 1} goes back in time ({t:g} s after {times[-1]:g} s)",
                             pair.where(0), "times must not decrease")
        times.append(t)
        qs[i] = (vals.quantity(pair[1], pair.where(1), f"{ws} point {i + 1} value"), pair.where(1))
    unit_q = _common_unit({f"point {i + 1}": v for i, v in qs.items()}, ws)
    values = [float(q.to_base_units().magnitude) for q, _ in qs.values()]
    from ..read.values import check_number

    for (i, (q, p)), x in zip(qs.items(), values):
        check_number(x, p, f"{ws} point {i + 1} value")
    return wf.PWL(times, values), unit_q


def _table(raw, si: dict, ws: str, base_dir: str):
    from . import waveforms as wf
    from ..read.units import Quantity
    from .table_file import read_table

    path = os.path.join(base_dir, si["file"])
    try:
        t, v, tu, vu = read_table(path, time=si.get("time"), value=si.get("value"))
    except wf.TableError as exc:
        msg = str(getattr(exc, "message", exc))
        where = raw.where("file")
        if msg.startswith(("no column", "time column", "value column")):
            # a column the netlist names is missing or ambiguous: the netlist is wrong
            key = next((k for k in ("value", "time") if k in raw and f"the {k}" in msg), None)
            key = key or next((k for k in ("value", "time") if k in raw), "file")
            where = raw.where(key)
        elif getattr(exc, "line", None):   # a row of the file is wrong: its line
            from ..errors import Pos
            where = Pos(path, exc.line, 1)
        elif "column" in msg:  # no line: a column name in the netlist is wrong, not the file
            key = next((k for k in ("value", "time") if k in raw and f"the {k}" in msg), None)
            key = key or next((k for k in ("value", "time") if k in raw), "file")
            where = raw.where(key)
        raise InputError(f"{ws}: {getattr(exc, 'message', exc)}", where) from None
    try:
        tscale = Quantity(1.0, tu).to("s").magnitude if tu else 1.0
        vq = Quantity(1.0, vu) if vu else Quantity(1.0, "")
    except Exception:
        raise InputError(f"{ws}: cannot read the units in the header of {si['file']}",
                         raw.where("file")) from None
    vscale = float(vq.to_base_units().magnitude)
    import numpy as np

    from ..read.units import TINY

    with np.errstate(all="ignore"):
        t, v = t * tscale, v * vscale
    for name, col in (("time", t), ("value", v)):
        bad = ~np.isfinite(col) | ((col != 0) & (np.abs(col) < TINY))
        if bad.any():
            raise InputError(f"{ws}: a {name} in {si['file']} ({col[bad][0]:g} in SI units) is"
                             " beyond the float range or below the smallest normal float",
                             raw.where("file"))
    return wf.Table(t, v), Quantity(1.0, vq.to_base_units().units)
