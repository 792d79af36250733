"""Command line and `netsim run` glue of the frequency domain: `netsim tf`, analyses ac,
transfer_function and modes, their reports, CSV and Bode plots.

`register(sub)` adds the ``tf`` subcommand to the main parser's subparsers; `run_analysis`
runs one frequency-domain analysis of a netlist for ``netsim run`` and returns
``(dict_for_json, text_for_terminal)``. Heavy modules are imported inside the functions.
"""
from __future__ import annotations

import json
import math
import os

from ..errors import InputError, Pos
from ..tables import table_lines

CLI = Pos("<command line>")
# the analyses' fields and checks live below the command line (check and schema read them)
from ..model.freq_spec import AC_KEYS, DEFAULT_PER_DECADE, INPUT_AS, MAX_AC_POINTS, TF_KEYS, check_fields as _fields, input_as as _input_as, points as _points, source_name as _name, where as _where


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
    t.add_argument("--symbolic", action="store_true",
                   help="also give G(s) in the netlist's parameter names (sympy)")
    t.add_argument("--json", action="store_true",
                   help="print the transfer_function JSON object {num, den, poles, zeros}")
    t.add_argument("--plot", nargs="?", const="", default=None, metavar="PNG",
                   help="write a Bode plot (default DIR/NAME_tf.png, as netsim run names it)")
    t.add_argument("--set", action="append", metavar="NAME=VALUE", help="override a parameter")
    t.add_argument("--out", default="results", metavar="DIR", help="output directory (default results/)")
    t.set_defaults(func=cmd_tf)


def cmd_tf(args) -> int:
    """`netsim tf`: print the report (or the JSON object); write the Bode PNG with --plot."""
    import netsim
    from ..analysis.transfer import transfer_function

    from .common import overrides

    net = netsim.load(args.netlist, overrides=overrides(args.set))
    an = net.analyses.get("transfer_function")
    spec = an.spec if an is not None else {}
    _fields(spec, TF_KEYS, "transfer_function")
    inp, out, pos = args.input, args.output, CLI
    if inp is None and spec.get("input") is not None:
        inp, pos = _name(spec, "input", "transfer_function"), _where(spec, "input", an.pos)
    if out is None and spec.get("output") is not None:
        out, pos = spec["output"], _where(spec, "output", an.pos)
    how = args.input_as or _input_as(spec, "transfer_function", an.pos if an else CLI)
    tf = transfer_function(net, inp, out, input_as=how, pos=pos)
    sym = _symbolic(net, tf, how) if args.symbolic else None
    png = None
    if args.plot is not None:
        png = args.plot or os.path.join(args.out, f"{net.name}_tf.png")
        plot_tf(tf, net, png)
    if args.json:
        d = tf.to_dict()
        if sym is not None:
            d["symbolic"] = {"num": str(sym[0].num), "den": str(sym[0].den), "check": sym[1]}
        print(json.dumps(d, indent=2))
    else:
        print(tf_report(net, tf, sym))
        if png:
            print(f"wrote {png}")
    return 0


def _symbolic(net, tf, input_as):
    from ..analysis.symbolic import symbolic_transfer_function

    st = symbolic_transfer_function(net, tf.input, tf.output, input_as=input_as)
    return st, st.check(tf)


# ------------------------------------------------------------------ reports

def _c(z, digits=5) -> str:
    """``a ± bj`` text of a root; a part below 1e-9·|z| (rounding) is 0 and never ``-0``."""
    z = complex(z)
    re, im = (0.0 if abs(x) <= 1e-9 * abs(z) else x + 0.0 for x in (z.real, z.imag))
    if im == 0:
        return f"{re:.{digits}g}"
    return f"{re:.{digits}g} {'+' if im > 0 else '-'} {abs(im):.{digits}g}j"


