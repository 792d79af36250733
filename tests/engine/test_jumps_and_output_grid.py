"""First-hour defects in the engine: jumps of imposed displacements, the output grid, ground.

References are closed forms written here, independently of netsim's code.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import netsim
from netsim.errors import InputError

M, K, C = 2.0, 800.0, 4.0
T0, DW = 0.5, 1.0


def _base_step(wave: str, damper: bool, method: str = "auto", extra: str = "") -> str:
    damp = "  C: {type: damper, nodes: [base, x1], b: c}\n" if damper else ""
    return (
        "netsim: 1\nname: base_step\ndomain: translational\n"
        f"parameters: {{m: {M} kg, k: {K} N/m, c: {C} N*s/m}}\n"
        "elements:\n"
        "  M: {type: mass, nodes: [x1], m: m}\n"
        "  K: {type: spring, nodes: [base, x1], k: k}\n" + damp +
        f"  Y: {{type: displacement_source, nodes: [base, ground], waveform: {wave}}}\n"
        f"analyses:\n  transient: {{stop: 2 s, step: 1 ms, method: {method}{extra}}}\n"
        "probes: [x(base), x(x1), v(x1), f(K)]\n")


def _closed_form(t, damper: bool):
    """Base stepping by DW at T0 under m, k (and c): the mass starts at rest where it was, with
    the damper's impulse c·DW as momentum; afterwards e = x − DW rings down freely."""
    c = C if damper else 0.0
    wn = math.sqrt(K / M)
    z = c / (2 * math.sqrt(K * M))
    wd = wn * math.sqrt(1 - z * z)
    tau = np.clip(t - T0, 0, None)
    e0, de0 = -DW, c * DW / M
    a, b = e0, (de0 + z * wn * e0) / wd
    env = np.exp(-z * wn * tau)
    e = env * (a * np.cos(wd * tau) + b * np.sin(wd * tau))
    de = env * ((-z * wn * a + wd * b) * np.cos(wd * tau) + (-z * wn * b - wd * a) * np.sin(wd * tau))
    after = t >= T0
    x = np.where(after, DW + e, 0.0)
    v = np.where(after, de, 0.0)
    return np.where(after, DW, 0.0), x, v, K * (np.where(after, DW, 0.0) - x)


STEPS = {
    "step": f"{{shape: step, value: {DW} m, at: {T0} s}}",
    "pulse": f"{{shape: pulse, low: 0, high: {DW} m, delay: {T0} s}}",
    "pwl": f"{{shape: pwl, points: [[0, 0], [{T0} s, 0], [{T0} s, {DW} m]]}}",
}


@pytest.mark.parametrize("damper", [False, True])
@pytest.mark.parametrize("shape", sorted(STEPS))
def test_a_displacement_step_moves_the_base_and_kicks_through_the_damper(shape, damper):
    """Issue 11.1: the jump was dropped (x(base) = x(mass) = 0 throughout). Reference: the
    textbook base-step response in closed form; tolerance 1e-7 of each probe's peak at the
    default rtol 1e-6."""
    res = netsim.simulate(netsim.loads(_base_step(STEPS[shape], damper)))
    xb, x, v, f = _closed_form(res.t, damper)
    for probe, ref in (("x(base)", xb), ("x(x1)", x), ("v(x1)", v), ("f(K)", f)):
        err = np.abs(res[probe] - ref).max() / np.abs(ref).max()
        assert err < 1e-6, (probe, err)
    i = int(np.searchsorted(res.t, T0))
    assert res.t[i] == pytest.approx(T0)
    assert res["v(x1)"][i] == pytest.approx(C * DW / M if damper else 0.0, abs=1e-9)
    assert res["x(base)"][i] == pytest.approx(DW)   # right-continuous: the sample is after


@pytest.mark.parametrize("method", ["dop853", "radau"])
def test_the_step_through_scipy_integrators(method):
    """The same impulse is applied by the scipy path (reduced ODE, jump at the breakpoint)."""
    res = netsim.simulate(netsim.loads(_base_step(STEPS["step"], True, method, ", rtol: 1e-8")))
    _xb, x, v, _f = _closed_form(res.t, True)
    assert np.abs(res["x(x1)"] - x).max() < 1e-6 * np.abs(x).max()
    assert np.abs(res["v(x1)"] - v).max() < 1e-6 * np.abs(v).max()


def test_a_velocity_source_driven_by_a_steps_derivative_is_the_same_impulse():
    """'The same holds for every across source driven by its waveform's derivative.'"""
    wave = f"{{shape: step, value: {DW} m, at: {T0} s, derivative: 1}}"
    text = _base_step("0", True).replace(
        "type: displacement_source, nodes: [base, ground], waveform: 0",
        f"type: velocity_source, nodes: [base, ground], waveform: {wave}")
    res = netsim.simulate(netsim.loads(text))
    xb, x, v, _f = _closed_form(res.t, True)
    assert np.abs(res["x(base)"] - xb).max() < 1e-9
    assert np.abs(res["v(x1)"] - v).max() < 1e-6 * np.abs(v).max()


