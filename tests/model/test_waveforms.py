"""Tests of netsim.model.waveforms: values, one-sided limits, exact derivatives, breakpoints, tables."""
import math

import numpy as np
import pytest

from netsim.errors import InputError
from netsim.model.table_file import read_table
from netsim.model.waveforms import PWL, Constant, CrankSlider, Derived, Pulse, Sine, Step, Table, TableError, Waveform
from netsim.read.csvio import split_header


# ---------------------------------------------------------------- helpers

def cauchy_derivative(f, t0, n, r, m=64):
    """n-th derivative of an analytic f at t0 by the trapezoidal Cauchy integral on a circle of radius r."""
    z = t0 + r * np.exp(2j * np.pi * np.arange(m) / m)
    vals = f(z)
    return (math.factorial(n) / (m * r ** n) * np.sum(vals * np.exp(-2j * np.pi * n * np.arange(m) / m))).real


def richardson_fd(f, t0, n, h, levels=4):
    """n-th derivative by central differences (error series in h^2) with Richardson extrapolation."""
    def central(hh):
        j = np.arange(n + 1)
        coef = (-1.0) ** j * np.array([math.comb(n, int(i)) for i in j])
        return np.sum(coef[:, None] * f(t0[None, :] + (n / 2 - j)[:, None] * hh), axis=0) / hh ** n
    table = [central(h / 2 ** i) for i in range(levels)]
    for lvl in range(1, levels):
        table = [(4 ** lvl * table[i + 1] - table[i]) / (4 ** lvl - 1) for i in range(len(table) - 1)]
    return table[0]


def crank_ref(R, l, w, phase):
    """Reference crank-slider position, valid for complex t."""
    def f(t):
        th = w * t + phase
        return R * np.cos(th) + np.sqrt(l * l - R * R * np.sin(th) ** 2)
    return f


# ---------------------------------------------------------------- generic behaviour

def test_scalar_returns_float_array_returns_array():
    w = Step(2.0, at=1.0)
    assert isinstance(w(0.5), float)
    out = w(np.array([[0.0, 1.0], [2.0, 0.999]]))
    assert out.shape == (2, 2)
    np.testing.assert_array_equal(out, [[0.0, 2.0], [2.0, 0.0]])
    with pytest.raises(ValueError):
        w(0.0, order=-1)
    with pytest.raises(ValueError):
        w(0.0, order=1.5)


def test_constant():
    c = Constant(3.5)
    assert c(0.0) == 3.5 and c(1e9, left=True) == 3.5
    assert c(2.0, order=1) == 0.0 and c(2.0, order=3) == 0.0
    np.testing.assert_array_equal(c(np.linspace(0, 1, 5)), np.full(5, 3.5))
    assert c.breakpoints(10.0) == []
    np.testing.assert_array_equal(c.jumps(1.0, 2), [0.0, 0.0, 0.0])


# ---------------------------------------------------------------- step

def test_step_values_and_right_continuity():
    s = Step(5.0, at=2.0, initial=-1.0)
    assert s(0.0) == -1.0
    assert s(1.999999) == -1.0
    assert s(2.0) == 5.0            # right-continuous: at t = at it already has `value`
    assert s(2.0, left=True) == -1.0
    assert s(3.0) == 5.0 and s(3.0, left=True) == 5.0
    assert s(2.0, order=1) == 0.0 and s(2.0, order=2) == 0.0
    assert s.breakpoints(10.0) == [2.0]
    assert s.breakpoints(1.0) == []
    np.testing.assert_array_equal(s.jumps(2.0, 1), [6.0, 0.0])
    np.testing.assert_array_equal(s.jumps(1.0, 1), [0.0, 0.0])


def test_step_defaults():
    s = Step(1.0)
    assert s(0.0) == 1.0 and s(0.0, left=True) == 0.0 and s(-1.0) == 0.0
    assert s.breakpoints(1.0) == []     # t = 0 is not in (0, t_stop]


# ---------------------------------------------------------------- sine

