"""State-space models of networks (issue 17, systems out): `netsim.to_statespace`, `to_control`.

References, each independent of the engine:
- the paper's eq. (22), X1(s)/Y(s), typed in from the paper with Table II's values (as in
  tests/analysis/test_transfer_and_ac.py), compared coefficient by coefficient to 1e-12;
- the 4-DOF rail model split by hand into bounce and pitch (a = b, equal halves): the bounce is
  eq. (22) (half of it from one rail), the pitch is eq. (22) with the body's mass m1 replaced by
  J/(2a²), the pitch inertia seen at one bogie's point, divided by 2a (rad per metre);
- an RC high-pass written by hand, G = sτ/(1 + sτ), its response to a sine from rest in closed
  form;
- `netsim run`'s CSV, against the state-space response by scipy's `lsim` / python-control's
  `forced_response` (first-order hold: error ∝ h², so two grids are combined by Richardson
  extrapolation, error ∝ h⁴), to 1e-9 of each probe's peak.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

import netsim
from netsim.analysis.realization import drop_modes, minimal_realization
from netsim.analysis.statespace import proper_form, state_space, without_modes
from netsim.errors import InputError, MissingDependency

ROOT = Path(__file__).resolve().parents[2]
RAIL = str(ROOT / "netlists" / "rail2dof_mech.yaml")
RAIL4 = str(ROOT / "netlists" / "examples" / "rail4dof_mech.yaml")
TOL = 1e-12

# Table II of the paper
m1, m2, b1, b2, k1, k2 = 0.794, 0.748, 57.53, 57.53, 400.0, 400.0


def eq22(mass1=m1):
    """X1(s)/Y(s), eq. (22): num and den as printed (A, B, C as defined below it), monic."""
    A = m2 * b1 + mass1 * b1 + mass1 * b2
    B = m2 * k1 + b1 * b2 + mass1 * k1 + mass1 * k2
    C = b2 * k1 + b1 * k2
    num = np.array([b1 * b2, b2 * k1 + b1 * k2, k1 * k2])
    den = np.array([mass1 * m2, A, B, C, k1 * k2])
    return num / den[0], den / den[0]


def ss_tf(model):
    """scipy's ss2tf of a SISO model: (num without its leading rounding zeros, den)."""
    num, den = signal.ss2tf(model.A, model.B, model.C, model.D)
    num = num[0]
    lead = np.abs(num) <= 1e-12 * np.abs(num).max()
    first = int(np.argmin(lead)) if not lead.all() else len(num)
    assert lead[:first].all()
    return num[first:], den


def close(got, ref, tol=TOL):
    """Polynomial coefficients (highest power first) equal to `tol` of the largest."""
    got, ref = np.asarray(got, float), np.asarray(ref, float)
    assert got.shape == ref.shape, (got, ref)
    err = np.abs(got - ref).max() / np.abs(ref).max()
    assert err < tol, err


def freq(model, s):
    """G(s) = C (sI − A)⁻¹ B + D of a SISO model at the complex points s (a direct solve)."""
    n = model.order
    return np.array([(model.C @ np.linalg.solve(si * np.eye(n) - model.A, model.B) + model.D)[0, 0]
                     for si in s])


def richardson(model, T, h, every):
    """The model's response by scipy's lsim at steps h and h/2 (inputs exact at the samples,
    x0 the transient's start), combined as (4·y_{h/2} − y_h)/3; sampled every `every` s."""
    ys = []
    for hh in (h, h / 2):
        t = np.linspace(0.0, T, int(round(T / hh)) + 1)
        _t, y, _x = signal.lsim(model.to_scipy(), model.input_signal(t).T, t, X0=model.x0)
        ys.append(np.atleast_2d(np.asarray(y).T)[:, ::int(round(every / hh))])
    return (4 * ys[1] - ys[0]) / 3


def netsim_run(path, tmp_path, name):
    """`netsim run` of a netlist: its CSV as {column name without unit: values}."""
    from netsim.cli.main import main

    assert main(["run", str(path), "--out", str(tmp_path)]) == 0
    csv = tmp_path / f"{name}.csv"
    head = csv.read_text().splitlines()[0].split(",")
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    return {h.rsplit(" [", 1)[0]: data[:, i] for i, h in enumerate(head)}


