"""Command line and `netsim run` glue of the frequency domain: `netsim tf`, analyses ac,
transfer_function and modes: their fields read, computed, their CSV and Bode plots written.

`register(sub)` adds the ``tf`` subcommand to the main parser's subparsers; `run_analysis`
runs one frequency-domain analysis of a netlist for ``netsim run`` and returns
``(dict_for_json, text_for_terminal)``. The fields and their checks are
`netsim.model.freq_spec`'s, the texts `netsim.report.freq_text`'s. Heavy modules are
imported inside the functions.
"""
from __future__ import annotations

import json
import math
import os

from ..errors import InputError
from ..model.freq_spec import (AC_KEYS, INPUT_AS, TF_KEYS, ac_outputs, check_fields, input_as,
                               source_name, where)
from ..report.freq_text import mode_summary, modes_table, tf_report
from .common import CLI, add_out, add_set, overrides

AT = ("operating_point", "rest")    # netsim.analysis.linearise.AT_CHOICES (not imported here)


def register(sub) -> None:
    """Add ``netsim tf`` to an argparse subparsers object."""
    t = sub.add_parser("tf", help="transfer function, poles, zeros, modes; Bode plot; symbolic G(s)")
    t.add_argument("netlist", help="the netlist file (YAML)")
    t.add_argument("--input", metavar="SRC", help="the input source (default: the only source)")
    t.add_argument("--output", metavar="PROBE", help="the output probe, e.g. v(body)"
                   " (default: the netlist's transfer_function output, else its first probe)")
    t.add_argument("--input-as", choices=INPUT_AS, default=None,
                   help="drive (default): the input is what the source imposes (a"
                   " displacement_source's velocity); waveform: the source's own waveform quantity"
                   " (its displacement); in a netlist: input_as: waveform (tf and ac)")
    t.add_argument("--at", choices=AT, default=None,
                   help="a network with laws or switched elements is linearised: at its"
                   " operating point (default) or at rest (each law's slope at 0, each switched"
                   " element in its rest mode); a linear network ignores it")
    t.add_argument("--symbolic", action="store_true",
                   help="also give G(s) in the netlist's parameter names (sympy)")
    t.add_argument("--json", action="store_true",
                   help="print the transfer_function JSON object {num, den, poles, zeros}")
    t.add_argument("--ss", action="store_true",
                   help="also give the state-space matrices A, B, C, D of G(s) (its minimal"
                   " realisation: the eigenvalues of A are the poles); with --json as \"A\","
                   " \"B\", \"C\", \"D\" (lists of rows)")
    t.add_argument("--plot", nargs="?", const="", default=None, metavar="PNG",
                   help="write a Bode plot (default DIR/NAME_tf.png, as netsim run names it)")
    add_set(t)
    add_out(t)
    t.set_defaults(func=cmd_tf)


def cmd_tf(args) -> int:
    """`netsim tf`: print the report (or the JSON object); write the Bode PNG with --plot."""
    from ..model.netlist import load
    from ..analysis.transfer import transfer_function

    net = load(args.netlist, overrides=overrides(args.set))
    an = net.analyses.get("transfer_function")
    spec = an.spec if an is not None else {}
    check_fields(spec, TF_KEYS, "transfer_function")
    inp, out, pos = args.input, args.output, CLI
    if inp is None and spec.get("input") is not None:
        inp, pos = source_name(spec, "input", "transfer_function"), where(spec, "input", an.pos)
    if out is None and spec.get("output") is not None:
        out, pos = spec["output"], where(spec, "output", an.pos)
    how = args.input_as or input_as(spec, "transfer_function", an.pos if an else CLI)
    lin, work, inp, out = linear_network(net, getattr(args, "at", None), inp, out, pos)
    tf = transfer_function(work, inp, out, input_as=how, pos=pos)
    sym = _symbolic(work, tf, how, lin) if args.symbolic else None
    ss = _statespace(work, tf, how, pos) if getattr(args, "ss", False) else None
    png = None
    if args.plot is not None:
        png = args.plot or os.path.join(args.out, f"{net.name}_tf.png")
        plot_tf(tf, work, png)
    if args.json:
        d = tf.to_dict() if lin is None else {**lin.to_dict(), **tf.to_dict()}
        if sym is not None:
            d["symbolic"] = {"num": str(sym[0].num), "den": str(sym[0].den), "check": sym[1]}
        if ss is not None:
            d.update(ss.to_dict())
        print(json.dumps(d, indent=2))
    else:
        if lin is not None:
            print(lin.line())
        print(tf_report(work, tf, sym))
        if ss is not None:
            print(_ss_text(ss))
        if png:
            print(f"wrote {png}")
    return 0


def _statespace(net, tf, input_as, pos):
    """The minimal state-space model of the same input and output as `tf`, without the modes
    `tf` cancelled (so the eigenvalues of A are the poles it prints)."""
    from ..analysis.statespace import state_space, without_modes

    ss = state_space(net, tf.input, [tf.output], input_as=input_as, minimal=True, pos=pos)
    return without_modes(ss, tf.cancelled) if tf.cancelled else ss


