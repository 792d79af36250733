"""What a student hits in the first hour, frequency side: undamped modes, spring loops
through ground, single-frequency and refined ac sweeps, plot names and plot layout.

References are closed forms (ω = √(k/m) and the fixed-fixed chain's √(k/m), √(3k/m); the
series RLC's peak 1/(2ζ√(1 − ζ²)) at ω0√(1 − 2ζ²); base-excitation transmissibility) and
eigenvalues computed here with numpy from M, B, K written out by hand.
"""
from __future__ import annotations

import argparse
import csv
import json
import math

import numpy as np
import pytest

import netsim
from netsim.errors import InputError
from netsim.analysis.modes import modes
from netsim.analysis.transfer import transfer_function

SPRING = """
netsim: 1
name: spring
domain: translational
parameters: {m0: 2 kg, k0: 800 N/m}
elements:
  M: {type: mass, nodes: [x1], m: m0}
  K: {type: spring, nodes: [x1, ground], k: k0}
  F: {type: force_source, nodes: [ground, x1], waveform: 1}
analyses:
  modes:
probes: [x(x1), v(x1)]
"""

# ground -k- m1 -k- m2 -k- ground, m = 1 kg, k = 100 N/m
FIXED2 = """
netsim: 1
name: fixed2
domain: translational
elements:
  M1: {type: mass, nodes: [x1], m: 1 kg}
  M2: {type: mass, nodes: [x2], m: 1 kg}
  K1: {type: spring, nodes: [ground, x1], k: 100 N/m}
  K2: {type: spring, nodes: [x1, x2], k: 100 N/m}
  K3: {type: spring, nodes: [x2, ground], k: 100 N/m}
  F: {type: force_source, nodes: [ground, x1], waveform: 1}
analyses:
  modes:
probes: [x(x1), v(x1)]
"""

# a mass between two walls: both springs go from the mass to ground
WALLS = """
netsim: 1
name: walls
domain: translational
elements:
  M1: {type: mass, nodes: [x1], m: 2 kg}
  K1: {type: spring, nodes: [ground, x1], k: 300 N/m}
  K2: {type: spring, nodes: [x1, ground], k: 500 N/m}
probes: [v(x1)]
"""

FREE2 = """
netsim: 1
name: free2
domain: translational
elements:
  M1: {type: mass, nodes: [x1], m: 1 kg}
  M2: {type: mass, nodes: [x2], m: 3 kg}
  K: {type: spring, nodes: [x1, x2], k: 300 N/m}
probes: [v(x1)]
"""

RLC = """
netsim: 1
name: rlc
title: Series RLC driven by a voltage source, a title long enough to need wrapping in a Bode plot
domain: electrical
parameters: {R: 20 ohm, L: 10 mH, C: 1 uF}
elements:
  V1: {type: voltage_source, nodes: [in, 0], waveform: 1}
  R1: {type: resistor, nodes: [in, a], R: R}
  L1: {type: inductor, nodes: [a, out], L: L}
  C1: {type: capacitor, nodes: [out, 0], C: C}
analyses:
  ac: {start: 100 Hz, stop: 10 kHz, points: 50, outputs: [v(out), i(L1)]}
probes: [v(out), i(L1)]
"""

SDOF = """
netsim: 1
name: sdof
domain: translational
parameters: {m0: 1 kg, k0: 400 N/m, b0: 4 N*s/m}
elements:
  M: {type: mass, nodes: [mass], m: m0}
  K: {type: spring, nodes: [base, mass], k: k0}
  B: {type: damper, nodes: [base, mass], b: b0}
  Yb: {type: displacement_source, nodes: [base, ground],
       waveform: {shape: sine, amplitude: 10 mm, frequency: 30 rad/s}}
analyses:
  ac: AC
probes: [v(mass), x(mass)]
"""


