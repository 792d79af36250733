"""The fields and checks of the frequency-domain analyses (ac, transfer_function, modes):
read by the command line, `netsim check` and the JSON Schema alike, so none of them reaches
up into another (they were in cli_freq.py). Only the spec as written is checked here; the
ac grid whose default band needs the network's modes is `netsim.analysis.responses.ac_grid`.

For `netsim check`: `check_spec` (the whole validation of one analysis); for the schema:
AC_KEYS, TF_KEYS (FIELDS by analysis); for the command line: check_fields, input_as,
source_name, points, ac_band, ac_outputs."""
from __future__ import annotations

import math

from ..errors import InputError

AC_KEYS = ("start", "stop", "points", "input", "outputs", "input_as")
TF_KEYS = ("input", "output", "input_as")
INPUT_AS = ("drive", "waveform")
DEFAULT_PER_DECADE = 50
MAX_AC_POINTS = 1_000_000


def where(spec, key, pos):
    """Where `key` of a spec was written (the analysis' position when the spec cannot say)."""
    return spec.where(key) if hasattr(spec, "where") else pos


def check_fields(spec, allowed, kind):
    """InputError at the first field of `spec` not in `allowed` (with a did-you-mean)."""
    from ..read.spelling import suggest

    for k in spec:
        if k not in allowed:
            where = spec.where_key(k) if hasattr(spec, "where_key") else None
            raise InputError(f"{kind}: unknown field '{k}'", where, suggest(k, allowed) or
                             ("it takes no fields" if not allowed else "fields: " + ", ".join(allowed)))


def input_as(spec, kind, pos) -> str:
    """The `input_as` field: "drive" (default) or "waveform", as `netsim tf --input-as`."""
    v = spec.get("input_as", "drive")
    if v not in INPUT_AS:
        raise InputError(f"{kind} input_as: expected drive or waveform, got {v!r}",
                         where(spec, "input_as", pos), "drive: what the source imposes (a"
                         " displacement source's velocity); waveform: its own waveform quantity")
    return v


def source_name(spec, key, kind):
    """The source name written at `key` (a string or a number), or an InputError there."""
    v = spec[key]
    if not isinstance(v, (str, int)) or isinstance(v, bool):
        raise InputError(f"{kind} {key}: expected a source name", where(spec, key, None))
    return str(v)


def points(raw, where) -> tuple:
    """`points`: (N, total?): a whole number per decade, as SPICE's ``.ac dec N`` (``points: 20``,
    ``"20 per decade"``), or ``"N total"`` frequencies in all, log-spaced."""
    text = str(raw).strip().lower()
    total = text.endswith("total")
    body = text[:-5].strip() if total else text.replace("per decade", "").replace("/decade", "").strip()
    if isinstance(raw, bool) or not body.isdigit() or int(body) < (2 if total else 1):
        raise InputError(f"ac points: expected a whole number of frequencies per decade (points: 20,"
                         f" SPICE's .ac dec 20) or a total (points: 200 total), got {raw!r}", where)
    return int(body), total


def ac_band(net, spec, pos):
    """The band as written: {"start", "stop"} in Hz (those given), and points (N, total?);
    InputError at the field that is wrong. Light: no modes computed (netsim check)."""
    from ..read.units import DimensionError, frequency_hz
    from ..read.values import Values

    vals, fr = Values(net.parameters), {}
    for key in ("start", "stop"):
        if key in spec:
            w = where(spec, key, pos)
            try:
                fr[key] = frequency_hz(vals.quantity(spec[key], w, f"ac {key}"))
            except DimensionError as exc:
                raise InputError(f"ac {key}: expected a frequency in Hz (or rad/s), got {exc.given}",
                                 w) from None
            if not (math.isfinite(fr[key]) and fr[key] > 0):
                raise InputError(f"ac {key}: must be a positive frequency, got {fr[key]:g} Hz", w)
    if len(fr) == 2:
        check_order(fr, spec, pos)
    return fr, points(spec.get("points", DEFAULT_PER_DECADE), where(spec, "points", pos))


def check_order(fr, spec, pos):
    """InputError at `stop` when the band's stop {"start", "stop"} (Hz) is below its start."""
    if fr["stop"] < fr["start"]:
        raise InputError(f"ac: stop ({fr['stop']:g} Hz) must be at or above start ({fr['start']:g} Hz)",
                         where(spec, "stop", pos), "start == stop is a single frequency")


FIELDS = {"ac": AC_KEYS, "transfer_function": TF_KEYS, "modes": ()}   # each analysis's fields


def ac_outputs(net, spec, pos) -> list:
    """The probes of an ac analysis: its `outputs` (one probe text or a list), each checked
    where it is written, or the netlist's probes."""
    from .analyses import resolve_probe

    raw = spec.get("outputs")
    if raw is None:
        return list(net.probes)
    items = raw if isinstance(raw, list) else [raw]
    return [resolve_probe(net, p, raw.where(i) if hasattr(raw, "item_pos") else where(spec, "outputs", pos))
            for i, p in enumerate(items)]


def check_spec(net, kind, spec, pos, pick_source) -> None:
    """Validate one frequency-domain analysis as written, without computing it: the checks
    and messages of running it, in the same order (`netsim check` calls this).

    Parameters
    ----------
    net : Network
    kind : {"ac", "transfer_function", "modes"}
    spec : dict
        The analysis's fields as read (a located mapping or a plain dict).
    pos : Pos
        Where the analysis is written.
    pick_source : callable
        `netsim.analysis.drive.pick_source`: the input must name a source of the network
        (picking it is the analysis floor's business; this floor only hands it the name).

    Raises
    ------
    InputError
        At the first field that is wrong.
    """
    from .analyses import resolve_probe

    check_fields(spec, FIELDS[kind], kind)
    if kind in ("ac", "transfer_function"):
        input_as(spec, kind, pos)
        inp = source_name(spec, "input", kind) if spec.get("input") is not None else None
        pick_source(net, inp, where(spec, "input", pos) if "input" in spec else pos)
    if kind == "transfer_function" and spec.get("output") is not None:
        resolve_probe(net, spec["output"], where(spec, "output", pos))
    if kind == "ac":
        ac_band(net, spec, pos)
        ac_outputs(net, spec, pos)