def _ss_text(ss) -> str:
    """The matrices as text: ``A =`` then its rows, likewise B, C, D (10 significant digits)."""
    import numpy as np

    lines = [f"state space (minimal realisation, {ss.order} state(s)), input {ss.input_labels[0]}"
             f" [{ss.input_units[0]}], output {ss.outputs[0]} [{ss.output_units[0]}]:"]
    for name in "ABCD":
        M = getattr(ss, name) + 0.0          # no -0
        text = np.array2string(M, precision=10, max_line_width=100) if M.size else "[]"
        lines.append(f"  {name} = " + text.replace("\n", "\n      "))
    return "\n".join(lines)


def _symbolic(net, tf, input_as, lin=None):
    from ..analysis.symbolic import symbolic_transfer_function

    st = symbolic_transfer_function(net, tf.input, tf.output, input_as=input_as,
                                    slopes=lin.symbols() if lin is not None else None)
    return st, st.check(tf)


def linear_network(net, at, inp, out, pos):
    """(its linearisation or None, the network to analyse, the input's name, the output):
    `netsim.analysis.linearise.linear_io`."""
    from ..analysis.linearise import linear_io

    return linear_io(net, at, inp, out, pos)


# ------------------------------------------------------------------ plots

def plot_tf(tf, net, path) -> str:
    """The Bode plot of one transfer function, excitation frequencies and resonances marked."""
    import numpy as np

    from ..analysis.responses import BODE_POINTS, excitation_frequencies, frequency_range, resonances

    exc = excitation_frequencies(net.elements[tf.input])
    lo, hi = frequency_range(tf, [f for _, f in exc])
    f = np.geomspace(lo, hi, BODE_POINTS)
    marks = [(lab, fe) for lab, fe in exc]
    if tf.is_proper and not tf.is_zero:
        marks += [("peak ∞" if g == math.inf else f"peak {g:.4g}", fr)
                  for fr, g in resonances(tf, (lo, hi))]
    from ..report.freq_plots import plot_bode

    return plot_bode(path, f"{net.title}: {tf.describe()}", f,
                     [(tf.output, tf.unit, tf.freqresp(f))], marks)


# ------------------------------------------------------------------ netsim run

def _png(net, out_dir, plot, suffix) -> str:
    """Where a frequency-domain analysis writes its PNG under `netsim run --plot [PNG]`."""
    if not plot:
        return os.path.join(out_dir, f"{net.name}_{suffix}.png")
    plotting = [k for k in net.analyses if k in ("transient", "ac", "transfer_function")]
    if len(plotting) <= 1:
        return plot
    stem, ext = os.path.splitext(plot)
    return f"{stem}_{suffix}{ext or '.png'}"


def run_analysis(net, kind, analysis, out_dir, plot, as_json, at=None):
    """Run one frequency-domain analysis of a netlist for `netsim run`.

    Parameters
    ----------
    net : Network
    kind : {"ac", "transfer_function", "modes"}
    analysis : netsim.model.analyses.Other
        Its fields (`spec`) and position.
    out_dir : str
        Where the ac CSV (and the PNGs) go.
    plot : str or None
        None: no plot; "": the default PNG names; else the PNG (suffixed per analysis
        when the netlist plots more than one).
    as_json : bool
        The caller prints JSON (the text is made either way).
    at : {"operating_point", "rest"}, optional
        Where a network with laws or switched elements is linearised (default: its
        operating point); the JSON entry then says ``"linearised_at"``, the text's first
        line the point.

    Returns
    -------
    tuple
        (a JSON-ready dict, the text for the terminal).
    """
    spec, pos = analysis.spec or {}, analysis.pos
    if kind not in ("transfer_function", "modes", "ac"):
        raise InputError(f"analysis '{kind}' is not a frequency-domain analysis", pos)
    return _run_one(net, kind, spec, pos, out_dir, plot, at)


def _run_one(net, kind, spec, pos, out_dir, plot, at):
    """`run_analysis` of one checked kind: linearised where the network needs it."""
    from ..analysis.linearise import linear_io, linearise_for, needs_linearising

    if kind == "transfer_function":
        check_fields(spec, TF_KEYS, kind)
        inp = source_name(spec, "input", kind) if spec.get("input") is not None else None
        here = where(spec, "output" if "output" in spec else "input", pos)
        from ..analysis.transfer import transfer_function

        lin, work, inp, out = linear_network(net, at, inp, spec.get("output"), here)
        tf = transfer_function(work, inp, out, input_as=input_as(spec, kind, pos), pos=here)
        text = tf_report(work, tf)
        if plot is not None:
            text += f"\nwrote {plot_tf(tf, work, _png(net, out_dir, plot, 'tf'))}"
        return _said(lin, tf.to_dict(), text)
    if kind == "modes":
        check_fields(spec, (), kind)
        lin = linearise_for(net, at, pos)
        return _said(lin, *_modes(lin.net if lin is not None else net))
    check_fields(spec, AC_KEYS, "ac")
    if not needs_linearising(net):
        return _ac(net, spec, pos, out_dir, plot)
    inp = source_name(spec, "input", "ac") if spec.get("input") is not None else None
    lin, work, inp, _outs = linear_io(net, at, inp, ac_outputs(net, spec, pos),
                                      where(spec, "input", pos))
    return _said(lin, *_ac(work, spec, pos, out_dir, plot, inp))


