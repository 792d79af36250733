"""Frequency domain (issue 4): exact transfer functions, poles, modes, AC sweeps, symbolic G(s).

References are closed forms (RC, RLC, single-DOF transmissibility) and the paper's eq. (22),
typed in from the paper with the values of its Table II. Coefficient comparisons use 1e-8
relative (the issue's tolerance); the numerics reach ~1e-14.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

import netsim
from netsim.errors import InputError, NetsimError
from netsim.analysis.modes import modes, stages
from netsim.analysis.responses import frequency_response, resonances
from netsim.analysis.transfer import TransferFunction, transfer_function

ROOT = Path(__file__).resolve().parents[2]
RAIL = str(ROOT / "netlists" / "rail2dof_mech.yaml")
RAIL_ELEC = str(ROOT / "netlists" / "rail2dof_elec.yaml")
COEF_TOL = 1e-8

# Table II of the paper
m1, m2, b1, b2, k1, k2 = 0.794, 0.748, 57.53, 57.53, 400.0, 400.0


def eq22():
    """X1(s)/Y(s), eq. (22): num and den as printed, with A, B, C as defined below it."""
    A = m2 * b1 + m1 * b1 + m1 * b2
    B = m2 * k1 + b1 * b2 + m1 * k1 + m1 * k2
    C = b2 * k1 + b1 * k2
    num = np.array([b1 * b2, b2 * k1 + b1 * k2, k1 * k2])
    den = np.array([m1 * m2, A, B, C, k1 * k2])
    return num / den[0], den / den[0]


def assert_coeffs(got, ref, tol=COEF_TOL):
    got, ref = np.asarray(got, float), np.asarray(ref, float)
    assert got.shape == ref.shape, (got, ref)
    rel = np.abs(got - ref) / np.abs(ref)
    assert rel.max() < tol, rel


def tf_cli(argv):
    """Run `netsim tf ...` through cli_freq.register with our own parser; (status, parsed args)."""
    from netsim.cli.freq import register

    p = argparse.ArgumentParser(prog="netsim")
    register(p.add_subparsers())
    args = p.parse_args(["tf", *argv])
    return args.func(args)


RC = """
netsim: 1
name: rc
domain: electrical
parameters: {R: 1 kohm, C: 1 uF}
elements:
  V1: {type: voltage_source, nodes: [in, 0], waveform: 1}
  R1: {type: resistor, nodes: [in, out], R: R}
  C1: {type: capacitor, nodes: [out, 0], C: C}
probes: [v(out), i(R1)]
"""

RLC = """
netsim: 1
name: rlc
domain: electrical
parameters: {R: 20 ohm, L: 10 mH, C: 1 uF}
elements:
  V1: {type: voltage_source, nodes: [in, 0], waveform: 1}
  R1: {type: resistor, nodes: [in, a], R: R}
  L1: {type: inductor, nodes: [a, out], L: L}
  C1: {type: capacitor, nodes: [out, 0], C: C}
probes: [v(out), i(L1)]
"""

SDOF = """
netsim: 1
name: sdof
domain: translational
parameters: {m0: 1 kg, k0: 400 N/m, b0: 4 N*s/m}   # not 'm': in "400 N/m" it would be the parameter
elements:
  M: {type: mass, nodes: [mass], m: m0}
  K: {type: spring, nodes: [base, mass], k: k0}
  B: {type: damper, nodes: [base, mass], b: b0}
  Yb: {type: displacement_source, nodes: [base, ground],
       waveform: {shape: sine, amplitude: 10 mm, frequency: 30 rad/s}}
analyses:
  ac: {start: 0.1 Hz, stop: 100 Hz, points: 20, outputs: [v(mass), x(mass), f(K)]}
  transfer_function: {output: v(mass)}
  modes:
probes: [v(mass), x(mass)]
"""

FREE = """
netsim: 1
name: free
domain: translational
parameters: {m: 2 kg}
elements:
  M: {type: mass, nodes: [body], m: m}
  F: {type: force_source, nodes: [ground, body], waveform: 1}
