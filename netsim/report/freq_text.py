"""The texts of the frequency domain: `netsim tf`'s report of a transfer function and the
table of a network's natural modes (also `netsim run`'s modes analysis).

Roots are written ``a ± bj`` (a conjugate pair once, repeats as ``(×n)``), gains with their
dB, modes with their frequency, damping ratio, time constant and what kind of motion they
are, and each stage's damping ratio with its formula in the parameters of the network's own
domain (``b/(2√(k·m))`` for a mass on a spring ∥ damper, ``1/(2R·√(C/L))`` for a capacitor
on an inductor ∥ resistor: the library says which type plays which role). Light: the
analysis modules are imported inside the functions.
"""
from __future__ import annotations

import math

from ..tables import table_lines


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
    """The table of modes: pole, f_n, ζ, time constant and what kind of motion each is.

    Parameters
    ----------
    mode_list : list of netsim.analysis.modes.Mode

    Returns
    -------
    list of str
        The header row and one row per mode, indented four spaces, the last column free.
    """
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


def zeta_formula(domain: str) -> str:
    """The damping ratio of a stage of `domain` in its parameters' names.

    A stage is an across store (A) on a through store ∥ a dissipator (T ∥ D); with p each
    kind's coefficient, ζ = (1/p_D) / (2√(p_A / p_T)). Each role is written in the name of
    the library's type that plays it (`netsim.analysis.drive.stage_labels`) and that type's
    parameter: ``b/(2√(k·m))`` in translational mechanics (p_D = 1/b, p_T = 1/k, p_A = m),
    ``1/(2R·√(C/L))`` in circuits (p_D = R, p_T = L, p_A = C).

    Parameters
    ----------
    domain : str
        The domain of the stage's elements.

    Returns
    -------
    str
        The formula; ``ζ`` alone when a role has no single type with a parameter there.
    """
    from ..analysis.drive import stage_labels
    from ..model.library import domains

    types, labels = domains()[domain].types, stage_labels(domain)
    roles = {}
    for role, inverse in (("damper", True), ("spring", True), ("mass", False)):
        t = types.get(labels[role])
        if t is None or not t.param:
            return "ζ"
        roles[role] = (t.param, t.reciprocal == inverse)   # (name, does ζ read it as it is?)
    (g, g_as_is), root = roles["damper"], [roles["spring"], roles["mass"]]
    num = "·".join(x for x, as_is in root if as_is) or "1"
    den = "·".join(x for x, as_is in root if not as_is)
    sqrt = f"√({num}/{den})" if den else f"√({num})"
    return f"{g}/(2{sqrt})" if g_as_is else f"1/(2{g}·{sqrt})"


def mode_summary(net, mode_list, stage_list) -> list:
    """Lines after the mode table: all modes overdamped, and each stage's damping ratio
    (`netsim.analysis.modes.stages`) with its formula in the network's parameters."""
    lines = []
    if mode_list and all(m.kind == "overdamped" for m in mode_list):
        lines.append("  every pole is real: every mode is overdamped (no oscillation; ζ = 1 is the"
                     " convention for a real pole)")
    for st in stage_list:
        z = st["damping_ratio"]
        word = "overdamped" if z > 1 else ("critically damped" if z == 1 else "underdamped")
        formula = zeta_formula(net.elements[st["mass"]].domain)
        lines.append(f"  stage {st['mass']} on {st['spring']} ∥ {st['damper']}: ζ = {formula} ="
                     f" {z:.3g} ({word}), f_n = {st['natural_frequency_hz']:.4g} Hz (rest held rigid)")
    return lines


def tf_report(net, tf, sym=None) -> str:
    """The terminal report of a transfer function (`netsim tf`, `netsim run`'s transfer_function).

    Parameters
    ----------
    net : Network
    tf : netsim.analysis.transfer.TransferFunction
    sym : tuple, optional
        (the symbolic G(s), its largest relative difference from `tf`), for ``--symbolic``.

    Returns
    -------
    str
        G(s) as a fraction, poles, zeros, DC gain, the modes of G with the stages, the
        resonances, |G| and phase at the source's excitation frequencies, and notes.
    """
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
        lines += mode_summary(net, ms, stages(net))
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


# ------------------------------------------------------------------ G(s) in LaTeX

def latex_number(x: float, digits: int = 10) -> str:
    """A float in LaTeX: ``5572.712624``, ``1.5 \\times 10^{-7}`` (the notebook's G(s), the
    playground's tf tab)."""
    text = f"{x:.{digits}g}"
    if "e" not in text:
        return text
    mant, exp = text.split("e")
    return f"{mant} \\times 10^{{{int(exp)}}}"


def latex_sum(terms) -> str:
    """``c_n\\,s^{n} + ... - c_0`` from (power, negative, coefficient LaTeX, is one) per
    nonzero term, highest power first."""
    parts = []
    for p, neg, cs, one in terms:
        power = "" if p == 0 else ("s" if p == 1 else f"s^{{{p}}}")
        parts.append(("- " if neg else "+ ") + (cs if not power else power if one else f"{cs}\\,{power}"))
    text = " ".join(parts) or "0"
    return text[2:] if text.startswith("+ ") else "-" + text[2:]


def latex_poly(c, digits: int = 10) -> str:
    """A polynomial in s (coefficients highest power first) in LaTeX: ``5572.7\\,s^{2} + 269400``."""
    deg = len(c) - 1
    return latex_sum((deg - i, a < 0, latex_number(abs(a), digits), abs(a) == 1)
                      for i, a in enumerate(map(float, c)) if a != 0)
