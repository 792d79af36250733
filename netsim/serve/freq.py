"""The playground's frequency domain: the `tf` tab (Bode, poles and zeros, modes, G(s) in
LaTeX) and the netlist's own `ac` analysis, as JSON for the page.

They are what `netsim tf` and `netsim run`'s ac analysis compute, through the same functions
of the floors below (`netsim.analysis.linearise.linear_io`, `transfer.transfer_function`,
`responses`, `modes`), without the files they write: the page plots the numbers itself.
The Bode grid is the one `netsim tf --plot` draws (`BODE_POINTS` points spanning the poles, zeros and
the source's excitation frequencies by a decade). Infinite or NaN numbers (a pole at 0 gives
an infinite magnitude there) are sent as null: JSON has no infinity.
"""
from __future__ import annotations

import math

from ..errors import InputError
from ..report.freq_text import latex_poly


def finite(x):
    """A float for JSON: None when it is not finite."""
    x = float(x)
    return x if math.isfinite(x) else None


def floats(a) -> list:
    """A numeric array as a list of floats for JSON, non-finite entries None."""
    import numpy as np

    a = np.asarray(a, float)
    if np.all(np.isfinite(a)):
        return a.tolist()
    return [v if math.isfinite(v) else None for v in a.tolist()]


def _bode(H) -> tuple:
    """(|H| in dB, phase in degrees, unwrapped) of a complex response, as JSON lists."""
    import numpy as np

    with np.errstate(divide="ignore", invalid="ignore"):
        mag = 20 * np.log10(np.abs(H))
        ph = np.degrees(np.unwrap(np.angle(H)))
    return floats(mag), floats(ph)


def _roots(r) -> list:
    return [[finite(z.real + 0.0), finite(z.imag + 0.0)] for z in r]


def latex(tf) -> str:
    """``G(s) = \\frac{num}{den}`` of a TransferFunction."""
    if tf.is_zero:
        return "G(s) = 0"
    return f"G(s) = \\frac{{{latex_poly(tf.num, 6)}}}{{{latex_poly(tf.den, 6)}}}"


def tf_result(net, job=None) -> dict:
    """The `tf` tab of a loaded network: what `netsim tf --json` gives, and its Bode data.

    The input and output are the netlist's `transfer_function` analysis's, else the only
    source and the first probe; a network with laws or switched elements is linearised at
    its operating point (``linearised_at`` says so, as `netsim tf` does).
    """
    import numpy as np

    from ..analysis.linearise import linear_io
    from ..analysis.modes import modes
    from ..analysis.responses import BODE_POINTS, excitation_frequencies, frequency_range
    from ..analysis.transfer import transfer_function
    from ..model.freq_spec import TF_KEYS, check_fields, input_as, source_name, where

    an = net.analyses.get("transfer_function")
    spec = an.spec if an is not None and an.spec else {}
    pos = an.pos if an is not None else net.where()
    check_fields(spec, TF_KEYS, "transfer_function")
    inp = source_name(spec, "input", "transfer_function") if spec.get("input") is not None else None
    out = spec.get("output")
    here = where(spec, "output" if "output" in spec else "input", pos) if spec else pos
    how = input_as(spec, "transfer_function", pos)
    lin, work, inp, out = linear_io(net, None, inp, out, here)
    if job is not None:
        job.check()
    tf = transfer_function(work, inp, out, input_as=how, pos=here)
    exc = excitation_frequencies(work.elements[tf.input])
    lo, hi = frequency_range(tf, [fe for _, fe in exc])
    f = np.geomspace(lo, hi, BODE_POINTS)
    mag, ph = _bode(tf.freqresp(f))
    if job is not None:
        job.check()
    d = {"input": tf.input, "input_label": tf.input_label, "output": tf.output, "unit": tf.unit,
         "input_as": how, "latex": latex(tf), "text": str(tf),
         "num": floats(tf.num), "den": floats(tf.den),
         "bode": {"f": floats(f), "mag_db": mag, "phase_deg": ph,
                  "excitation": [{"label": lab, "hz": finite(fe)} for lab, fe in exc]},
         "poles": _roots(tf.poles), "zeros": _roots(tf.zeros), "gain": finite(tf.gain),
         "dc_gain": finite(tf.dc_gain),
         "modes": [_json_mode(m.to_dict()) for m in modes(work)]}
    if lin is not None:
        d["linearised_at"] = lin.to_dict().get("linearised_at")
    return d


def _json_mode(m: dict) -> dict:
    """A mode's entry with short names for the page (f_n in Hz, zeta) beside netsim's own."""
    out = {k: (finite(v) if isinstance(v, float) else v) for k, v in m.items()}
    out["pole"] = [finite(x) for x in m["pole"]]
    out["f_n"] = out.get("natural_frequency_hz")
    out["zeta"] = out.get("damping_ratio")
    return out


def ac_result(net, an, limit: int, job=None) -> dict:
    """The netlist's `ac` analysis: per output probe |G| in dB and phase over its grid.

    Parameters
    ----------
    net : Network
    an : netsim.model.analyses.Other
        The ac analysis (its fields and position).
    limit : int
        The server's most frequencies (more: an input error at the analysis).
    """
    from ..analysis.drive import drive_label, pick_source, ratio_unit
    from ..analysis.linearise import linear_io, needs_linearising
    from ..analysis.responses import Sweep, ac_grid
    from ..model.freq_spec import AC_KEYS, ac_outputs, check_fields, input_as, source_name, where

    spec, pos = an.spec or {}, an.pos
    check_fields(spec, AC_KEYS, "ac")
    how = input_as(spec, "ac", pos)
    inp = source_name(spec, "input", "ac") if spec.get("input") is not None else None
    work, lin = net, None
    if needs_linearising(net):
        lin, work, inp, _ = linear_io(net, None, inp, ac_outputs(net, spec, pos),
                                      where(spec, "input", pos))
    src, j = pick_source(work, inp, where(spec, "input", pos))
    probes = ac_outputs(work, spec, pos)
    f, per_decade = ac_grid(work, spec, pos, src)
    if len(f) > limit:
        raise InputError(f"ac: {len(f)} frequencies is more than the playground computes"
                         f" ({limit})", where(spec, "points", pos), "use fewer points")
    if job is not None:
        job.check()
    H = Sweep(work, j, probes, how, src.etype.derivative)(f)
    _, unit_in = drive_label(work, src)
    if how == "waveform" and src.etype.derivative:
        unit_in = src.etype.unit
    out = []
    for k, p in enumerate(probes):
        mag, ph = _bode(H[k])
        out.append({"name": p.text, "unit": ratio_unit(p.unit, unit_in), "mag_db": mag,
                    "phase_deg": ph})
    d = {"f": floats(f), "input": src.name, "input_as": how, "points_per_decade": per_decade,
         "probes": out}
    if lin is not None:
        d["linearised_at"] = lin.to_dict().get("linearised_at")
    return d