probes: [v(body), x(body), f(M)]
"""

IMPROPER = """
netsim: 1
name: improper
domain: translational
parameters: {m: 2 kg}
elements:
  M: {type: mass, nodes: [body], m: m}
  V: {type: velocity_source, nodes: [body, ground], waveform: 1}
probes: [f(M), f(V)]
"""


# ------------------------------------------------------------------ closed forms

def test_rc_lowpass():
    """v(out)/V = 1/(RCs + 1); i(R1)/V = Cs/(RCs + 1); pole −1/RC."""
    net = netsim.loads(RC)
    R, C = 1e3, 1e-6
    tf = transfer_function(net, output="v(out)")
    assert_coeffs(tf.num, [1 / (R * C)])
    assert_coeffs(tf.den, [1, 1 / (R * C)])
    assert tf.poles == pytest.approx([-1 / (R * C)])
    assert tf.dc_gain == pytest.approx(1.0, rel=1e-12)
    ti = transfer_function(net, output="i(R1)")
    assert_coeffs(ti.num[:1], [1 / R])
    assert ti.num[1] == 0.0 and list(ti.zeros) == [0]
    assert ti.unit == "A/V" and ti.dc_gain == 0.0


def test_rlc_series_and_resonance():
    """v(out)/V = ω0²/(s² + 2ζω0 s + ω0²), ω0 = 1/√(LC), ζ = (R/2)√(C/L) = 0.1; the peak is at
    ω0√(1 − 2ζ²) with gain 1/(2ζ√(1 − ζ²)); i(L1)/V = (1/L)s/(...)."""
    net = netsim.loads(RLC)
    R, L, C = 20.0, 10e-3, 1e-6
    w0, zeta = 1 / math.sqrt(L * C), R / 2 * math.sqrt(C / L)
    tf = transfer_function(net, output="v(out)")
    assert_coeffs(tf.num, [w0 ** 2])
    assert_coeffs(tf.den, [1, 2 * zeta * w0, w0 ** 2])
    (mode,) = modes(net)
    assert mode.kind == "oscillating"
    assert mode.damping_ratio == pytest.approx(zeta, rel=1e-10)
    assert mode.natural_frequency == pytest.approx(w0, rel=1e-10)
    assert mode.time_constant == pytest.approx(1 / (zeta * w0), rel=1e-10)
    ((f, g),) = resonances(tf)
    assert f == pytest.approx(w0 * math.sqrt(1 - 2 * zeta ** 2) / (2 * math.pi), rel=1e-6)
    assert g == pytest.approx(1 / (2 * zeta * math.sqrt(1 - zeta ** 2)), rel=1e-9)
    ti = transfer_function(net, output="i(L1)")
    assert_coeffs(ti.num[:1], [1 / L])
    assert ti.num[-1] == 0.0


def test_sdof_transmissibility():
    """Base excitation: v(mass)/v(base) = (bs + k)/(ms² + bs + k), |T(ω)| =
    √((k² + (bω)²)/((k − mω²)² + (bω)²)) (about 0.83 at ω = 30 rad/s)."""
    net = netsim.loads(SDOF)
    m, k, b = 1.0, 400.0, 4.0
    tf = transfer_function(net, output="v(mass)")
    assert_coeffs(tf.num, [b / m, k / m])
    assert_coeffs(tf.den, [1, b / m, k / m])
    w = np.array([5.0, 20.0, 30.0, 100.0])
    T = np.sqrt((k ** 2 + (b * w) ** 2) / ((k - m * w ** 2) ** 2 + (b * w) ** 2))
    np.testing.assert_allclose(np.abs(tf(1j * w)), T, rtol=1e-12)
    # the same from the displacements, with the waveform (displacement) as the input
    tx = transfer_function(net, output="x(mass)", input_as="waveform")
    assert_coeffs(tx.num, tf.num)
    assert_coeffs(tx.den, tf.den)
    assert tx.input_label == "Yb" and tx.input_unit == "m"
    # and the direct sweep agrees with the rational function
    H, probes, _src = frequency_response(net, w / (2 * np.pi), outputs=["v(mass)"])
    np.testing.assert_allclose(np.abs(H[0]), T, rtol=1e-12)


# ------------------------------------------------------------------ the paper's rail model

def test_rail_matches_eq22():
    """`tf --output v(body)`: v(body)/v(rail) = X1(s)/Y(s) of eq. (22), monic, 1e-8 per coefficient;
    the poles are −190.94, −15.541, −12.582, −7.2156 1/s; |G(j2π·1.233 Hz)| = 1.1633."""
    net = netsim.load(RAIL)
    num, den = eq22()
    tf = transfer_function(net, output="v(body)")
    assert_coeffs(tf.num, num)
    assert_coeffs(tf.den, den)
    assert tf.den[0] == 1.0
    assert tf.poles.imag.tolist() == [0.0] * 4
    np.testing.assert_allclose(tf.poles.real, [-190.94, -15.541, -12.582, -7.2156], rtol=5e-5)
    np.testing.assert_allclose(tf.poles, np.sort(np.roots(den)), rtol=1e-12)
    assert abs(tf.freqresp(1.233)) == pytest.approx(1.1633, abs=5e-5)
    assert abs(tf.freqresp(74 / 60)) == pytest.approx(1.1633, abs=5e-5)
    assert tf.dc_gain == pytest.approx(1.0, rel=1e-12)


def test_rail_input_conventions():
    """Drive (default): x(body) over the rail velocity is eq. (22)/s (an extra pole at 0);
    waveform: x(body)/Y is eq. (22) itself and v(body)/Y = s·eq. (22)."""
    net = netsim.load(RAIL)
    num, den = eq22()
    tx = transfer_function(net, output="x(body)")
    assert_coeffs(tx.num, num)
    assert_coeffs(tx.den[:-1], den) and tx.den[-1] == 0.0
    assert tx.poles_at_zero == 1 and tx.dc_gain == math.inf
    tw = transfer_function(net, output="x(body)", input_as="waveform")
    assert_coeffs(tw.num, num)
    assert_coeffs(tw.den, den)
    assert tw.cancelled == [0] and tw.input_unit == "m"     # the integrator x = v/s against s·Y
    tv = transfer_function(net, output="v(body)", input_as="waveform")
    assert_coeffs(tv.num[:-1], num) and tv.num[-1] == 0.0
    assert_coeffs(tv.den, den)


def test_rail_electrical_analog_has_the_same_tf():
    """The mobility analog (voltage source = rail velocity) gives the same G(s) probe by probe."""
    mech = transfer_function(netsim.load(RAIL), output="v(body)")
    elec = transfer_function(netsim.load(RAIL_ELEC), output="v(n_body)")
    assert_coeffs(elec.num, mech.num, 1e-12)
    assert_coeffs(elec.den, mech.den, 1e-12)


def test_rail_modes_overdamped():
    """All four poles real: every mode overdamped; each stage has ζ = b/(2√(km)) ≈ 1.6."""
    net = netsim.load(RAIL)
    ms = modes(net)
    assert [m.kind for m in ms] == ["overdamped"] * 4
    np.testing.assert_allclose(sorted(m.time_constant for m in ms),
                               sorted(1 / np.array([190.94, 15.541, 12.582, 7.2156])), rtol=5e-5)
    st = {s["mass"]: s["damping_ratio"] for s in stages(net)}
    assert st["M1"] == pytest.approx(b1 / (2 * math.sqrt(k1 * m1)))
    assert st["M2"] == pytest.approx(b2 / (2 * math.sqrt(k2 * m2)))
    assert 1.6 < st["M1"] < 1.7 and 1.6 < st["M2"] < 1.7


def test_cli_json_is_the_spec_object(capsys):
    """`tf --json` prints exactly {num, den, poles, zeros}, den monic, eq. (22)."""
    assert tf_cli([RAIL, "--output", "v(body)", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert set(d) == {"num", "den", "poles", "zeros"}
    num, den = eq22()
    assert_coeffs(d["num"], num)
    assert_coeffs(d["den"], den)
    assert d["den"][0] == 1.0
    np.testing.assert_allclose([p[0] for p in d["poles"]], [-190.94, -15.541, -12.582, -7.2156],
                               rtol=5e-5)
    assert all(len(z) == 2 for z in d["zeros"])


def test_cli_text_plot_and_symbolic(tmp_path, capsys):
    """Text report: poles, overdamped, transmissibility 1.1633 at the crank's 1.2333 Hz; --plot
    writes a PNG; --symbolic names m1, k1, b1 ... and matches the numeric G(s)."""
    png = tmp_path / "bode.png"
    assert tf_cli([RAIL, "--output", "v(body)", "--symbolic", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for text in ("-190.94", "-15.541", "-12.582", "-7.2156", "overdamped", "1.2333 Hz", "1.1633",
                 "ζ = b/(2√(k·m)) = 1.61", "2nd harmonic"):
        assert text in out, text
    for name in ("m1", "m2", "k1", "k2", "b1", "b2"):
        assert name in out.split("symbolic")[1]
    assert "matches the numeric G(s)" in out
    # default PNG path: DIR/NAME_tf.png (NAME.png is the transient's)
    assert tf_cli([RAIL, "--output", "v(body)", "--plot", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "rail2dof_mech_tf.png").is_file()


def test_symbolic_is_eq22():
    """The symbolic G(s) is eq. (22) itself, in the netlist's names."""
    import sympy as sp

    from netsim.analysis.symbolic import symbolic_transfer_function

    net = netsim.load(RAIL)
    st = symbolic_transfer_function(net, output="v(body)")
    M1, M2, B1, B2, K1, K2 = sp.symbols("m1 m2 b1 b2 k1 k2", positive=True)
    s = st.s
    A = M2 * B1 + M1 * B1 + M1 * B2
    B = M2 * K1 + B1 * B2 + M1 * K1 + M1 * K2
    C = B2 * K1 + B1 * K2
    ref = (B1 * B2 * s ** 2 + (B2 * K1 + B1 * K2) * s + K1 * K2) / (
        M1 * M2 * s ** 4 + A * s ** 3 + B * s ** 2 + C * s + K1 * K2)
    assert sp.simplify(st.num / st.den - ref) == 0
    assert sp.expand(st.den - sp.denom(ref)) == 0       # the same normalisation as the paper
    assert st.check(transfer_function(net, output="v(body)")) < 1e-12