def _roots_text(roots) -> str:
    """Roots in their given order, a conjugate pair as one ``a ± bj``, repeats as ``(×n)``."""
    groups: list = []
    for r in (complex(r) for r in roots if r.imag >= 0):
        if groups and abs(groups[-1][0] - r) <= 1e-6 * abs(r):
            groups[-1][1] += 1
        else:
            groups.append([r, 1])
    items = [_c(r).replace(" + ", " ± ") + (f" (×{n})" if n > 1 else "") for r, n in groups]
    return ", ".join(items) or "none"


def _gain(g) -> str:
    """``5.0252 (14.02 dB)``, or ``∞ (an undamped mode)``."""
    return "∞ (an undamped mode: no damping limits it)" if g == math.inf else f"{g:.5g} ({_db(g)})"


def _db(g) -> str:
    if not g:
        return "-inf dB"
    if not math.isfinite(g):
        return "inf"
    return f"{20 * math.log10(g) + 0.0:.2f} dB".replace("-0.00", "0.00")


def modes_table(mode_list) -> list:
    """Lines describing each mode: pole, f_n, ζ, time constant and what kind of mode it is."""
    rows = [("pole [1/s]", "f_n [Hz]", "zeta", "tau [s]", "kind")]
    for m in mode_list:
        zeta = "-" if m.damping_ratio is None else f"{m.damping_ratio:.4g}"
        tau = ("-" if m.time_constant is None else "∞" if m.time_constant == math.inf
               else f"{m.time_constant:.5g}")
        kind = {"overdamped": "real pole: overdamped, no oscillation",
                "oscillating": f"oscillating, f_d = {m.damped_frequency_hz:.5g} Hz",
                "undamped": "undamped: oscillates forever (no damping), ζ = 0",
                "rigid": "pole at s = 0: rigid-body motion / integrator, no restoring force",
                "unstable": "UNSTABLE (right half-plane)"}[m.kind]
        mult = f" (×{m.multiplicity})" if m.multiplicity > 1 else ""
        rows.append((_c(m.pole).replace(" + ", " ± ") + mult, f"{m.frequency_hz:.5g}", zeta, tau, kind))
    return table_lines(rows, rule=False, indent="    ", free_last=True)


def _mode_summary(mode_list, stage_list) -> list:
    lines = []
    if mode_list and all(m.kind == "overdamped" for m in mode_list):
        lines.append("  every pole is real: every mode is overdamped (no oscillation; ζ = 1 is the"
                     " convention for a real pole)")
    for st in stage_list:
        z = st["damping_ratio"]
        word = "overdamped" if z > 1 else ("critically damped" if z == 1 else "underdamped")
        lines.append(f"  stage {st['mass']} on {st['spring']} ∥ {st['damper']}: ζ = b/(2√(k·m)) ="
                     f" {z:.3g} ({word}), f_n = {st['natural_frequency_hz']:.4g} Hz (rest held rigid)")
    return lines


def tf_report(net, tf, sym=None) -> str:
    """The terminal report of a transfer function: G(s), poles, zeros, gains, modes, notes."""
    from ..analysis.responses import excitation_frequencies, frequency_range, resonances
    from ..analysis.transfer import poly_text
    from ..analysis.modes import group_modes, stages

    src = net.elements[tf.input]
    head = (f"{net.name}: {tf.describe()}   [input {tf.input} ({tf.source_type}): {tf.input_label}"
            f" in {tf.input_unit}; output in {tf.output_unit}; G in {tf.unit}]")
    n, d = poly_text(tf.num), poly_text(tf.den)
    w = max(len(n), len(d))
    lines = [head, "", f"         {n.center(w)}", f"  G(s) = {'-' * w}", f"         {d.center(w)}", ""]
    lines.append(f"  poles [1/s]: {_roots_text(tf.poles)}")
    lines.append(f"  zeros [1/s]: {_roots_text(tf.zeros)}")
    dc = tf.dc_gain
    lines.append(f"  DC gain:     {dc + 0.0:.10g}" + (f" ({_db(abs(dc))})" if dc and math.isfinite(dc) else ""))
    ms = group_modes(tf.poles)
    if ms:
        lines += ["  modes of G:"] + modes_table(ms)
        lines += _mode_summary(ms, stages(net))
    exc = excitation_frequencies(src)
    if not tf.is_zero and tf.is_proper:
        peaks = resonances(tf, frequency_range(tf, [f for _, f in exc]))
        for f, g in peaks:
            lines.append(f"  resonance: {f:.5g} Hz, |G| = {_gain(g)}")
        if not peaks:
            lines.append("  resonance: none (|G| has no peak)")
    for label, f in exc:
        g = complex(tf.freqresp(f))
        lines.append(f"  at {label} = {f:.5g} Hz: |G| = {abs(g):.5g} ({_db(abs(g))}),"
                     f" phase {math.degrees(math.atan2(g.imag, g.real)):.4g}°")
    lines += [f"  note: {t}" for t in _notes(tf, src)]
    if sym is not None:
        st, err = sym
        lines += ["", f"  symbolic (sympy), in the netlist's parameters: {tf.describe()} = N(s)/D(s)",
                  st.text()]
        ok = "matches" if err < 1e-8 else "DIFFERS FROM"
        lines.append(f"  check: with the parameter values it {ok} the numeric G(s)"
                     f" (largest relative difference {err:.2g})")
    return "\n".join(lines)