# ------------------------------------------------------------------ the rail model, eq. (22)

def test_rail_statespace_is_eq22():
    """to_statespace(v(body)): a scipy StateSpace of order 4 whose ss2tf is eq. (22) (1e-12 per
    coefficient, relative to the largest), poles the roots of its denominator; minimal keeps 4."""
    net = netsim.load(RAIL)
    sys_ = netsim.to_statespace(net, outputs="v(body)")
    assert isinstance(sys_, signal.StateSpace) and sys_.A.shape == (4, 4)
    m = state_space(net, outputs="v(body)")
    assert (m.inputs, m.input_labels, m.input_units) == (["Y"], ["v(rail)"], ["m/s"])
    assert (m.outputs, m.output_units) == (["v(body)"], ["m/s"])
    num, den = ss_tf(m)
    n22, d22 = eq22()
    close(num, n22)
    close(den, d22)
    close(np.sort(np.linalg.eigvals(sys_.A).real), np.sort(np.roots(d22).real))
    mm = state_space(net, outputs="v(body)", minimal=True)
    assert mm.order == 4 and mm.removed == 0


def test_public_transfer_function_is_eq22():
    """netsim.transfer_function (the API's G(s)): v(body) from the rail's drive is eq. (22)
    (1e-12 per coefficient); with input_as="waveform", x(body)/Y is eq. (22) too."""
    net = netsim.load(RAIL)
    n22, d22 = eq22()
    for output, input_as in (("v(body)", "drive"), ("x(body)", "waveform")):
        G = netsim.transfer_function(net, "Y", output, input_as=input_as)
        close(np.asarray(G.num) / G.den[0], n22)
        close(np.asarray(G.den) / G.den[0], d22)


def test_rail_waveform_input_cancels_the_integrator():
    """input_as="waveform": x(body)/Y is eq. (22) itself. The model has 5 states (the
    displacement's integrator); its minimal realisation drops it (the pole at 0 that
    `netsim tf` cancels) and is eq. (22) to 1e-12."""
    net = netsim.load(RAIL)
    m = state_space(net, outputs="x(body)", input_as="waveform")
    assert m.order == 5 and m.input_labels == ["Y"] and m.input_units == ["m"]
    mm = state_space(net, outputs="x(body)", input_as="waveform", minimal=True)
    assert mm.order == 4 and mm.removed == 1
    num, den = ss_tf(mm)
    n22, d22 = eq22()
    close(num, n22)
    close(den, d22)
    # with the drive as input, x(body) keeps its integrator: eq. (22)/s
    d = state_space(net, outputs="x(body)", minimal=True)
    assert d.order == 5
    num, den = ss_tf(d)
    close(num, n22)
    close(den, np.append(d22, 0.0))


def test_rail_forced_response_equals_netsim_run(tmp_path):
    """Every probe of the rail model over 0–6 s: lsim of to_statespace (from the netlist's
    consistent start x0) against `netsim run`'s CSV, 1e-9 of each probe's peak."""
    run = netsim_run(RAIL, tmp_path, "rail2dof_mech")
    m = state_space(netsim.load(RAIL))
    assert m.order == 7 and m.outputs[0] == "v(body)" and len(m.outputs) == 9
    y = richardson(m, 6.0, 5e-4, 1e-3)
    np.testing.assert_allclose(run["t"], np.linspace(0, 6, 6001), rtol=0, atol=1e-15)
    for k, p in enumerate(m.outputs):
        ref = run[p]
        assert np.abs(y[k] - ref).max() <= 1e-9 * np.abs(ref).max(), p


def test_equilibrium_start_equals_netsim_run(tmp_path):
    """`initial: equilibrium` (the rail model under gravity): the model's x0 is the start
    `netsim run` takes, so lsim from it equals the run's CSV to 1e-9 of each probe's peak
    (from rest instead, x(body) would be off by its whole static sag)."""
    path = ROOT / "netlists" / "examples" / "rail2dof_gravity.yaml"
    run = netsim_run(path, tmp_path, "rail2dof_gravity")
    m = state_space(netsim.load(str(path)), input=["W1", "W2", "Y"])    # the weights and the rail
    y = richardson(m, 6.0, 5e-4, 1e-3)
    for k, p in enumerate(m.outputs):
        ref = run[p]
        assert np.abs(y[k] - ref).max() <= 1e-9 * np.abs(ref).max(), p


