"""The playground's endpoints as functions: a request's body in, a JSON-ready answer out.

Each calls the floors below in process, as the command line does: `netsim.model.netlist.loads`
(with the request's `set` as `--set`'s overrides, its tables relative to and confined to its
file's folder), `netsim.report.check.explain` (`netsim check --json`'s object),
`netsim.engine.transient.simulate_transient` (`netsim run`), `netsim.analogies.dual.build` and
`write` (`netsim dual`), `netsim.analogies.compare.compare` (`netsim compare`),
`netsim.serve.freq` (`netsim tf`, ac) and `netsim.serve.drawing` (`netsim draw`, as SVG).
An input or simulation error is not raised to the server: it becomes the answer's
`diagnostics` with ``ok: false`` (`answer`). Every stage checks its job (`netsim.serve.jobs`),
and the simulations call the job's `progress`, so a superseded or overlong request stops.

Besides the contract's point limit (checked by the reader: an input error at `step:`), the
server holds a transient to `limits["points"]` output times: the page plots every point,
and a run of 10⁷ points would take minutes and a JSON answer of gigabytes.
"""
from __future__ import annotations

from ..errors import InputError, NetsimError, Pos
from .diagnostics import from_error, from_notes, parameters
from .freq import ac_result, finite, floats, tf_result

LIMITS = {"body_bytes": 1 << 20, "seconds": 10.0, "points": 100_000, "ac_points": 100_000}
ANALOGIES = ("mobility", "impedance")


def overrides(body) -> dict:
    """The request's ``set`` as `netsim.load`'s overrides: {name: value text} (a number is
    taken as its text, as `--set b1=45` is)."""
    raw = body.get("set") or {}
    if not isinstance(raw, dict):
        raise InputError("'set' must be a mapping of parameter name -> value text", Pos("<set>"))
    out = {}
    for k, v in raw.items():
        if isinstance(v, bool) or not isinstance(v, (str, int, float)):
            raise InputError(f"set {k}: the value must be a text such as '45 N*s/m'", Pos("<set>"))
        out[str(k).strip()] = str(v).strip()
    return out


def load(body, files, limits=LIMITS):
    """The request's netlist loaded as `netsim.loads` loads it: `file` the request's path (or
    ``<new>``), tables relative to and confined to its folder, `set` applied; then the
    server's own point limit."""
    from ..model.netlist import loads

    text = body.get("text")
    if not isinstance(text, str):
        raise InputError("the request has no netlist text", Pos("<request>"))
    path = body.get("path") or None
    folder = files.folder_of(path)
    net = loads(text, file=path or "<new>", overrides=overrides(body), base=folder,
                confine=folder)
    _check_points(net, limits["points"])
    return net


def _check_points(net, limit: int) -> None:
    """A transient of more than `limit` output times is an input error at its `step:`."""
    from ..model.analyses import grid_points

    tr = net.analyses.get("transient")
    if tr is None:
        return
    n = grid_points(tr.start, tr.step, tr.stop)
    if n > limit:
        spec = net.doc.get("analyses", {}).get("transient") if hasattr(net.doc, "get") else None
        pos = spec.where("step") if hasattr(spec, "where") and "step" in spec else tr.pos
        least = (tr.stop - tr.start) / (limit - 1)
        raise InputError(f"transient: {n:,} output points is more than the playground runs"
                         f" ({limit:,})", pos, f"use a step of at least {least:.3g} s here"
                         " (netsim run takes up to 10^8)")


def answer(fn, *args) -> dict:
    """``fn(*args)`` as an answer: its dict with ``ok: true``, or ``ok: false`` and the
    diagnostics of the netsim error it raised (what it had computed before is lost)."""
    try:
        out = fn(*args)
    except NetsimError as exc:
        return {"ok": False, "diagnostics": from_error(exc)}
    out.setdefault("diagnostics", [])
    out["ok"] = not any(d["severity"] == "error" for d in out["diagnostics"])
    return out