def test_sine_values():
    w = Sine(2.0, 50.0, phase=0.3, offset=1.0, delay=0.01)
    assert w(0.0) == pytest.approx(1.0 + 2.0 * math.sin(0.3), abs=1e-15)
    assert w(0.005) == w(0.0)
    t = np.array([0.01, 0.0125, 0.015, 0.017, 0.5])
    np.testing.assert_allclose(w(t), 1.0 + 2.0 * np.sin(2 * np.pi * 50 * (t - 0.01) + 0.3), rtol=0, atol=1e-14)
    assert w(0.015) == pytest.approx(1.0 + 2.0 * math.cos(0.3), abs=1e-14)
    assert w.breakpoints(1.0) == [0.01]
    assert Sine(1.0, 1.0).breakpoints(1.0) == []


def test_sine_derivatives_closed_form():
    A, f, ph, d = 1.7, 3.3, 0.4, 0.2
    w = Sine(A, f, phase=ph, offset=0.5, delay=d)
    om = 2 * math.pi * f
    t = np.linspace(d, 3.0, 101)
    arg = om * (t - d) + ph
    closed = {1: A * om * np.cos(arg), 2: -A * om ** 2 * np.sin(arg), 3: -A * om ** 3 * np.cos(arg),
              4: A * om ** 4 * np.sin(arg), 5: A * om ** 5 * np.cos(arg)}
    for n, ref in closed.items():
        np.testing.assert_allclose(w(t, order=n), ref, rtol=1e-12, atol=1e-12 * A * om ** n)
    # before the delay the value is constant: every derivative 0
    np.testing.assert_array_equal(w(np.array([0.0, 0.1, 0.19]), order=1), 0.0)
    # at the delay: left limit is the constant's, right limit the running sine's
    assert w(d, order=1, left=True) == 0.0
    assert w(d, order=1) == pytest.approx(A * om * math.cos(ph), rel=1e-14)
    j = w.jumps(d, 2)
    assert j[0] == 0.0
    np.testing.assert_allclose(j[1:], [A * om * math.cos(ph), -A * om ** 2 * math.sin(ph)], rtol=1e-13)


def test_sine_derivative_vs_cauchy():
    w = Sine(0.8, 1.3, phase=-0.7)
    t = np.linspace(0.1, 2.0, 7)
    for n in (1, 2, 3, 4):
        ref = [cauchy_derivative(lambda z: 0.8 * np.sin(2 * np.pi * 1.3 * z - 0.7), x, n, 0.05) for x in t]
        np.testing.assert_allclose(w(t, order=n), ref, rtol=1e-10, atol=1e-10 * (2 * np.pi * 1.3) ** n)


# ---------------------------------------------------------------- pulse

def test_pulse_one_period():
    p = Pulse(low=-1.0, high=3.0, delay=1.0, rise=0.5, fall=0.25, width=2.0, period=5.0)
    pts = {0.0: -1.0, 0.99: -1.0, 1.0: -1.0, 1.25: 1.0, 1.5: 3.0, 2.0: 3.0, 3.5: 3.0, 3.625: 1.0,
           3.75: -1.0, 5.0: -1.0, 5.999: -1.0, 6.0: -1.0, 6.25: 1.0, 7.0: 3.0, 8.75: -1.0, 11.5: 3.0}
    for t, v in pts.items():
        assert p(t) == pytest.approx(v, abs=1e-12), t
    # slopes: rise 8/s, fall -16/s; left limits at corners give the slope before
    assert p(1.2, order=1) == pytest.approx(8.0)
    assert p(3.6, order=1) == pytest.approx(-16.0)
    assert p(1.0, order=1) == 8.0 and p(1.0, order=1, left=True) == 0.0
    assert p(1.5, order=1) == 0.0 and p(1.5, order=1, left=True) == 8.0
    assert p(3.5, order=1) == -16.0 and p(3.5, order=1, left=True) == 0.0
    assert p(3.75, order=1) == 0.0 and p(3.75, order=1, left=True) == -16.0
    assert p(1.2, order=2) == 0.0
    assert p.breakpoints(12.0) == [1.0, 1.5, 3.5, 3.75, 6.0, 6.5, 8.5, 8.75, 11.0, 11.5]
    assert p.breakpoints(6.0) == [1.0, 1.5, 3.5, 3.75, 6.0]