def test_rail_control_forced_response_and_names(tmp_path):
    """python-control: a StateSpace named after the netlist, its input the source Y, its outputs
    the probes; forced_response (Richardson over two grids) equals `netsim run` to 1e-9 of peak;
    form="tf" is eq. (22) to 1e-12."""
    control = pytest.importorskip("control")
    net = netsim.load(RAIL)
    outs = ["v(body)", "x(body)", "f(K2)"]
    sys_ = netsim.to_control(net, outputs=outs)
    assert isinstance(sys_, control.StateSpace)
    assert sys_.input_labels == ["Y"] and sys_.output_labels == outs and sys_.name == "rail2dof_mech"
    run = netsim_run(RAIL, tmp_path, "rail2dof_mech")
    m = state_space(net, outputs=outs)
    ys = []
    for h in (5e-4, 2.5e-4):
        t = np.linspace(0.0, 6.0, int(round(6 / h)) + 1)
        r = control.forced_response(sys_, t, m.input_signal(t), m.x0)
        ys.append(r.outputs[:, ::int(round(1e-3 / h))])
    y = (4 * ys[1] - ys[0]) / 3
    for k, p in enumerate(outs):
        assert np.abs(y[k] - run[p]).max() <= 1e-9 * np.abs(run[p]).max(), p
    tf = netsim.to_control(net, outputs="v(body)", form="tf")
    assert isinstance(tf, control.TransferFunction) and tf.output_labels == ["v(body)"]
    num, den = np.array(tf.num[0][0], float), np.array(tf.den[0][0], float)
    num = num[np.abs(num) > 1e-12 * np.abs(num).max()]
    n22, d22 = eq22()
    close(num / den[0], n22)
    close(den / den[0], d22)


def test_rail_other_inputs_reproduce_netsim_run(tmp_path):
    """The same run from a waveform input (Y, the proper form's change of state) and from the
    drive's derivative (the rail's acceleration, an integrator chain in the state): 1e-9 of peak."""
    run = netsim_run(RAIL, tmp_path, "rail2dof_mech")
    net = netsim.load(RAIL)
    cases = [({"input_as": "waveform"}, ["v(body)", "a(body)", "x(body)", "x(bogie)", "f(K2)"]),
             ({"derivative": 1}, None)]
    for kw, outs in cases:
        m = state_space(net, outputs=outs, **kw)
        y = richardson(m, 6.0, 2.5e-4, 1e-3)
        for k, p in enumerate(m.outputs):
            assert np.abs(y[k] - run[p]).max() <= 1e-9 * np.abs(run[p]).max(), (kw, p)
    a = state_space(net, outputs=["a(rail)"], derivative=1)
    assert a.input_labels == ["d/dt v(rail)"] and a.input_units == ["(m/s)/s"]
    assert a.D.tolist() == [[1.0]] and not a.C.any()      # a(rail) is the input itself


# ------------------------------------------------------------------ minimal realisation

def test_rail4dof_front_rail_bounce_and_pitch_minimal():
    """Front rail alone (a = b, equal halves): v(body) sees only the bounce, w(body_pitch) only
    the pitch; each minimal realisation has order 8 → 4, and its transfer function is the hand
    split: 0.5·eq. (22), and eq. (22) with m1 → J/(2a²), over 2a."""
    net = netsim.load(RAIL4)
    a, J = 0.175, 2 * m1 * 0.5 ** 2 / 12
    full = state_space(net, "Y_front", "v(body)")
    assert full.order == 8
    bounce = state_space(net, "Y_front", "v(body)", minimal=True)
    assert bounce.order == 4 and bounce.removed == 4
    num, den = ss_tf(bounce)
    n22, d22 = eq22()
    close(num, 0.5 * n22, 1e-11)
    close(den, d22, 1e-11)
    pitch = state_space(net, "Y_front", "w(body_pitch)", minimal=True)
    assert pitch.order == 4
    num, den = ss_tf(pitch)
    np_, dp = eq22(J / (2 * a * a))
    close(num, np_ / (2 * a), 1e-11)
    close(den, dp, 1e-11)
    # the header's pitch poles, as printed (5 digits)
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(pitch.A).real),
                               [-216.53, -27.287, -9.3303, -7.1836], rtol=5e-5)
    # both rails, both outputs: nothing cancels
    both = state_space(net, ["Y_front", "Y_rear"], ["v(body)", "w(body_pitch)"], minimal=True)
    assert both.order == 8 and both.inputs == ["Y_front", "Y_rear"]