def test_symbolic_numbers_expressions_and_parts():
    """Numbers stay exact numbers; `k: 2*k0` becomes 2·k0; the result matches numerically."""
    from netsim.analysis.symbolic import poly_str, symbolic_transfer_function

    text = """
netsim: 1
name: sym
domain: translational
parameters: {ms: 1.5 kg, k0: 300 N/m}
elements:
  M: {type: mass, nodes: [a], m: ms}
  K: {type: spring, nodes: [a, 0], k: 2*k0}
  B: {type: damper, nodes: [a, 0], b: 7.5 N*s/m}
  F: {type: force_source, nodes: [0, a], waveform: 1}
probes: [x(a)]
"""
    net = netsim.loads(text)
    st = symbolic_transfer_function(net)
    assert poly_str(st.den, st.s) == "2*ms*s**2 + 15*s + 4*k0" and str(st.num) == "2"
    assert st.check(transfer_function(net)) < 1e-12


# ------------------------------------------------------------------ special cases

def test_free_mass_pole_at_zero(capsys):
    """A force on a free mass: v/F = 1/(ms) (pole at 0, infinite DC gain), x/F = 1/(ms²);
    f(M)/F = 1 after the exact cancellation of s/s. Explained, not crashed."""
    net = netsim.loads(FREE)
    tv = transfer_function(net, output="v(body)")
    assert_coeffs(tv.num, [0.5])
    assert tv.den.tolist() == [1.0, 0.0] and tv.poles_at_zero == 1
    assert tv.dc_gain == math.inf
    tx = transfer_function(net, output="x(body)")
    assert tx.den.tolist() == [1.0, 0.0, 0.0] and tx.poles_at_zero == 2
    tf = transfer_function(net, output="f(M)")
    assert tf.num.tolist() == pytest.approx([1.0]) and tf.den.tolist() == [1.0]
    assert len(tf.cancelled) == 1
    (mode,) = modes(net)
    assert mode.kind == "rigid" and mode.time_constant is None
    from netsim.report.freq_text import tf_report

    text = tf_report(net, tv)
    assert "pole(s) at s = 0" in text and "DC gain is infinite" in text
    assert tv.to_scipy().den.tolist() == [1.0, 0.0]


