"""A delay on every waveform (issue 14, A4; ../shared/spec/domains-and-couplers.md): the
delayed waveform w(t − d) for t ≥ d and the level before t = 0 until d, at the waveform level:
values, one-sided limits, exact derivatives, breakpoints and jumps; the `delay` key in
netlists, its errors at their line:col, delay 0 as no delay at all.

References are closed forms written here (the crank-slider's x(θ) and its θ-derivatives by
hand, the pwl's segments, the step's levels), never netsim's own shapes."""
from __future__ import annotations

import math

import numpy as np
import pytest

import netsim
from netsim.errors import InputError
from netsim.model.delayed import Delayed
from netsim.model.waveforms import PWL, CrankSlider, Derived, Pulse, Sine, Step

R, L, W = 0.025, 0.084, 74 * 2 * math.pi / 60      # the contract's crank: 25 mm, 84 mm, 74 rpm


def crank_x(th):
    """x(θ) = R cos θ + √(l² − R² sin² θ)."""
    return R * np.cos(th) + np.sqrt(L * L - R * R * np.sin(th) ** 2)


def crank_dx(th):
    """dx/dθ = −R sin θ − R² sin θ cos θ / √(l² − R² sin² θ)."""
    s, c = np.sin(th), np.cos(th)
    return -R * s - R * R * s * c / np.sqrt(L * L - R * R * s * s)


def crank_d2x(th):
    """d²x/dθ² = −R cos θ − R²cos2θ/√u − R⁴ sin²θ cos²θ / u^{3/2}, u = l² − R² sin² θ."""
    s, c = np.sin(th), np.cos(th)
    u = L * L - R * R * s * s
    return -R * c - R * R * np.cos(2 * th) / np.sqrt(u) - R ** 4 * s * s * c * c / u ** 1.5


def wave(text: str):
    """The waveform of a one-source netlist whose waveform mapping is `text`."""
    net = netsim.loads(f"""netsim: 1
name: w
domain: translational
elements:
  Y: {{type: displacement_source, nodes: [a, ground], waveform: {text}}}
  K: {{type: spring, nodes: [a, ground], k: 1 N/m}}
analyses: {{transient: {{stop: 2 s, step: 1 ms}}}}
probes: [f(K)]
""", file="inline.yaml")
    return net.elements["Y"].waveform


def error_of(text: str) -> InputError:
    with pytest.raises(InputError) as exc:
        wave(text)
    return exc.value


# ---------------------------------------------------------------- the crank-slider of the contract

def test_contract_crank_slider_delayed_values_and_derivatives():
    """`{shape: crank_slider, crank: 25 mm, rod: 84 mm, speed: 74 rpm, delay: 0.4 s}`: x(θ(t − d))
    from d on, x(0) = R + l before; velocity ẋ = ω x'(θ), acceleration ω² x''(θ) after d and
    0 before. Reference: the closed forms above; tolerance 1e-12 relative to each peak."""
    d = 0.4
    w = wave("{shape: crank_slider, crank: 25 mm, rod: 84 mm, speed: 74 rpm, delay: 0.4 s}")
    t = np.linspace(0.0, 2.0, 4001)
    th = W * (t - d)
    on = t >= d
    x = np.where(on, crank_x(th), R + L)
    v = np.where(on, W * crank_dx(th), 0.0)
    a = np.where(on, W * W * crank_d2x(th), 0.0)
    for k, ref in enumerate((x, v, a)):
        got = w(t, k)
        assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(np.abs(ref)), k
        got_s = np.array([w(float(ti), k) for ti in t])       # the solver's scalar path
        assert np.max(np.abs(got_s - ref)) <= 1e-12 * np.max(np.abs(ref)), k
    assert w.breakpoints(2.0) == [d]          # where the held R + l meets the moving crank
    assert w.breakpoints(0.3) == []
    # the acceleration jumps at d (from 0 to −ω²(R + R²/l)): a breakpoint, one-sided limits
    assert w(d, 2, left=True) == 0.0
    assert w(d, 2) == pytest.approx(W * W * (-R - R * R / L), rel=1e-13)
    assert w(d, 0) == w(d, 0, left=True) == pytest.approx(R + L, rel=1e-15)


def test_delayed_crank_equals_undelayed_shifted_bit_for_bit():
    """Delayed(w, d)(t) is w(t − d) itself (the same float arithmetic) for t ≥ d."""
    d = 0.4
    base = CrankSlider(R, L, W)
    w = Delayed(base, d)
    t = d + np.linspace(0.0, 3.0, 1001)
    for k in range(3):
        assert np.array_equal(w(t, k), base(t - d, k))


# ---------------------------------------------------------------- step, pwl: corners shifted exactly