def test_minimal_realization_known_cancellation_any_units():
    """A hand-built system, four modes −1, −2, −3, −4 in a random basis: B excites modes 1 and 2,
    C sees 2 and 3: the minimal realisation is mode 2 alone (G = b·c/(s + 2)), whatever the
    states' units (a diagonal scaling from 1e-6 to 1e6 of the coordinates)."""
    rng = np.random.default_rng(7)
    Q, _ = np.linalg.qr(rng.normal(size=(4, 4)))
    A0 = np.diag([-1.0, -2.0, -3.0, -4.0])
    B0 = np.array([[1.5], [0.7], [0.0], [0.0]])
    C0 = np.array([[0.0, 2.0, -1.2, 0.0]])
    for S in (np.ones(4), np.array([1e-6, 1.0, 1e3, 1e6])):
        P = np.diag(S) @ Q
        A, B, C = P @ A0 @ np.linalg.inv(P), P @ B0, C0 @ np.linalg.inv(P)
        T, Ti = minimal_realization(A, B, C)
        assert T.shape == (4, 1)
        Am, Bm, Cm = Ti @ A @ T, Ti @ B, C @ T
        assert Am[0, 0] == pytest.approx(-2.0, rel=1e-10)
        assert (Cm @ Bm)[0, 0] == pytest.approx(0.7 * 2.0, rel=1e-10)
    # a controllable, observable system keeps every state
    T, _ = minimal_realization(A0, np.ones((4, 1)), np.ones((1, 4)))
    assert T.shape == (4, 4)


# ------------------------------------------------------------------ input derivatives

HIGHPASS = """
netsim: 1
name: highpass
domain: electrical
parameters: {R: 1 kohm, C: 1 uF}
elements:
  V1: {type: voltage_source, nodes: [in, 0], waveform: {shape: sine, amplitude: 1 V, frequency: 50 Hz}}
  C0: {type: capacitor, nodes: [in, 0], C: C}
  C1: {type: capacitor, nodes: [in, out], C: C}
  R1: {type: resistor, nodes: [out, 0], R: R}
analyses: {transient: {stop: 20 ms, step: 0.05 ms, rtol: 1e-10}}
probes: [v(out), i(R1), i(V1)]
"""


def test_highpass_state_change_and_improper_output():
    """The reduction of the RC high-pass needs dV/dt in its state equation (B_1 ≠ 0): the
    proper form's change of state gives G = sτ/(1 + sτ) (τ = RC = 1 ms), D = 1, to 1e-12; its
    response to the sine from rest is the closed form (cos ωt + ωτ sin ωt − e^(−t/τ))·ωτ/(1 +
    ω²τ²) to 1e-9 of peak. i(V1) (C0's current, C0·dV/dt) has no state-space form: refused, with
    the derivative that makes it one; with that input, i(V1)'s D is C0 (the input is dV/dt)."""
    from netsim.engine.signals import prepare

    net = netsim.loads(HIGHPASS)
    assert np.abs(prepare(net).red.Bk[1]).max() > 0          # the case this test is about
    tau, w = 1e-3, 2 * np.pi * 50
    m = state_space(net, outputs=["v(out)"])
    s = np.array([0.1, 1.0, 10.0]) / tau * np.exp(1j * np.array([0.3, 1.2, 1.5]))
    np.testing.assert_allclose(freq(m, s), s * tau / (1 + s * tau), rtol=TOL, atol=0)
    assert m.order == 1 and m.poles[0] == pytest.approx(-1 / tau, rel=TOL)
    assert m.D[0, 0] == pytest.approx(1.0, abs=1e-12)
    y = richardson(m, 0.02, 1e-6, 5e-5)[0]
    t = np.linspace(0, 0.02, 401)
    ref = (np.cos(w * t) + w * tau * np.sin(w * t) - np.exp(-t / tau)) * w * tau / (1 + (w * tau) ** 2)
    assert np.abs(y - ref).max() <= 1e-9 * np.abs(ref).max()
    with pytest.raises(InputError) as e:
        state_space(net, outputs=["v(out)", "i(V1)"])
    msg = str(e.value) + " " + (e.value.hint or "")
    assert "i(V1) follows the time derivative of the input v(in) (source V1)" in msg
    assert "no state-space form" in msg and "derivative=1" in msg and "v(out)" not in str(e.value)
    d = state_space(net, outputs=["i(V1)"], derivative=1, minimal=True)
    assert d.order == 1 and d.removed == 1       # the integrator V = ∫ dV/dt: i(V1) needs no V
    assert d.input_labels == ["d/dt v(in)"] and d.input_units == ["(V)/s"]
    # the source's current (into its + node, netsim's sign) per dV/dt: −(C0 + C1/(1 + sτ))
    assert d.D[0, 0] == pytest.approx(-1e-6, rel=1e-12)
    np.testing.assert_allclose(freq(d, s), -(1e-6 + 1e-6 / (1 + s * tau)), rtol=TOL, atol=0)