def test_pulse_jumps_and_defaults():
    p = Pulse(high=2.0, delay=1.0, width=0.5)       # rise = fall = 0: true jumps; period infinite
    assert p(0.0) == 0.0
    assert p(1.0) == 2.0 and p(1.0, left=True) == 0.0
    assert p(1.4) == 2.0
    assert p(1.5) == 0.0 and p(1.5, left=True) == 2.0
    assert p(1e6) == 0.0
    assert p(1.0, order=1) == 0.0 and p(1.0, order=1, left=True) == 0.0
    np.testing.assert_array_equal(p.jumps(1.0, 1), [2.0, 0.0])
    np.testing.assert_array_equal(p.jumps(1.5, 1), [-2.0, 0.0])
    assert p.breakpoints(10.0) == [1.0, 1.5]
    q = Pulse(0.0, 1.0, 0.0, 1.0)                   # positional SPICE order; width infinite: stays high
    assert q(0.0) == 0.0 and q(0.25) == 0.25 and q(1.0) == 1.0 and q(1e9) == 1.0
    assert q.breakpoints(5.0) == [1.0]
    with pytest.raises(TypeError):
        Pulse(low=0.0)
    with pytest.raises(ValueError):
        Pulse(high=1.0, rise=-1.0)
    with pytest.raises(ValueError):
        Pulse(high=1.0, period=0.0)


def test_pulse_periodic_floating_point():
    """Every corner of many periods of a pulse with non-representable times is exact at its breakpoint."""
    p = Pulse(low=0.0, high=1.0, delay=0.05, width=0.03, period=0.1)
    bps = np.array(p.breakpoints(1000.0))
    assert len(bps) == 2 * 10000
    assert np.all(np.diff(bps) > 0)
    k = np.arange(10000)
    np.testing.assert_allclose(bps[0::2], 0.05 + 0.1 * k, rtol=0, atol=1e-9)
    np.testing.assert_allclose(bps[1::2], 0.05 + 0.1 * k + 0.03, rtol=0, atol=1e-9)
    on, off = bps[0::2], bps[1::2]
    np.testing.assert_array_equal(p(on), 1.0)
    np.testing.assert_array_equal(p(on, left=True), 0.0)
    np.testing.assert_array_equal(p(off), 0.0)
    np.testing.assert_array_equal(p(off, left=True), 1.0)
    np.testing.assert_array_equal(p(on + 0.015), 1.0)
    np.testing.assert_array_equal(p(on + 0.06), 0.0)
    np.testing.assert_array_equal(p(np.nextafter(on, 0)), 0.0)
    np.testing.assert_array_equal(p(np.nextafter(off, 0)), 1.0)


def test_pulse_periodic_with_ramps():
    p = Pulse(low=1.0, high=2.0, delay=0.3, rise=0.1, fall=0.2, width=0.4, period=1.1)
    bps = np.array(p.breakpoints(1e4))
    vals, left = p(bps), p(bps, left=True)
    np.testing.assert_array_equal(vals, left)           # continuous: ramps, no jumps
    assert set(np.unique(vals)) == {1.0, 2.0}
    k = 9000
    s = 0.3 + k * 1.1
    np.testing.assert_allclose(p(np.array([s + 0.05, s + 0.3, s + 0.6, s + 0.9])), [1.5, 2.0, 1.5, 1.0],
                               atol=1e-9)
    np.testing.assert_allclose(p(np.array([s + 0.05, s + 0.6]), order=1), [10.0, -5.0], rtol=1e-12)
    # shapes of distant periods repeat those of the first
    t = np.linspace(0.3, 1.4, 57)
    np.testing.assert_allclose(p(t + 1000 * 1.1), p(t), atol=1e-9)