def test_improper_force_of_a_driven_mass():
    """A velocity source moving a mass: f(M)/V = m·s, improper; explained; scipy's TF is fine,
    its state space is refused with a SimulationError."""
    from netsim.report.freq_text import tf_report
    from netsim.errors import SimulationError

    net = netsim.loads(IMPROPER)
    tf = transfer_function(net, output="f(M)")
    assert tf.num.tolist() == pytest.approx([2.0, 0.0]) and tf.den.tolist() == [1.0]
    assert not tf.is_proper and tf.relative_degree == -1
    assert "improper" in tf_report(net, tf)
    tv = transfer_function(net, output="f(V)")
    assert tv.num.tolist() == pytest.approx([-2.0, 0.0])           # SPICE's sign: f(V) = −f(M)
    assert abs(tf.freqresp(1.0)) == pytest.approx(2 * 2 * math.pi)
    assert tf.to_scipy().num.tolist() == pytest.approx([2.0, 0.0])
    with pytest.raises(SimulationError):
        tf.to_scipy(statespace=True)


def test_uncontrollable_mode_cancels():
    """An RC loop that the source does not reach: its pole and the equal zero cancel, reported."""
    text = RC.replace("probes: [v(out), i(R1)]", """  R2: {type: resistor, nodes: [x, 0], R: 2 kohm}
  C2: {type: capacitor, nodes: [x, 0], C: 1 uF}
probes: [v(out)]""")
    net = netsim.loads(text)
    tf = transfer_function(net, output="v(out)")
    assert_coeffs(tf.den, [1, 1000.0])
    assert_coeffs(tf.num, [1000.0])
    assert tf.cancelled == [pytest.approx(-500.0)]
    zero = transfer_function(net, output="v(x)")
    assert zero.is_zero and zero.to_dict() == {"num": [0.0], "den": [1.0], "poles": [], "zeros": []}