def test_proper_form_by_hand():
    """ẏ = −y + u̇, out = y + 2u̇: x = y − u, ẋ = −x − u, out = x + u + 2u̇: the 2u̇ remains.
    ẏ = −y + ü, out = y − u̇: x = y + u − u̇, ẋ = −x + u, out = x − u: proper."""
    A, C, z, one = np.array([[-1.0]]), np.array([[1.0]]), np.zeros((1, 1)), np.ones((1, 1))
    B, D, Ms, rest = proper_form(A, [z, one], C, [z, 2 * one])
    assert B.tolist() == [[-1.0]] and D.tolist() == [[1.0]] and Ms[0].tolist() == [[1.0]]
    assert list(rest) == [1] and rest[1].tolist() == [[2.0]]
    B, D, Ms, rest = proper_form(A, [z, z, one], C, [z, -one])
    assert rest == {} and B.tolist() == [[1.0]] and D.tolist() == [[-1.0]]
    assert [M.tolist() for M in Ms] == [[[-1.0]], [[1.0]]]


LOUDSPEAKER = str(ROOT / "netlists" / "examples" / "loudspeaker.yaml")


def test_loudspeaker_impedance_by_hand():
    """The loudspeaker driven by a current: Z(s) = Re + s·Le + Bl²/Zm(s), Zm = s·Mms + Rms +
    1/(s·Cms) (the moving-coil equations, by hand). v(plus) = Z·i grows like s·Le: refused;
    with di/dt as the input it is Z(s)/s (1e-12). v(cone) = Bl/Zm·i has a state space of order
    2 (1e-12). i(Le) = i(amp): the reduction leaves rounding in C (1e-16), which the minimal
    realisation tells from a real term (its dynamic part against D = 1): order 0, D = 1."""
    Re, Le, Bl, Mms, Cms, Rms = 5.6, 0.4e-3, 6.5, 12e-3, 1e-3, 1.2
    net = netsim.load(LOUDSPEAKER)
    s = np.array([50.0, 300.0, 3000.0]) * np.exp(1j * np.array([0.4, 1.1, 1.5]))
    Zm = s * Mms + Rms + 1 / (s * Cms)
    with pytest.raises(InputError, match=r"v\(plus\) follows the time derivative of the input"
                                         r" i\(amp\) \(source amp\)"):
        state_space(net, outputs="v(plus)")
    z = state_space(net, outputs="v(plus)", derivative=1)
    assert z.input_labels == ["d/dt i(amp)"] and z.input_units == ["(A)/s"]
    np.testing.assert_allclose(freq(z, s), (Re + s * Le + Bl ** 2 / Zm) / s, rtol=TOL, atol=0)
    cone = state_space(net, outputs="v(cone)", minimal=True)
    assert cone.order == 2
    np.testing.assert_allclose(freq(cone, s), Bl / Zm, rtol=TOL, atol=0)
    coil = state_space(net, outputs="i(Le)", minimal=True)
    assert coil.order == 0 and coil.removed == 2
    assert coil.D[0, 0] == pytest.approx(1.0, rel=TOL)