def test_pulse_truncated_by_short_period():
    p = Pulse(low=0.0, high=1.0, rise=0.0, width=1.5, fall=0.0, period=1.0)
    assert p(0.5) == 1.0 and p(1.0) == 1.0 and p(1.99) == 1.0
    assert p.breakpoints(3.0) == [1.0, 2.0, 3.0]
    r = Pulse(low=0.0, high=1.0, rise=0.5, width=0.3, fall=0.4, period=1.0)
    assert r(0.9) == pytest.approx(0.75, abs=1e-15)
    assert r(1.0, left=True) == pytest.approx(0.5, abs=1e-15)
    assert r(1.0) == 0.0
    assert r(1.25) == pytest.approx(0.5, abs=1e-15)
    np.testing.assert_allclose(r.jumps(1.0, 1), [-0.5, 2.0 + 2.5], rtol=1e-15)
    assert r.breakpoints(1.0) == [0.5, 0.8, 1.0]


# ---------------------------------------------------------------- pwl

def test_pwl_interpolation_hold_and_double_point():
    w = PWL([1.0, 2.0, 2.0, 4.0], [10.0, 20.0, 5.0, 9.0])
    assert w(0.0) == 10.0 and w(1.0) == 10.0
    assert w(1.5) == pytest.approx(15.0, abs=1e-14)
    assert w(2.0) == 5.0                 # right-continuous: later value of the double point
    assert w(2.0, left=True) == 20.0
    assert w(3.0) == pytest.approx(7.0, abs=1e-14)
    assert w(4.0) == 9.0 and w(4.0, left=True) == 9.0 and w(100.0) == 9.0
    assert w(1.5, order=1) == 10.0 and w(3.0, order=1) == 2.0
    assert w(1.0, order=1) == 10.0 and w(1.0, order=1, left=True) == 0.0
    assert w(2.0, order=1) == 2.0 and w(2.0, order=1, left=True) == 10.0
    assert w(4.0, order=1) == 0.0 and w(4.0, order=1, left=True) == 2.0
    assert w(3.0, order=2) == 0.0
    np.testing.assert_array_equal(w.jumps(2.0, 2), [-15.0, -8.0, 0.0])
    assert w.breakpoints(3.0) == [1.0, 2.0]
    assert w.breakpoints(10.0) == [1.0, 2.0, 4.0]
    np.testing.assert_allclose(w(np.array([0.5, 1.25, 2.5, 5.0])), [10.0, 12.5, 6.0, 9.0], atol=1e-14)


def test_pwl_exact_at_points_and_flat_segments():
    t = np.array([0.0, 0.1, 0.3, 0.7, 1.1])
    v = np.array([0.3, 0.7, 0.7, -0.1, 0.2])
    w = PWL(t, v)
    np.testing.assert_array_equal(w(t), v)
    np.testing.assert_array_equal(w(t, left=True), v)
    np.testing.assert_array_equal(w(np.linspace(0.1, 0.3, 17)), 0.7)


def test_pwl_errors_and_single_point():
    with pytest.raises(ValueError, match="must not decrease"):
        PWL([0.0, 2.0, 1.0], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError):
        PWL([0.0, 1.0], [0.0])
    with pytest.raises(ValueError):
        PWL([], [])
    w = PWL([1.0], [4.0])
    assert w(0.0) == 4.0 and w(5.0) == 4.0 and w(1.0, order=1) == 0.0
    assert PWL.from_points([[0, 0], [1, 2]])(0.25) == 0.5


# ---------------------------------------------------------------- table