def test_conversions():
    tf = TransferFunction([2.0, 4.0], [2.0, 6.0, 8.0])
    assert tf.den.tolist() == [1.0, 3.0, 4.0] and tf.num.tolist() == [1.0, 2.0]
    assert tf.dc_gain == 0.5
    ss = tf.to_scipy(statespace=True)
    h = ss.C @ np.linalg.solve(1j * np.eye(2) - ss.A, ss.B) + ss.D
    assert complex(h[0, 0]) == pytest.approx(complex(tf(1j)))
    assert tf.to_scipy().freqresp([1.0])[1][0] == pytest.approx(complex(tf(1j)))
    control = pytest.importorskip("control")
    ct = tf.to_control()
    assert isinstance(ct, control.TransferFunction)
    assert complex(ct(1j)) == pytest.approx(complex(tf(1j)))
    assert isinstance(tf.to_control(statespace=True), control.StateSpace)


# ------------------------------------------------------------------ analyses for `netsim run`

def test_run_ac_writes_csv_and_png(tmp_path):
    from netsim.cli.freq import run_analysis

    net = netsim.loads(SDOF)
    d, text = run_analysis(net, "ac", net.analyses["ac"], str(tmp_path), "", False)
    path = tmp_path / "sdof_ac.csv"
    assert d["csv"] == str(path) and d["points"] == 61
    with path.open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:4] == ["f [Hz]", "|v(mass)| [1]", "v(mass) [dB]", "v(mass) phase [deg]"]
    assert rows[0][4] == "|x(mass)| [m/(m/s)]" and rows[0][7] == "|f(K)| [N/(m/s)]"
    data = np.array(rows[1:], float)
    assert data[0, 0] == pytest.approx(0.1) and data[-1, 0] == pytest.approx(100.0)
    tf = transfer_function(net, output="v(mass)")
    np.testing.assert_allclose(data[:, 1], np.abs(tf.freqresp(data[:, 0])), rtol=1e-10)
    np.testing.assert_allclose(data[:, 2], 20 * np.log10(data[:, 1]), rtol=1e-12)
    assert (tmp_path / "sdof_ac.png").read_bytes()[:4] == b"\x89PNG"
    assert d["png"] == str(tmp_path / "sdof_ac.png")
    assert "v(mass)" in text and "wrote" in text
    exc = d["outputs"]["v(mass)"]["excitation"][0]
    assert exc["hz"] == pytest.approx(30 / (2 * math.pi))
    w = 30.0
    assert exc["gain"] == pytest.approx(math.sqrt((400 ** 2 + (4 * w) ** 2)
                                                  / ((400 - w ** 2) ** 2 + (4 * w) ** 2)))