def tf_cli(argv):
    """`netsim tf ...` through cli_freq.register with our own parser; its exit status."""
    from netsim.cli.freq import register

    p = argparse.ArgumentParser(prog="netsim")
    register(p.add_subparsers())
    args = p.parse_args(["tf", *argv])
    return args.func(args)


def run(net, kind, out, plot=None, as_json=False):
    from netsim.cli.freq import run_analysis

    return run_analysis(net, kind, net.analyses[kind], str(out), plot, as_json)


def sdof(ac: str, file="sdof.yaml"):
    return netsim.loads(SDOF.replace("AC", ac), file=file)


def second_order_eigs(M, B, K):
    """Eigenvalues of M q'' + B q' + K q = 0 from its first-order companion (numpy)."""
    n = len(M)
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K, -Mi @ B]])
    return np.linalg.eigvals(A)


# ------------------------------------------------------------------ item 2: undamped modes

def test_undamped_mode_is_undamped_not_unstable(tmp_path):
    """m = 2 kg on k = 800 N/m: ω = √(k/m) = 20 rad/s exactly on the imaginary axis, ζ = 0,
    τ = ∞ (null in JSON), kind undamped; the table has no -0 and no run-together columns."""
    net = netsim.loads(SPRING)
    (m,) = modes(net)
    assert m.kind == "undamped"
    assert m.pole.real == 0.0 and m.pole.imag == pytest.approx(20.0, rel=1e-13)
    assert m.damping_ratio == 0.0 and math.copysign(1, m.damping_ratio) == 1.0
    assert m.time_constant == math.inf
    d = m.to_dict()
    assert d["time_constant_s"] is None and d["kind"] == "undamped" and d["pole"][0] == 0.0
    json.dumps(d, allow_nan=False)
    out, text = run(net, "modes", tmp_path)
    assert "UNSTABLE" not in text and "unstable" not in text
    assert "-0 " not in text and "e-1" not in text
    row = text.splitlines()[2].split()
    # pole "0 ± 20j", f_n, zeta, tau, kind...
    assert row[:6] == ["0", "±", "20j", f"{20 / (2 * math.pi):.5g}", "0", "∞"]
    assert "undamped" in row[6]