def _said(lin, d, text):
    """A linearised analysis's JSON entry and text: ``linearised_at`` (and the point) first
    in the entry, the point on the text's first line; unchanged for a linear network."""
    if lin is None:
        return d, text
    return {**lin.to_dict(), **d}, f"{lin.line()}\n{text}"


def _modes(net):
    from ..analysis.modes import modes, stages

    ms, st = modes(net), stages(net)
    d = {"modes": [m.to_dict() for m in ms], "overdamped": bool(ms) and all(
        m.kind == "overdamped" for m in ms), "stages": st}
    lines = [f"{net.title}: {len(ms)} natural mode(s), every source at rest"] + modes_table(ms)
    return d, "\n".join(lines + mode_summary(net, ms, st))


def write_ac_csv(path, f, probes, units, H) -> str:
    """``f [Hz]`` then ``|P| [unit]``, ``P [dB]``, ``P phase [deg]`` per probe; atomic write."""
    import numpy as np

    from ..model.results import atomic_write
    from ..read.csvio import write_columns

    mag = np.abs(H)
    with np.errstate(divide="ignore"):
        cols = [f] + [c for k in range(len(probes)) for c in
                      (mag[k], 20 * np.log10(mag[k]), np.degrees(np.unwrap(np.angle(H[k]))))]
    header = ["f [Hz]"] + [h for p, u in zip(probes, units) for h in
                           (f"|{p.text}| [{u}]", f"{p.text} [dB]", f"{p.text} phase [deg]")]
    return atomic_write(path, lambda fh: write_columns(fh, header, cols))


def _ac(net, spec, pos, out_dir, plot, inp=None):
    """The ac analysis: sweep, CSV, summary (largest |G| refined as tf's resonances), plot;
    `inp` the input source's name where it was resolved already (a linearised network)."""
    import numpy as np

    from ..analysis.drive import drive_label, pick_source, ratio_unit
    from ..analysis.modes import modes
    from ..analysis.responses import Sweep, ac_grid, band_max, excitation_frequencies, undamped_hz

    check_fields(spec, AC_KEYS, "ac")
    how = input_as(spec, "ac", pos)
    if inp is None and spec.get("input") is not None:
        inp = source_name(spec, "input", "ac")
    src, j = pick_source(net, inp, where(spec, "input", pos))
    probes = ac_outputs(net, spec, pos)
    f, per_decade = ac_grid(net, spec, pos, src)
    sweep = Sweep(net, j, probes, how, src.etype.derivative)
    H = sweep(f)
    drive, unit_in = drive_label(net, src)
    if how == "waveform" and src.etype.derivative:
        drive, unit_in = "its waveform", src.etype.unit
    units = [ratio_unit(p.unit, unit_in) for p in probes]
    csv_path = write_ac_csv(os.path.join(out_dir, f"{net.name}_ac.csv"), f, probes, units, H)
    exc = excitation_frequencies(src)
    He = sweep([fe for _, fe in exc]) if exc else None
    axis = undamped_hz(m.pole for m in modes(net))
    mag = np.abs(H)
    outs = {}
    band = (f"at {f[0]:.5g} Hz, a single frequency" if len(f) == 1 else f"{f[0]:.4g} .. {f[-1]:.4g}"
            f" Hz, {len(f)} points ({f'{per_decade} per decade' if per_decade else 'total'})")
    lines = [f"{net.title}: ac {band}, input {src.name} ({drive}, {unit_in})"]
    for k, p in enumerate(probes):
        fk, gk = band_max(lambda x, k=k: float(np.abs(sweep(x)[k, 0])), f, mag[k], axis)
        e = outs[p.text] = {"unit": units[k], "max_gain": gk if math.isfinite(gk) else None,
                            "max_at_hz": float(fk)}
        txt = f"  {p.text} [{units[k]}]: max |G| = {'∞' if gk == math.inf else f'{gk:.5g}'} at {fk:.5g} Hz"
        for i, (lab, fe) in enumerate(exc):
            e.setdefault("excitation", []).append({"label": lab, "hz": fe, "gain": float(abs(He[k, i]))})
            txt += f"; {lab} {fe:.5g} Hz: {abs(He[k, i]):.5g}"
        lines.append(txt)
    d = {"points": len(f), "points_per_decade": per_decade, "f_start": float(f[0]),
         "f_stop": float(f[-1]), "input": src.name, "input_as": how, "outputs": outs, "csv": csv_path}
    wrote = f"wrote {csv_path}"
    if plot is not None:
        from ..report.freq_plots import plot_bode

        d["png"] = plot_bode(_png(net, out_dir, plot, "ac"), f"{net.title}: ac, input {src.name}",
                             f, [(p.text, units[k], H[k]) for k, p in enumerate(probes)], exc)
        wrote += f" and {d['png']}"
    return d, "\n".join(lines + [wrote])