def test_delayed_step_at_zero_is_a_step_at_delay():
    """A step at 0 (initial 0, value 5) delayed by 1 ms: 0 before 1 ms, 5 from it on (right-
    continuous); the jump is at t = d with left limit 0 (the level before t = 0)."""
    w = wave("{shape: step, value: 5 m, delay: 1 ms}")
    d = 1e-3
    assert isinstance(w, Delayed)
    assert w(d) == 5.0 and w(d, left=True) == 0.0 and w(np.nextafter(d, 0)) == 0.0
    assert w(0.0) == 0.0 and w(2.0) == 5.0
    assert w.breakpoints(2.0) == [d]
    assert w.jumps(d, 1).tolist() == [5.0, 0.0]


def test_delayed_step_after_zero_and_its_corner_floats():
    """A step at 0.2 s delayed by 0.1 s jumps at the first float t with fl(t − 0.1) ≥ 0.2; the
    breakpoint is that float, and there the value is already `value` and the left limit
    `initial` (as undelayed). Reference: the levels 1 and 3 and a search over floats."""
    w = Delayed(Step(3.0, at=0.2, initial=1.0), 0.1)
    bp = w.breakpoints(1.0)
    assert bp[0] == 0.1 and len(bp) == 2
    tb = bp[1]
    assert tb - 0.1 >= 0.2 and np.nextafter(tb, 0) - 0.1 < 0.2     # the first such float
    assert abs(tb - 0.3) <= 2 * np.spacing(0.3)
    assert w(tb) == 3.0 and w(tb, left=True) == 1.0 and w(np.nextafter(tb, 0)) == 1.0
    assert w(np.array([tb]), 0, left=True)[0] == 1.0 and w(np.array([tb]))[0] == 3.0
    assert w(0.05) == 1.0 and w(0.1) == 1.0                          # held before d
    assert w.jumps(tb, 0).tolist() == [2.0]


def test_delayed_pwl_values_slopes_and_breakpoints():
    """pwl [[0, 0], [1, 2], [1, 5], [3, 1]] delayed by 0.5 s. Reference, with s = t − 0.5:
    0 before 0.5; 2s on [0, 1); 5 − 2(s − 1) on [1, 3); 1 after; slopes 2, −2, 0. Breakpoints
    0.5, 1.5, 3.5; the jump at 1.5 from 2 to 5; the kink at 0.5 (slope 0 → 2)."""
    w = wave("{shape: pwl, points: [[0, 0], [1 s, 2 m], [1 s, 5 m], [3 s, 1 m]], delay: 500 ms}")
    t = np.linspace(0.0, 5.0, 2001)
    s = t - 0.5
    ref = np.select([s < 0, s < 1, s < 3], [0.0, 2 * s, 5 - 2 * (s - 1)], 1.0)
    slope = np.select([s < 0, s < 1, s < 3], [0.0, 2.0, -2.0], 0.0)
    assert np.max(np.abs(w(t) - ref)) <= 1e-14 * 5
    assert np.array_equal(w(t, 1), slope)
    assert w(t, 2).tolist() == [0.0] * t.size
    assert w.breakpoints(5.0) == [0.5, 1.5, 3.5]
    assert w.breakpoints(1.0) == [0.5]
    assert w(1.5) == 5.0 and w(1.5, left=True) == 2.0
    assert w(0.5, 1) == 2.0 and w(0.5, 1, left=True) == 0.0
    assert w(3.5, 1) == 0.0 and w(3.5, 1, left=True) == -2.0


def test_pwl_jumping_at_zero_delayed_jumps_at_delay():
    """pwl [[0, 0], [0, 1]] (a jump at t = 0) delayed by 2 s holds 0 until 2 s, then 1: the jump
    moved to t = d, and a displacement source's velocity carries the impulse Δw = 1 there."""
    w = wave("{shape: pwl, points: [[0, 0], [0, 1 m]], delay: 2 s}")
    assert w(1.999) == 0.0 and w(2.0) == 1.0 and w(2.0, left=True) == 0.0
    v = Derived(w, 1)
    assert v.antijump(2.0, -1) == 1.0 and v.antijump(1.0, -1) == 0.0
    assert v.antijump(np.array([1.0, 2.0, 3.0]), -1).tolist() == [0.0, 1.0, 0.0]
    assert v.antijump(2.0, -2) == 0.0


def test_corners_closer_than_a_float_keep_both_sides():
    """Two base jumps 1e-32 s apart (at 1e-16 s) collapse into one float after a delay of 1 s,
    the float just after 1: the right value there is the later corner's (3), the left limit
    the earlier's (0) (pwl 0 → 1 → 3 in two jumps); t = 1 itself still holds 0."""
    b = 1e-16
    w = Delayed(PWL([b, b, b + 1e-32, b + 1e-32], [0.0, 1.0, 1.0, 3.0]), 1.0)
    t1 = np.nextafter(1.0, 2.0)
    assert w.breakpoints(2.0) == [1.0, t1]
    assert w(t1) == 3.0 and w(t1, left=True) == 0.0 and w(1.0) == 0.0
    assert w(np.array([1.0, t1])).tolist() == [0.0, 3.0]
    assert w(np.array([t1]), left=True).tolist() == [0.0]