def write(tmp_path, text, name="t.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_read_table_units_comments_and_quotes(tmp_path):
    p = write(tmp_path, "# recorded on the rig\n"
                        't [s],v(body) [m/s],"v(in,1) [V]",note\n'
                        "# a comment between\n"
                        "0,0.5,1,a\n"
                        "\n"
                        "1e-3, 1.5 ,2,b\n"
                        "2e-3,-0.5,3,c\n")
    t, v, tu, vu = read_table(p)
    np.testing.assert_array_equal(t, [0.0, 1e-3, 2e-3])
    np.testing.assert_array_equal(v, [0.5, 1.5, -0.5])
    assert (tu, vu) == ("s", "m/s")
    t, v, tu, vu = read_table(p, time="t", value="v(in,1)")
    np.testing.assert_array_equal(v, [1.0, 2.0, 3.0])
    assert (tu, vu) == ("s", "V")
    _, v2, _, vu2 = read_table(p, value="v(in,1) [V]")
    np.testing.assert_array_equal(v2, v)
    assert vu2 == "V"
    _, v3, _, _ = read_table(p, time="t [s]", value="v(body)")
    np.testing.assert_array_equal(v3, [0.5, 1.5, -0.5])


def test_read_table_without_units(tmp_path):
    p = write(tmp_path, "time,force,speed\n0,1,2\n1,3,4\n")
    assert read_table(p)[2:] == (None, None)
    np.testing.assert_array_equal(read_table(p, value="speed")[1], [2.0, 4.0])
    t, v, _, _ = read_table(p, time="speed")      # value then defaults to the first other column
    np.testing.assert_array_equal(t, [2.0, 4.0])
    np.testing.assert_array_equal(v, [0.0, 1.0])


def test_read_table_errors(tmp_path):
    with pytest.raises(TableError, match="not found"):
        read_table(tmp_path / "missing.csv")
    p = write(tmp_path, "t [s],x [m]\n0,1\n")
    with pytest.raises(TableError) as e:
        read_table(p, value="y")
    assert "'t [s]'" in str(e.value) and "'x [m]'" in str(e.value) and "available" in str(e.value)
    p = write(tmp_path, "# c\nt,x\n0,1\n1,abc\n")
    with pytest.raises(TableError, match="abc") as e:
        read_table(p)
    assert e.value.line == 4
    assert ":4:" in str(e.value)
    p = write(tmp_path, "t,x\n# nothing\n")
    with pytest.raises(TableError, match="no data"):
        read_table(p)
    with pytest.raises(TableError, match="header"):
        read_table(write(tmp_path, "0,1\n1,2\n"))
    with pytest.raises(TableError, match="empty"):
        read_table(write(tmp_path, "# only a comment\n"))
    with pytest.raises(TableError, match="decreases") as e:
        read_table(write(tmp_path, "t,x\n0,1\n2,2\n1,3\n"))
    assert e.value.line == 4
    with pytest.raises(TableError, match="missing value") as e:
        read_table(write(tmp_path, "t,x\n0,1\n2\n"))
    assert e.value.line == 3
    assert issubclass(TableError, ValueError) and issubclass(TableError, InputError)


def test_table_waveform(tmp_path):
    p = write(tmp_path, "t [ms],y [mm]\n0,0\n10,5\n10,1\n20,3\n")
    t, v, tu, vu = read_table(p)
    assert (tu, vu) == ("ms", "mm")
    w = Table(t * 1e-3, v * 1e-3)
    assert w(-1.0) == 0.0
    assert w(0.005) == pytest.approx(2.5e-3, rel=1e-13)
    assert w(0.01) == pytest.approx(1e-3) and w(0.01, left=True) == pytest.approx(5e-3)
    assert w(1.0) == pytest.approx(3e-3)
    assert w.breakpoints(1.0) == pytest.approx([0.01, 0.02])
    with pytest.raises(TableError):
        Table([1.0, 0.0], [0.0, 0.0])


def test_split_header():
    assert split_header(" v(body) [m/s] ") == ("v(body)", "m/s")
    assert split_header("t[s]") == ("t", "s")
    assert split_header("force") == ("force", None)
    assert split_header("a [N*s/m]") == ("a", "N*s/m")


# ---------------------------------------------------------------- crank-slider

R, L, W, PH = 0.025, 0.084, 74 * 2 * math.pi / 60, 0.3


def test_crank_slider_values():
    c = CrankSlider(R, L, W)
    assert c(0.0) == pytest.approx(R + L, rel=1e-15)
    assert c(math.pi / 2 / W) == pytest.approx(math.sqrt(L * L - R * R), rel=1e-14)
    assert c(math.pi / W) == pytest.approx(L - R, rel=1e-14)
    t = np.linspace(0, 2, 11)
    th = W * t + PH
    np.testing.assert_allclose(CrankSlider(R, L, W, PH)(t), R * np.cos(th) + np.sqrt(L ** 2 - R ** 2 * np.sin(th) ** 2),
                               rtol=1e-15)
    assert c.breakpoints(10.0) == []
    with pytest.raises(ValueError, match="shorter"):
        CrankSlider(0.1, 0.05, 1.0)


def test_crank_slider_velocity_closed_form():
    c = CrankSlider(R, L, W, PH)
    t = np.linspace(0, 3, 301)
    th = W * t + PH
    xdot = -R * W * np.sin(th) - R ** 2 * W * np.sin(th) * np.cos(th) / np.sqrt(L ** 2 - R ** 2 * np.sin(th) ** 2)
    np.testing.assert_allclose(c(t, order=1), xdot, rtol=1e-13, atol=1e-15 * R * W)
    np.testing.assert_array_equal(c(t, order=1, left=True), c(t, order=1))


@pytest.mark.parametrize("R_, L_, W_, ph", [(R, L, W, PH), (0.3, 0.31, 5.0, 1.0), (1.0, 3.0, -2.0, 0.0)])
def test_crank_slider_higher_derivatives(R_, L_, W_, ph):
    c = CrankSlider(R_, L_, W_, ph)
    f = crank_ref(R_, L_, W_, ph)
    t = np.linspace(0.0, 2 * math.pi / abs(W_), 23)
    rho = math.acosh(L_ / R_) / abs(W_)    # distance (in t) from the real axis to the sqrt branch points
    for n in (1, 2, 3, 4):
        got = c(t, order=n)
        scale = np.max(np.abs(got))
        # (a) Cauchy integral (the complex step generalised to any order): spectrally accurate
        ref = np.array([cauchy_derivative(f, x, n, 0.4 * rho, m=128) for x in t])
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-11 * scale)
        # (b) real central finite differences with Richardson extrapolation
        fd = richardson_fd(f, t, n, h=0.4 * rho, levels=5)
        np.testing.assert_allclose(got, fd, rtol=0, atol=1e-7 * scale)