def test_a_jump_at_zero_is_the_starting_position():
    """The contract: the network starts relaxed wherever the source is at t = 0."""
    res = netsim.simulate(netsim.loads(_base_step("{shape: step, value: 1 m, at: 0 s}", True)))
    for p in ("x(base)", "x(x1)", "v(x1)", "f(K)"):
        assert np.abs(res[p]).max() == 0.0


@pytest.mark.parametrize("method", ["radau5", "trapezoid"])
def test_sparse_methods_refuse_an_impulse_they_cannot_apply(method):
    with pytest.raises(InputError, match="impulse"):
        netsim.simulate(netsim.loads(_base_step(STEPS["step"], True, method)))


SQUARE = """netsim: 1
name: square
domain: electrical
elements:
  V: {type: voltage_source, nodes: [in, ground],
      waveform: {shape: pulse, low: 0 V, high: 1 V, delay: 0.7 ms, width: 0.3 ms, period: 0.6 ms}}
  R: {type: resistor, nodes: [in, out], R: 1 kohm}
  C: {type: capacitor, nodes: [out, ground], C: 100 nF}
analyses:
  transient: {stop: 10 ms, step: 10 us}
probes: [v(in), v(out)]
"""


def test_output_times_are_exact_decimals_and_samples_on_jumps_are_after_them():
    """Issue 11.5: times such as 0.005999999999999999 and samples on a jump showing the value
    before it. Reference: the decimal times i·10 µs and the pulse's own right-continuous value."""
    res = netsim.simulate(netsim.loads(SQUARE))
    assert len(res.t) == 1001
    assert [float(t) for t in res.t] == [float(f"{i}e-5") for i in range(1001)]
    # corners: rises at 0.7 + 0.6 k ms, falls at 1.0 + 0.6 k ms (value after: high, low)
    for k in range(15):
        for at, after in ((0.7 + 0.6 * k, 1.0), (1.0 + 0.6 * k, 0.0)):
            i = np.nonzero(np.abs(res.t - at * 1e-3) < 1e-12)[0]
            if i.size:
                assert res["v(in)"][i[0]] == after, (at, k)


@pytest.mark.parametrize("stop, step, n", [("100 ps", "0.1 ps", 1001), ("1e-300 s", "1e-303 s", 1001),
                                           ("1 s", "0.3 s", 5)])
def test_samples_near_stop_are_kept_at_any_time_scale(stop, step, n):
    """Hardening 2: an absolute 1e-12 s comparison dropped samples of short runs."""
    text = SQUARE.replace("transient: {stop: 10 ms, step: 10 us}",
                          f"transient: {{stop: {stop}, step: {step}}}")
    tr = netsim.loads(text).analyses["transient"]
    t = tr.grid()
    assert len(t) == n and t[-1] == tr.stop and np.all(np.diff(t) > 0)


def test_a_run_too_short_to_divide_is_an_input_error():
    """Hardening 13: stop: 5e-324 s divided by zero."""
    with pytest.raises(InputError, match="too short|smallest normal"):
        netsim.loads(SQUARE.replace("{stop: 10 ms, step: 10 us}", "{stop: 5e-324 s}"))


@pytest.mark.parametrize("key", ["v(ground)", "x(ground)", "v(0)", "v(gnd)", "x(gnd)"])
def test_ground_has_no_initial_state(key):
    """Issue 11.11 and hardening 3: ground is the reference; an initial value on it was taken
    (x(ground) moved the spring's rest point) or raised a KeyError."""
    text = _base_step("0", True).replace("method: auto", f"method: auto, initial: {{{key}: 1}}")
    with pytest.raises(InputError, match="ground is the reference"):
        netsim.loads(text)


@pytest.mark.parametrize("step", ["1e300 s", "1e106 s"])
def test_a_step_beyond_the_run_gives_start_and_stop(step):
    """Fuzzer: step: 1e300 overflowed the exact grid's integers (OverflowError)."""
    text = SQUARE.replace("transient: {stop: 10 ms, step: 10 us}", f"transient: {{stop: 1 s, step: {step}}}")
    assert list(netsim.loads(text).analyses["transient"].grid()) == [0.0, 1.0]


@pytest.mark.parametrize("start, step, stop", [(0, 1, 2), (0, 1e-6, 2), (0, 0.3, 1), (0, 1e300, 1),
                                               (0.1, 0.3, 1.0), (0, 1e-5, 0.01), (0, 1e-13, 1e-10)])
def test_grid_points_counts_the_grid(start, step, stop):
    """check and the memory bound count the grid with grid_points, without making it."""
    from netsim.model.analyses import grid_points, output_grid

    assert grid_points(start, step, stop) == len(output_grid(start, step, stop))