def _notes(tf, src) -> list:
    out = []
    if src.etype.derivative and tf.input_label != src.name:
        from ..model.library import domains

        q = domains()[src.domain].across["quantity"]
        out.append(f"{src.name} is a {src.etype.name}: the input is the {q} it imposes,"
                   f" {tf.input_label} = s·{src.name}(s), so G of a v(...) output is also the"
                   f" displacement ratio X(s)/{src.name}(s); --input-as waveform gives G per"
                   f" {src.etype.unit} of {src.name} instead")
    if tf.is_zero:
        out.append(f"G = 0: {tf.output} does not depend on {tf.input} (modes cancelled: all)")
    if tf.cancelled and not tf.is_zero:
        out.append(f"{len(tf.cancelled)} pole-zero pair(s) cancelled (|p − z| < 1e-6·|p|), at"
                   f" {_roots_text(tf.cancelled)}: states that do not show in G (a mode this input does not"
                   " excite or this output does not see, or an integrator undone by a derivative)")
    k = tf.poles_at_zero
    if k:
        out.append(f"G has {k} pole(s) at s = 0: an integrator (a free mass driven by a force, or a"
                   " displacement of a velocity input); the DC gain is infinite and a constant"
                   " input makes the output grow without bound")
    if not tf.is_proper:
        out.append(f"G is improper (numerator degree {len(tf.num) - 1} > denominator degree"
                   f" {len(tf.den) - 1}): the output follows derivatives of the input (e.g. the"
                   " force m·s·V that moves a mass at a prescribed velocity); |G| grows without"
                   " bound with frequency and G has no state-space form")
    if any(p.real > 0 for p in tf.poles):
        out.append("G has poles in the right half-plane: unstable")
    if tf.accuracy > 1e-6:
        out.append(f"this polynomial form reproduces the network only to {tf.accuracy:.1g} (relative)"
                   " over the band of its poles and zeros: a high-order G whose coefficients span"
                   " many decades; the ac analysis solves the network directly at each frequency")
    return out


# ------------------------------------------------------------------ plots

def plot_bode(path, title, f, curves, marks=()) -> str:
    """`netsim.analysis.responses.plot_bode`: curves (label, unit, H), one magnitude axis per unit."""
    from ..report.freq_plots import plot_bode as plot

    return plot(path, title, f, curves, marks)


def plot_tf(tf, net, path) -> str:
    """The Bode plot of one transfer function, excitation frequencies and resonances marked."""
    import numpy as np

    from ..analysis.responses import excitation_frequencies, frequency_range, resonances

    exc = excitation_frequencies(net.elements[tf.input])
    lo, hi = frequency_range(tf, [f for _, f in exc])
    f = np.geomspace(lo, hi, 801)
    marks = [(lab, fe) for lab, fe in exc]
    if tf.is_proper and not tf.is_zero:
        marks += [("peak ∞" if g == math.inf else f"peak {g:.4g}", fr)
                  for fr, g in resonances(tf, (lo, hi))]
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