def test_undamped_chain_poles_zeros_and_json(capsys):
    """The fixed-fixed chain driven at m1: poles ±j√(k/m), ±j√(3k/m); x(x1)/F has zeros at
    ±j√(2k/m) (m2 s² + 2k = 0). Every real part is exactly 0, in the text and in tf --json."""
    import tempfile

    k, m = 100.0, 1.0
    net = netsim.loads(FIXED2)
    tf = transfer_function(net, output="x(x1)")
    assert tf.poles.real.tolist() == [0.0] * 4
    np.testing.assert_allclose(sorted(tf.poles.imag), [-math.sqrt(3 * k / m), -math.sqrt(k / m),
                                                       math.sqrt(k / m), math.sqrt(3 * k / m)],
                               rtol=1e-12)
    assert tf.zeros.real.tolist() == [0.0, 0.0]
    np.testing.assert_allclose(sorted(tf.zeros.imag), [-math.sqrt(2 * k / m), math.sqrt(2 * k / m)],
                               rtol=1e-12)
    assert [md.kind for md in modes(net)] == ["undamped", "undamped"]
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as fh:
        fh.write(FIXED2)
    assert tf_cli([fh.name, "--output", "x(x1)", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert [p[0] for p in d["poles"]] == [0.0] * 4 and [z[0] for z in d["zeros"]] == [0.0] * 2
    assert tf_cli([fh.name, "--output", "x(x1)"]) == 0
    text = capsys.readouterr().out
    poles = next(line for line in text.splitlines() if "poles [1/s]" in line)
    assert poles.split(":", 1)[1].strip() == "0 ± 10j, 0 ± 17.321j"
    assert "UNSTABLE" not in text and "right half-plane" not in text and "e-1" not in text
    # an undamped resonance has no finite peak
    assert "resonance: 1.5915 Hz, |G| = ∞" in text


def test_small_damping_is_kept():
    """ζ = 1e-6 (b = 2ζ√(km)) is real damping, far above rounding: still oscillating, ζ exact."""
    zeta = 1e-6
    b = 2 * zeta * math.sqrt(800 * 2)
    net = netsim.loads(SPRING.replace("  F:", f"  B: {{type: damper, nodes: [x1, ground], b: {b!r}}}\n  F:"))
    (m,) = modes(net)
    assert m.kind == "oscillating"
    assert m.damping_ratio == pytest.approx(zeta, rel=1e-8)


# ------------------------------------------------------------------ item 3: loops of springs

def test_fixed_fixed_chain_has_two_modes_and_no_rigid_one():
    """ground–k–m1–k–m2–k–ground: exactly ω = √(k/m) and √(3k/m), ζ = 0, undamped, no rigid."""
    k, m = 100.0, 1.0
    ms = modes(netsim.loads(FIXED2))
    assert [md.kind for md in ms] == ["undamped", "undamped"]
    np.testing.assert_allclose([md.natural_frequency for md in ms],
                               [math.sqrt(k / m), math.sqrt(3 * k / m)], rtol=1e-12)
    assert [md.damping_ratio for md in ms] == [0.0, 0.0]


def test_mass_between_two_walls():
    """Both springs from the mass to ground: one mode, ω = √((k1 + k2)/m) = 20 rad/s."""
    (md,) = modes(netsim.loads(WALLS))
    assert md.kind == "undamped"
    assert md.natural_frequency == pytest.approx(math.sqrt(800 / 2), rel=1e-12)


def test_free_free_chain_keeps_its_rigid_mode():
    """m1 –k– m2 and nothing else: one rigid mode (momentum) and ω² = k(1/m1 + 1/m2)."""
    ms = modes(netsim.loads(FREE2))
    assert [md.kind for md in ms] == ["rigid", "undamped"]
    assert ms[1].natural_frequency == pytest.approx(math.sqrt(300 * (1 + 1 / 3)), rel=1e-12)


def test_damped_fixed_chain_matches_numpy():
    """The fixed chain with dampers beside K1 and K2: the modes are the eigenvalues of the
    second-order system (numpy, from M, B, K typed in here), no pole at 0."""
    text = FIXED2.replace("  F:", "  B1: {type: damper, nodes: [ground, x1], b: 3 N*s/m}\n"
                          "  B2: {type: damper, nodes: [x1, x2], b: 0.5 N*s/m}\n  F:")
    ms = modes(netsim.loads(text))
    K = np.array([[200.0, -100.0], [-100.0, 200.0]])
    B = np.array([[3.5, -0.5], [-0.5, 0.5]])
    ref = second_order_eigs(np.eye(2), B, K)
    ref = sorted(ref[ref.imag > 0], key=abs)
    assert [md.kind for md in ms] == ["oscillating", "oscillating"]
    np.testing.assert_allclose([md.pole for md in ms], ref, rtol=1e-12)


def test_inductor_loop_has_no_zero_mode():
    """The electrical case: L1 ∥ L2 ∥ C (a loop of inductors through ground) is one LC mode,
    ω = 1/√((L1∥L2)·C); the loop's circulating current is not a mode."""
    net = netsim.loads("""
netsim: 1
name: lloop
domain: electrical
elements:
  L1: {type: inductor, nodes: [a, 0], L: 30 mH}
  L2: {type: inductor, nodes: [0, a], L: 60 mH}
  C1: {type: capacitor, nodes: [a, 0], C: 2 uF}
probes: [v(a)]
""")
    (md,) = modes(net)
    assert md.kind == "undamped"
    assert md.natural_frequency == pytest.approx(1 / math.sqrt(0.02 * 2e-6), rel=1e-12)


# ------------------------------------------------------------------ item 19: ac sweeps

def test_ac_single_frequency(tmp_path):
    """start == stop is one frequency (SPICE allows it): one CSV row, |T| of base excitation."""
    net = sdof("{start: 30 rad/s, stop: 30 rad/s, outputs: [v(mass)]}")
    d, text = run(net, "ac", tmp_path)
    assert d["points"] == 1
    with open(d["csv"]) as fh:
        rows = list(csv.reader(fh))[1:]
    assert len(rows) == 1
    w, k, b = 30.0, 400.0, 4.0
    T = math.sqrt((k ** 2 + (b * w) ** 2) / ((k - w ** 2) ** 2 + (b * w) ** 2))
    assert float(rows[0][0]) == pytest.approx(w / (2 * math.pi), rel=1e-14)
    assert float(rows[0][1]) == pytest.approx(T, rel=1e-12)


def test_ac_points_per_decade_or_total_said_in_the_output(tmp_path):
    """`points: 20` is per decade (61 points over 3 decades), `points: 200 total` is 200."""
    d, text = run(sdof("{start: 0.1 Hz, stop: 100 Hz, points: 20}"), "ac", tmp_path)
    assert d["points"] == 61 and "0.1 .. 100 Hz, 61 points (20 per decade)" in text
    assert d["points_per_decade"] == 20
    d, text = run(sdof("{start: 0.1 Hz, stop: 100 Hz, points: 200 total}"), "ac", tmp_path)
    assert d["points"] == 200 and "200 points (total)" in text
    assert d["points_per_decade"] is None
    d, text = run(sdof("{start: 0.1 Hz, stop: 100 Hz, points: 10 per decade}"), "ac", tmp_path)
    assert d["points"] == 31


@pytest.mark.parametrize("ac, message", [
    ("{start: 1 Hz, stop: 10 Hz, points: 0}", "frequencies per decade"),
    ("{start: 1 Hz, stop: 10 Hz, points: 2.5}", "200 total"),
    ("{start: 1 Hz, stop: 10 Hz, input_as: wavefrom}", "input_as: expected drive or waveform"),
    ("{start: 10 Hz, stop: 1 Hz}", "at or above start"),
])
def test_ac_input_errors_say_what_is_expected(tmp_path, ac, message):
    net = sdof(ac, file="bad.yaml")
    with pytest.raises(InputError) as err:
        run(net, "ac", tmp_path)
    assert message in err.value.message
    assert err.value.pos.file == "bad.yaml" and err.value.pos.line == 13


def test_ac_peak_is_refined_like_tf(tmp_path):
    """Series RLC, 50 points per decade: max |v(out)/V| = 1/(2ζ√(1 − ζ²)) at ω0√(1 − 2ζ²)/2π
    (closed form), not the largest grid point; the same as tf's resonance."""
    from netsim.analysis.responses import resonances

    net = netsim.loads(RLC)
    d, text = run(net, "ac", tmp_path)
    R, L, C = 20.0, 10e-3, 1e-6
    w0, zeta = 1 / math.sqrt(L * C), R / 2 * math.sqrt(C / L)
    e = d["outputs"]["v(out)"]
    assert e["max_gain"] == pytest.approx(1 / (2 * zeta * math.sqrt(1 - zeta ** 2)), rel=1e-10)
    assert e["max_at_hz"] == pytest.approx(w0 * math.sqrt(1 - 2 * zeta ** 2) / (2 * math.pi), rel=1e-6)
    # i(L1)/V = (s/L)/(s² + 2ζω0 s + ω0²) peaks at ω0 with 1/R
    assert d["outputs"]["i(L1)"]["max_gain"] == pytest.approx(1 / R, rel=1e-10)
    assert d["outputs"]["i(L1)"]["max_at_hz"] == pytest.approx(w0 / (2 * math.pi), rel=1e-6)
    ((f, g),) = resonances(transfer_function(net, output="v(out)"))
    # a flat maximum is located to ~√eps in f, its value to rounding
    assert (f, g) == (pytest.approx(e["max_at_hz"], rel=1e-6), pytest.approx(e["max_gain"], rel=1e-12))


def test_ac_peak_of_an_undamped_mode_is_infinite(tmp_path):
    """The undamped chain's response has no finite peak: ∞ in the text, null in the JSON."""
    net = netsim.loads(FIXED2.replace("  modes:", "  ac: {start: 0.1 Hz, stop: 10 Hz, outputs: [v(x1)]}"))
    d, text = run(net, "ac", tmp_path)
    e = d["outputs"]["v(x1)"]
    assert e["max_gain"] is None and e["max_at_hz"] == pytest.approx(10 / (2 * math.pi), rel=1e-12)
    assert "max |G| = ∞" in text
    json.dumps(d, allow_nan=False)


def test_ac_input_as_waveform(tmp_path):
    """`input_as: waveform` (tf's --input-as): x(mass) per metre of Yb is the transmissibility
    |T| = √((k² + (bω)²)/((k − mω²)² + (bω)²)), unit 1; the drive (default) gives |T|/ω in s."""
    d, _ = run(sdof("{start: 1 Hz, stop: 10 Hz, points: 5, outputs: [x(mass)], input_as: waveform}"),
               "ac", tmp_path)
    with open(d["csv"]) as fh:
        rows = list(csv.reader(fh))
    assert rows[0][1] == "|x(mass)| [1]" and d["input_as"] == "waveform"
    data = np.array(rows[1:], float)
    w = 2 * np.pi * data[:, 0]
    T = np.sqrt((400 ** 2 + (4 * w) ** 2) / ((400 - w ** 2) ** 2 + (4 * w) ** 2))
    np.testing.assert_allclose(data[:, 1], T, rtol=1e-12)
    d, _ = run(sdof("{start: 1 Hz, stop: 10 Hz, points: 5, outputs: [x(mass)]}"), "ac", tmp_path)
    with open(d["csv"]) as fh:
        rows = list(csv.reader(fh))
    assert rows[0][1] == "|x(mass)| [m/(m/s)]" and d["input_as"] == "drive"
    np.testing.assert_allclose(np.array(rows[1:], float)[:, 1], T / w, rtol=1e-12)


# ------------------------------------------------------------------ item 12: plot names

def test_plot_default_names_agree_with_run(tmp_path, capsys):
    """`netsim tf --plot` writes NAME_tf.png (never the transient's NAME.png), as `run` does."""
    path = tmp_path / "rlc.yaml"
    path.write_text(RLC.replace("  ac:", "  transfer_function: {output: v(out)}\n  ac:"))
    assert tf_cli([str(path), "--plot", "--out", str(tmp_path)]) == 0
    assert "rlc_tf.png" in capsys.readouterr().out
    assert (tmp_path / "rlc_tf.png").is_file() and not (tmp_path / "rlc.png").exists()
    net = netsim.load(str(path))
    _, text = run(net, "transfer_function", tmp_path / "run", "")
    assert text.endswith(str(tmp_path / "run" / "rlc_tf.png"))
    d, _ = run(net, "ac", tmp_path / "run", "")
    assert d["png"] == str(tmp_path / "run" / "rlc_ac.png")


# ------------------------------------------------------------------ item 20: plot layout

def _texts_inside(fig):
    """Everything drawn (titles, labels, tick labels, legends) lies inside the canvas."""
    fig.canvas.draw()
    tight = fig.get_tightbbox(fig.canvas.get_renderer())
    box = fig.bbox_inches
    assert tight.x0 >= box.x0 - 1e-3 and tight.y0 >= box.y0 - 1e-3, tight
    assert tight.x1 <= box.x1 + 1e-3 and tight.y1 <= box.y1 + 1e-3, tight


def test_bode_axes_units_and_layout(tmp_path, monkeypatch):
    """The ac figure of `netsim run --plot`: one magnitude axis per unit (1 and A/V here),
    phase below, frequency ticks with SI prefixes (1 kHz), a long title wrapped inside it."""
    import matplotlib.pyplot as plt
    from matplotlib.ticker import EngFormatter

    import netsim.report.plotting

    figs = []
    monkeypatch.setattr(netsim.report.plotting, "save", lambda fig, path, *a, **k: figs.append(fig) or str(path))
    run(netsim.loads(RLC), "ac", tmp_path, "")
    (fig,) = figs
    axes = fig.get_axes()
    assert len(axes) == 3
    labels = [ax.get_ylabel() for ax in axes]
    assert "[dB re 1]" in labels[0] and "A/V" in labels[1] and "phase" in labels[2]
    assert [line.get_label() for line in axes[0].get_lines()] == ["v(out)"]
    assert [line.get_label() for line in axes[1].get_lines()] == ["i(L1)"]
    assert isinstance(axes[-1].xaxis.get_major_formatter(), EngFormatter)
    fig.canvas.draw()
    ticks = [t.get_text() for t in axes[-1].get_xticklabels() if t.get_text()]
    assert "1 kHz" in ticks
    _texts_inside(fig)
    plt.close(fig)


def test_ac_stop_alone_below_the_default_band(tmp_path):
    """Only `stop`, below the default band (0.1 .. 100 Hz here): two decades down to it,
    50 per decade, not an error and not a single point."""
    d, _ = run(sdof("{stop: 0.01 Hz, outputs: [v(mass)]}"), "ac", tmp_path)
    assert d["f_start"] == pytest.approx(1e-4, rel=1e-12) and d["f_stop"] == pytest.approx(0.01)
    assert d["points"] == 101


def test_transfer_function_input_as_in_the_netlist(tmp_path, capsys):
    """`transfer_function: {input_as: waveform}` is tf's --input-as in the netlist: x(mass)/Yb =
    (bs + k)/(ms² + bs + k) (closed form), for `run` and `tf`; --input-as drive overrides it."""
    text = SDOF.replace("  ac: AC", "  transfer_function: {output: x(mass), input_as: waveform}")
    net = netsim.loads(text)
    d, _ = run(net, "transfer_function", tmp_path)
    assert d["num"] == pytest.approx([4.0, 400.0], rel=1e-12)
    assert d["den"] == pytest.approx([1.0, 4.0, 400.0], rel=1e-12)
    path = tmp_path / "sdof.yaml"
    path.write_text(text)
    assert tf_cli([str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["num"] == pytest.approx([4.0, 400.0], rel=1e-12)
    assert tf_cli([str(path), "--json", "--input-as", "drive"]) == 0
    assert json.loads(capsys.readouterr().out)["den"] == pytest.approx([1.0, 4.0, 400.0, 0.0], rel=1e-12)


def test_stage_words_come_from_the_library():
    """A stage's roles named by the network's own domain: an RLC stage is a capacitor on an
    inductor ∥ resistor, not a mass on a spring ∥ damper (the kinds A, T, D in the library)."""
    from netsim.analysis.drive import stage_labels
    from netsim.analysis.modes import stages

    assert stage_labels("translational") == {"mass": "mass", "spring": "spring", "damper": "damper"}
    assert stage_labels("electrical") == {"mass": "capacitor", "spring": "inductor", "damper": "resistor"}
    net = netsim.loads("""netsim: 1
name: tank
domain: electrical
elements:
  I1: {type: current_source, nodes: [ground, out], waveform: 1 A}
  C1: {type: capacitor, nodes: [out, ground], C: 1 uF}
  L1: {type: inductor, nodes: [out, ground], L: 10 mH}
  R1: {type: resistor, nodes: [out, ground], R: 500 ohm}
""")
    (st,) = stages(net)
    assert (st["mass"], st["spring"], st["damper"]) == ("C1", "L1", "R1")
    assert net.elements[st["mass"]].etype.name == stage_labels(net.elements["C1"].domain)["mass"]