def timed(out: dict, job, keys) -> dict:
    """An answer with every one of `keys` present (None where the run stopped before it) and
    the job's own time, ``elapsed_ms``."""
    for k in keys:
        out.setdefault(k, None)
    out["elapsed_ms"] = round(job.elapsed_ms, 2)
    return out


def check(body, files, job, limits=LIMITS) -> dict:
    """POST /api/check: diagnostics, the parameters (for the sliders) and `netsim check
    --json`'s object. A netlist that loads but is singular: its check object and the
    singularity as an error diagnostic."""
    from ..model.results import check_name
    from ..report.check import explain
    from ..report.check_text import as_dict

    def run():
        net = load(body, files, limits)
        check_name(net)
        rep = explain(net)
        diags = from_notes(rep.warnings)
        if rep.topology is not None:
            diags += from_error(rep.topology)
        return {"diagnostics": diags, "parameters": parameters(net), "check": as_dict(rep)}

    out = answer(run)
    out.setdefault("parameters", [])
    out.setdefault("check", None)
    if not out["ok"] and out["parameters"] == []:
        out["parameters"] = _parameters_anyway(body, files, limits)
    return out


def _parameters_anyway(body, files, limits) -> list:
    """The sliders of a netlist whose later part is broken: its parameters as the overrides
    leave them, when at least they load (else none)."""
    from ..model.parameters import parameters as evaluate
    from ..read.yamlpos import load_text

    try:
        doc = load_text(body.get("text") or "", "<check>")
        env = evaluate(doc, overrides(body))
    except (NetsimError, AttributeError, TypeError):
        return []

    class _Net:     # what diagnostics.parameters reads of a Network
        pass

    net = _Net()
    net.doc, net.parameters = doc, env
    return parameters(net)


def samples(a, binary: bool = False):
    """A long array of samples for JSON: a list of floats (non-finite ones null), or with
    `binary` ``{"f64": BASE64}``, its little-endian float64 bytes in base64 (NaN and
    infinities kept). Formatting 54 000 floats as JSON text takes ~50 ms, more than the
    rest of the answer; the bytes take ~1 ms and decode in the page as a Float64Array."""
    if not binary:
        return floats(a)
    import base64

    import numpy as np

    return {"f64": base64.b64encode(np.ascontiguousarray(a, dtype="<f8").tobytes()).decode("ascii")}


def transient_json(res, binary: bool = False) -> dict:
    """A TransientResult for the page: times, each probe's values and statistics, events
    (the samples as `samples` gives them)."""
    stats = res.stats()
    probes = [{"name": p, "unit": u, "values": samples(v, binary),
               **{k: finite(stats[p][k]) for k in ("rms", "min", "max", "mean")}}
              for p, u, v in zip(res.probes, res.units, res.values)]
    return {"t": samples(res.t, binary), "probes": probes, "events": _clean(list(res.events)),
            "initial_modes": dict(res.initial_modes), "points": int(len(res.t)),
            "method": res.method}


def run(body, files, job, limits=LIMITS) -> dict:
    """POST /api/run: every analysis the netlist asks for (transient, operating point, ac),
    and its drawing unless the body says ``"svg": false``."""
    from ..engine.transient import simulate_transient

    def go():
        net = load(body, files, limits)
        out = {"diagnostics": from_notes(getattr(net, "warnings", ())), "svg": None,
               "transient": None, "operating_point": None, "ac": None}
        job.check()
        tr = net.analyses.get("transient")
        if tr is not None:
            res = simulate_transient(net, tr, None, job.progress)
            out["transient"] = transient_json(res, body.get("binary") is True)
            job.check()
        if "operating_point" in net.analyses:
            from ..analysis.operating_point import operating_point

            out["operating_point"] = _clean(operating_point(net).as_dict())
        if "ac" in net.analyses:
            out["ac"] = ac_result(net, net.analyses["ac"], limits["ac_points"], job)
        if body.get("svg", True) is not False:
            out["svg"] = _drawing(net, job)
        return out

    return timed(answer(go), job, ("svg", "transient", "operating_point", "ac"))