def run_analysis(net, kind, analysis, out_dir, plot, as_json):
    """Run one analysis `ac`, `transfer_function` or `modes`; return (dict_for_json, text)."""
    spec, pos = analysis.spec or {}, analysis.pos
    if kind == "transfer_function":
        _fields(spec, TF_KEYS, kind)
        inp = _name(spec, "input", kind) if spec.get("input") is not None else None
        where = _where(spec, "output" if "output" in spec else "input", pos)
        from ..analysis.transfer import transfer_function

        tf = transfer_function(net, inp, spec.get("output"), input_as=_input_as(spec, kind, pos),
                               pos=where)
        text = tf_report(net, tf)
        if plot is not None:
            text += f"\nwrote {plot_tf(tf, net, _png(net, out_dir, plot, 'tf'))}"
        return tf.to_dict(), text
    if kind == "modes":
        _fields(spec, (), kind)
        return _modes(net)
    if kind == "ac":
        return _ac(net, spec, pos, out_dir, plot)
    raise InputError(f"analysis '{kind}' is not a frequency-domain analysis", pos)


def _modes(net):
    from ..analysis.modes import modes, stages

    ms, st = modes(net), stages(net)
    d = {"modes": [m.to_dict() for m in ms], "overdamped": bool(ms) and all(
        m.kind == "overdamped" for m in ms), "stages": st}
    lines = [f"{net.title}: {len(ms)} natural mode(s), every source at rest"] + modes_table(ms)
    return d, "\n".join(lines + _mode_summary(ms, st))


def write_ac_csv(path, f, probes, units, H) -> str:
    """``f [Hz]`` then ``|P| [unit]``, ``P [dB]``, ``P phase [deg]`` per probe; atomic write."""
    import csv

    import numpy as np

    from ..model.results import atomic_write

    mag = np.abs(H)
    with np.errstate(divide="ignore"):
        cols = [f] + [c for k in range(len(probes)) for c in
                      (mag[k], 20 * np.log10(mag[k]), np.degrees(np.unwrap(np.angle(H[k]))))]
    header = ["f [Hz]"] + [h for p, u in zip(probes, units) for h in
                           (f"|{p.text}| [{u}]", f"{p.text} [dB]", f"{p.text} phase [deg]")]

    def write(fh):
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(header)
        w.writerows([repr(float(x)) for x in row] for row in np.array(cols).T)

    return atomic_write(path, write)


def _ac(net, spec, pos, out_dir, plot):
    """The ac analysis: sweep, CSV, summary (largest |G| refined as tf's resonances), plot."""
    import numpy as np

    from ..model.analyses import resolve_probe
    from ..analysis.drive import drive_label as _drive_label, pick_source, ratio_unit
    from ..analysis.modes import modes
    from ..analysis.responses import excitation_frequencies
    from ..analysis.responses import Sweep, ac_grid as _ac_grid, band_max, undamped_hz

    _fields(spec, AC_KEYS, "ac")
    how = _input_as(spec, "ac", pos)
    inp = _name(spec, "input", "ac") if spec.get("input") is not None else None
    src, j = pick_source(net, inp, _where(spec, "input", pos))
    raw = spec.get("outputs")
    if raw is None:
        probes = list(net.probes)
    else:
        items = raw if isinstance(raw, list) else [raw]
        probes = [resolve_probe(net, p, raw.where(i) if hasattr(raw, "item_pos")
                                else _where(spec, "outputs", pos)) for i, p in enumerate(items)]
    f, per_decade = _ac_grid(net, spec, pos, src)
    sweep = Sweep(net, j, probes, how, src.etype.derivative)
    H = sweep(f)
    drive, unit_in = _drive_label(net, src)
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
        d["png"] = plot_bode(_png(net, out_dir, plot, "ac"), f"{net.title}: ac, input {src.name}",
                             f, [(p.text, units[k], H[k]) for k, p in enumerate(probes)], exc)
        wrote += f" and {d['png']}"
    return d, "\n".join(lines + [wrote])