def test_run_transfer_function_and_modes(tmp_path):
    from netsim.cli.freq import run_analysis

    net = netsim.loads(SDOF)
    d, text = run_analysis(net, "transfer_function", net.analyses["transfer_function"],
                           str(tmp_path), None, True)
    assert set(d) == {"num", "den", "poles", "zeros"} and d["den"] == pytest.approx([1, 4, 400])
    d, text = run_analysis(net, "modes", net.analyses["modes"], str(tmp_path), None, False)
    (mode,) = d["modes"]
    assert mode["damping_ratio"] == pytest.approx(0.1) and mode["kind"] == "oscillating"
    assert mode["natural_frequency_rad_s"] == pytest.approx(20.0)
    assert not d["overdamped"] and "oscillating" in text
    d, text = run_analysis(netsim.load(RAIL), "modes", _other("modes", {}), str(tmp_path), None, False)
    assert d["overdamped"] and "overdamped" in text and "1.61" in text


def _other(kind, spec, text=None):
    from netsim.model.analyses import Other
    from netsim.errors import Pos

    return Other(kind, spec, Pos("inline.yaml", 1, 1))


INPUT_ERRORS = [
    ("ac: {start: 1 Hz, stop: 10 Hz, pointz: 5}", "unknown field 'pointz'"),
    ("ac: {start: 1 Hz, stop: 10 Hz, points: -3}", "ac points"),
    ("ac: {start: 10 Hz, stop: 1 Hz}", "must be at or above start"),
    ("ac: {start: 1 m, stop: 10 Hz}", "expected a frequency"),
    ("ac: {start: 1 Hz, stop: 10 Hz, outputs: [v(mas)]}", "no node 'mas'"),
    ("ac: {input: K, start: 1 Hz, stop: 10 Hz}", "is not a source"),
    ("modes: {foo: 1}", "unknown field 'foo'"),
    ("transfer_function: {output: v(mass), inptu: Yb}", "unknown field 'inptu'"),
]


@pytest.mark.parametrize("analyses, message", INPUT_ERRORS)
def test_run_analysis_input_errors(tmp_path, analyses, message):
    from netsim.cli.freq import run_analysis

    text = SDOF.split("analyses:")[0] + f"analyses:\n  {analyses}\n"
    net = netsim.loads(text, file="bad.yaml")
    (kind, an), = net.analyses.items()
    with pytest.raises(InputError) as err:
        run_analysis(net, kind, an, str(tmp_path), None, False)
    assert message in err.value.message
    assert err.value.pos is not None and err.value.pos.file == "bad.yaml"