def draw(body, files, job, limits=LIMITS) -> dict:
    """POST /api/draw: the drawing alone (the page asks for it after the plots)."""
    out = answer(lambda: {"svg": _drawing(load(body, files, limits), job)})
    out.setdefault("svg", None)
    return out


def _drawing(net, job) -> str:
    from .drawing import svg

    return svg(net, job)


def analog(body, files, job, limits=LIMITS) -> dict:
    """POST /api/analog: the mobility or impedance analog at a scale (`netsim dual`), its
    drawing and transient, and `netsim compare` of the netlist against it (the paired probes
    overlaid: A's values and B's scaled into A's units)."""
    import os

    from ..analogies.compare import compare
    from ..analogies.dual import build, dual_name, write
    from ..analogies.options import parse_scales
    from ..engine.transient import simulate_transient
    from ..model.netlist import loads

    def go():
        analogy = body.get("analogy", "mobility")
        if analogy not in ANALOGIES:
            raise InputError(f"analogy must be mobility or impedance, not {analogy!r}", Pos("<analogy>"))
        raw = body.get("scale", 1)
        if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
            raise InputError("scale must be a positive number", Pos("<scale>"))
        scale = parse_scales([str(raw)])
        tol = body.get("tol", 1e-6)
        if isinstance(tol, bool) or not isinstance(tol, (int, float)) or not tol > 0:
            raise InputError("tol must be a positive number", Pos("<tol>"))
        net = load(body, files, limits)
        folder = files.folder_of(body.get("path") or None)
        d = build(net, analogy, scale)
        out_path = os.path.join(folder, dual_name(net.name, analogy, scale) + ".yaml")
        text = write(d, out_path)
        job.check()
        dual = loads(text, file=out_path, base=folder, confine=folder)
        _check_points(dual, limits["points"])
        out = {"netlist": text, "name": dual.name, "diagnostics": [], "transient": None,
               "compare": None}
        tr = dual.analyses.get("transient")
        if tr is not None:
            binary = body.get("binary") is True
            out["transient"] = transient_json(simulate_transient(dual, tr, None, job.progress),
                                              binary)
            job.check()
            cmp = compare(net, dual, tol=float(tol), progress=job.progress)
            out["compare"] = compare_json(cmp, binary)
        out["unpaired"] = list(d.unpaired)
        out["svg"] = _drawing(dual, job) if body.get("svg", True) is not False else None
        return out

    return timed(answer(go), job, ("netlist", "svg", "transient", "compare"))


def compare_json(cmp, binary: bool = False) -> dict:
    """A Comparison for the page: its verdict, the rows of `netsim compare`'s table and the
    paired curves (A's values, B's scaled into A's units, on A's grid)."""
    rows = []
    for p, a, b, unit in zip(cmp.pairs, cmp.a_values, cmp.b_values, cmp.units):
        rows.append({"a": p.a, "b": p.b, "unit": unit, "factor": finite(p.factor),
                     "rms_a": finite(p.rms_a), "rms_b": finite(p.rms_b),
                     "max_abs_diff": finite(p.max_abs_diff), "error": finite(p.rel_diff),
                     "ok": bool(p.ok), "values_a": samples(a, binary),
                     "values_b": samples(b, binary)})
    return {"ok": bool(cmp.ok), "tol": cmp.tol, "t": samples(cmp.t, binary), "rows": rows,
            "unpaired": list(cmp.unpaired), "unit_warnings": [str(w) for w in cmp.unit_warnings]}


def tf(body, files, job, limits=LIMITS) -> dict:
    """POST /api/tf: `netsim tf`'s transfer function with its Bode data and modes."""
    def go():
        net = load(body, files, limits)
        job.check()
        return tf_result(net, job)

    return answer(go)


def _clean(obj):
    """A JSON-ready copy with every non-finite float as None."""
    if isinstance(obj, float):
        return finite(obj)
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    return obj