def test_drop_modes_by_hand():
    """Modes −1, −2, −3, −4 in a random basis, C blind to mode 3: dropping −3 keeps G exactly
    (1e-12) and the eigenvalues −1, −2, −4; a conjugate pair goes together, named by one pole."""
    rng = np.random.default_rng(3)
    P = rng.normal(size=(4, 4))
    Pi = np.linalg.inv(P)
    A = P @ np.diag([-1.0, -2.0, -3.0, -4.0]) @ Pi
    B, C = P @ np.ones((4, 1)), np.array([[1.0, 2.0, 0.0, -1.0]]) @ Pi
    T, Ti = drop_modes(A, [-3.0 * (1 + 1e-9)])
    Ak, Bk, Ck = Ti @ A @ T, Ti @ B, C @ T
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(Ak).real), [-4, -2, -1], rtol=1e-12)
    for si in (0.5j, 1 + 2j, 10.0):
        g = C @ np.linalg.solve(si * np.eye(4) - A, B)
        gk = Ck @ np.linalg.solve(si * np.eye(3) - Ak, Bk)
        assert abs(gk - g)[0, 0] <= 1e-12 * abs(g)[0, 0]
    A2 = np.array([[-1.0, 2.0, 0.0], [-2.0, -1.0, 0.0], [0.0, 0.0, -5.0]])
    T, Ti = drop_modes(A2, [-1 + 2j])
    assert T.shape == (3, 1) and (Ti @ A2 @ T)[0, 0] == pytest.approx(-5.0)
    assert drop_modes(A2, [-7.0])[0].shape == (3, 3)        # no such mode: nothing dropped


def test_without_modes_keeps_the_start_it_can():
    """without_modes of the rail's v(body) model at a pole it has: one state fewer, removed
    counted; at rest the start carries over."""
    m = state_space(netsim.load(RAIL), outputs="v(body)")
    k = without_modes(m, [m.poles[np.argmax(np.abs(m.poles))]])
    assert k.order == 3 and k.removed == 1 and np.all(k.x0 == 0)


def test_no_input_free_response_by_hand():
    """input=[]: the free response from the transient's start. The SDOF example (m = 1 kg,
    k = 400 N/m, b = 2 N·s/m, kicked to v0 = 0.1 m/s): x(t) = v0/ωd·e^(−ζωn·t)·sin(ωd·t), by
    hand, from C·e^(At)·x0 to 1e-12 of peak."""
    from scipy.linalg import expm

    m = state_space(netsim.load(str(ROOT / "netlists" / "examples" / "sdof_free.yaml")), [],
                    ["x(mass)"])
    assert m.B.shape == (m.order, 0) and m.inputs == [] and m.D.shape == (1, 0)
    wn, zeta, v0 = 20.0, 2.0 / (2 * 20.0), 0.1
    wd = wn * math.sqrt(1 - zeta ** 2)
    t = np.linspace(0, 3, 301)
    x = np.array([(m.C @ expm(m.A * ti) @ m.x0)[0] for ti in t])
    ref = v0 / wd * np.exp(-zeta * wn * t) * np.sin(wd * t)
    assert np.abs(x - ref).max() <= 1e-12 * np.abs(ref).max()


# ------------------------------------------------------------------ input errors

def test_bad_inputs():
    net4 = netsim.load(RAIL4)
    with pytest.raises(InputError, match="2 sources"):
        state_space(net4)
    with pytest.raises(InputError, match="named twice"):
        state_space(net4, ["Y_front", "Y_front"], "v(body)")
    with pytest.raises(InputError, match="is not a source"):
        state_space(net4, "M_front", "v(body)")
    net = netsim.load(RAIL)
    with pytest.raises(InputError, match="input_as"):
        state_space(net, input_as="velocity")
    with pytest.raises(InputError, match="derivative"):
        state_space(net, derivative=-1)


def test_without_python_control_names_the_extra(monkeypatch):
    """No python-control: to_control is an input error (exit 2) naming netsim's pip extra."""
    monkeypatch.setitem(sys.modules, "control", None)
    with pytest.raises(MissingDependency) as e:
        netsim.to_control(netsim.load(RAIL), outputs="v(body)")
    assert e.value.exit_code == 2 and "pip install 'netsim[control]'" in e.value.hint
    assert "python-control" in str(e.value)
    assert math.isfinite(netsim.to_statespace(netsim.load(RAIL), outputs="v(body)").A.sum())