@pytest.mark.parametrize("analyses, message", INPUT_ERRORS + [
    ("transfer_function: {output: v(mas)}", "no node 'mas'"),
    ("ac: {input_as: velocity}", "input_as: expected drive or waveform"),
])
def test_the_spec_check_says_what_running_says(tmp_path, analyses, message):
    """model.freq_spec.check_spec (what `netsim check` runs, nothing computed) raises the
    error running the analysis raises, at the same place."""
    from netsim.analysis.drive import pick_source
    from netsim.cli.freq import run_analysis
    from netsim.model.freq_spec import check_spec

    net = netsim.loads(SDOF.split("analyses:")[0] + f"analyses:\n  {analyses}\n", file="bad.yaml")
    (kind, an), = net.analyses.items()
    with pytest.raises(InputError) as ran:
        run_analysis(net, kind, an, str(tmp_path), None, False)
    with pytest.raises(InputError) as checked:
        check_spec(net, kind, an.spec or {}, an.pos, pick_source)
    assert message in checked.value.message and checked.value.message == ran.value.message
    assert checked.value.pos == ran.value.pos

def test_tf_input_errors(tmp_path):
    two = RC.replace("probes:", "  I2: {type: current_source, nodes: [0, out], waveform: 1}\nprobes:")
    p = tmp_path / "two.yaml"
    p.write_text(two)
    with pytest.raises(InputError, match="2 sources"):
        tf_cli([str(p), "--output", "v(out)"])
    with pytest.raises(InputError, match="is not a source"):
        tf_cli([str(p), "--input", "R1"])
    with pytest.raises(InputError, match="no node 'outt'"):
        tf_cli([str(p), "--input", "V1", "--output", "v(outt)"])
    net = netsim.loads(two)
    t2 = transfer_function(net, "I2", "v(out)")       # a current into the RC node: Z = R ∥ 1/(sC)
    assert_coeffs(t2.num, [1e6]) and assert_coeffs(t2.den, [1, 1000.0])
    with pytest.raises(NetsimError):
        tf_cli([str(p), "--input", "V1", "--set", "nope=3"])


def test_example_netlist_runs_every_frequency_analysis(tmp_path):
    """netlists/examples/rail2dof_tf.yaml: the analyses `netsim run` hands to run_analysis."""
    from netsim.cli.freq import run_analysis

    net = netsim.load(str(ROOT / "netlists" / "examples" / "rail2dof_tf.yaml"))
    assert set(net.analyses) == {"transfer_function", "modes", "ac"}
    out = {k: run_analysis(net, k, an, str(tmp_path), "", True) for k, an in net.analyses.items()}
    num, den = eq22()
    assert_coeffs(out["transfer_function"][0]["num"], num)
    assert_coeffs(out["transfer_function"][0]["den"], den)
    assert out["modes"][0]["overdamped"]
    ac = out["ac"][0]
    assert ac["outputs"]["v(body)"]["excitation"][0]["gain"] == pytest.approx(1.1633, abs=5e-5)
    assert (tmp_path / "rail2dof_tf_ac.csv").is_file() and (tmp_path / "rail2dof_tf_ac.png").is_file()
    assert (tmp_path / "rail2dof_tf_tf.png").is_file()


def test_springs_in_series_have_no_spurious_rigid_mode():
    """Two springs in series at a massless joint are one spring of k1·k2/(k1 + k2) (closed
    form): a single damped mode, ω² = k_eff/m, and no pole at 0 from the hidden constraint
    f(K1) = f(K2)."""
    net = netsim.loads("""
netsim: 1
name: series_springs
domain: translational
elements:
  M: {type: mass, nodes: [a], m: 1 kg}
  K1: {type: spring, nodes: [a, j], k: 100 N/m}
  K2: {type: spring, nodes: [j, ground], k: 300 N/m}
  B: {type: damper, nodes: [a, ground], b: 2 N*s/m}
  F: {type: force_source, nodes: [ground, a], waveform: 1}
probes: [v(a)]
""")
    ms = modes(net)
    assert len(ms) == 1
    k_eff, m, b = 75.0, 1.0, 2.0
    assert ms[0].kind == "oscillating"
    tf = transfer_function(net, output="v(a)")
    assert_coeffs(tf.den, [1, b / m, k_eff / m])