def test_crank_slider_high_orders():
    """Orders beyond 4 are exact too (Cauchy integral on a wide circle, far from the sqrt branch points)."""
    c = CrankSlider(R, L, W, PH)
    t = np.linspace(0.1, 1.0, 5)
    f = crank_ref(R, L, W, PH)
    for n, tol in ((5, 1e-10), (6, 1e-10), (8, 1e-8)):    # the reference loses ~n digits, not the jets
        got = c(t, order=n)
        ref = [cauchy_derivative(f, x, n, 0.5 / W, m=128) for x in t]
        np.testing.assert_allclose(got, ref, rtol=0, atol=tol * np.max(np.abs(got)))


# ---------------------------------------------------------------- derived

def test_derived_composition():
    waves = [CrankSlider(R, L, W, PH), Sine(2.0, 3.0, 0.1, 1.0, 0.2), PWL([0, 1, 1, 2], [0, 1, 3, 0]),
             Pulse(high=1.0, delay=0.1, rise=0.2, width=0.3, fall=0.1, period=1.0)]
    t = np.linspace(0, 2, 41)
    for w in waves:
        for d in (1, 2):
            dw = Derived(w, d)
            for k in range(3):
                np.testing.assert_array_equal(dw(t, order=k), w(t, order=k + d))
                np.testing.assert_array_equal(dw(t, order=k, left=True), w(t, order=k + d, left=True))
        g = w.derived(1, gain=2.5)
        np.testing.assert_array_equal(g(t), 2.5 * w(t, order=1))
        assert g.breakpoints(2.0) == w.breakpoints(2.0)
    dw = Derived(Step(1.0, at=0.5), 0, gain=-3.0)
    assert dw(0.5) == -3.0 and dw(0.5, left=True) == 0.0
    np.testing.assert_array_equal(dw.jumps(0.5, 1), [-3.0, 0.0])
    with pytest.raises(ValueError):
        Derived(Constant(1.0), 3)
    assert isinstance(dw, Waveform)