# ---------------------------------------------------------------- sine and pulse keep their own key

def test_sine_delay_is_its_own_key_and_matches_the_generic_delay():
    """A sine's `delay` is the base contract's: offset + A sin(2πf(t − d) + φ) from d, offset +
    A sin φ before; the same as the generic delay of the undelayed sine (w(0−) = w(0))."""
    w = wave("{shape: sine, amplitude: 2 m, frequency: 3 Hz, phase: 0.5, offset: 1 m, delay: 0.25 s}")
    assert type(w) is Sine and w.delay == 0.25
    t = np.linspace(0.0, 2.0, 801)
    ref = np.where(t >= 0.25, 1 + 2 * np.sin(2 * np.pi * 3 * (t - 0.25) + 0.5), 1 + 2 * np.sin(0.5))
    assert np.max(np.abs(w(t) - ref)) <= 1e-14 * 3
    g = Delayed(Sine(2.0, 3.0, phase=0.5, offset=1.0), 0.25)
    for k in range(3):
        assert np.max(np.abs(g(t, k) - w(t, k))) <= 1e-12 * np.max(np.abs(w(t, k)))
    assert g.breakpoints(2.0) == w.breakpoints(2.0) == [0.25]


def test_pulse_delay_is_its_own_key():
    """A pulse's `delay` is SPICE's (low until delay): the netlist builds the plain Pulse."""
    w = wave("{shape: pulse, low: 0, high: 1 m, delay: 0.3 s, width: 0.2 s}")
    assert type(w) is Pulse and w.delay == 0.3
    assert w(0.29) == 0.0 and w(0.3) == 1.0 and w(0.5) == 0.0


# ---------------------------------------------------------------- delay 0, constants, errors

@pytest.mark.parametrize("shape", [
    "{shape: step, value: 2 m, at: 0.5 s}",
    "{shape: pwl, points: [[0, 0], [1 s, 2 m]]}",
    "{shape: crank_slider, crank: 25 mm, rod: 84 mm, speed: 74 rpm}",
    "{shape: sine, amplitude: 1 m, frequency: 2 Hz}",
])
def test_delay_zero_is_no_delay(shape):
    """`delay: 0 s` builds the very waveform written without it (so its numbers are bit for bit
    today's): same type, same parameters, same values."""
    a = wave(shape)
    b = wave(shape[:-1] + ", delay: 0 s}")
    assert type(a) is type(b) and repr(a) == repr(b)
    t = np.linspace(0, 2, 101)
    assert np.array_equal(a(t), b(t))


def test_delayed_constant_is_the_constant():
    w = wave("{shape: constant, value: 3 m, delay: 1 s}")
    assert w(0.0) == w(2.0) == 3.0 and w.breakpoints(2.0) == []


@pytest.mark.parametrize("value,words", [
    ("-0.4 s", "must not be negative"),
    ("0.4 m", "expected a value in"),
    ("0.4 rad", "expected a value in"),
    ("2 rpm", "expected a value in"),
])
def test_bad_delay_is_an_input_error_at_its_node(value, words):
    """A negative delay, or one not a time (a length, a dimensionless angle, a rate), is an
    input error at the `delay` value's own line and column."""
    text = f"{{shape: crank_slider, crank: 25 mm, rod: 84 mm, speed: 74 rpm, delay: {value}}}"
    err = error_of(text)
    assert "delay" in err.message and words in err.message.lower() + err.message
    line = f"  Y: {{type: displacement_source, nodes: [a, ground], waveform: {text}}}"
    assert (err.pos.line, err.pos.col) == (5, line.index("delay: ") + len("delay: ") + 1)


def test_bad_delay_on_the_command_line_exits_2(tmp_path):
    """`netsim run` of a netlist with a negative delay: exit 2, `FILE:LINE:COL: error:` at the value."""
    from conftest import run

    p = tmp_path / "bad.yaml"
    p.write_text("netsim: 1\nname: bad\ndomain: electrical\nelements:\n"
                 "  V1: {type: voltage_source, nodes: [a, ground],\n"
                 "       waveform: {shape: step, value: 1 V, delay: -2 ms}}\n"
                 "  R1: {type: resistor, nodes: [a, ground], R: 1 ohm}\n"
                 "analyses: {transient: {stop: 1 s, step: 1 ms}}\nprobes: [v(a)]\n")
    status, out, err = run(["run", str(p), "--out", str(tmp_path / "o")])
    assert status == 2
    assert f"{p}:6:" in err and "error:" in err and "Traceback" not in err
    col = "       waveform: {shape: step, value: 1 V, delay: ".__len__() + 1
    assert f"{p}:6:{col}: error:" in err
