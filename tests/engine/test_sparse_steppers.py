"""The sparse steppers for large index-1 networks (radau5: Radau IIA of order 5, and the
adaptive trapezoid) against the exact dense engine and closed forms.

Reference: netsim's dense path (exact DAE->ODE reduction, DOP853 at rtol 1e-10), itself
checked against closed forms and solve_ivp in test_closed_forms.py, test_sign_conventions.py, test_reduction_closed_forms.py and test_rail2dof.py.
Tolerance: every probe within 5 × rtol × its peak at rtol 1e-4 ("of the order of rtol").
"""
import copy

import numpy as np
import pytest

import netsim
from netsim.engine.topology import index_one

CASES = ["netlists/rail2dof_mech.yaml", "netlists/examples/quarter_car.yaml",
         "netlists/examples/rc_step.yaml", "netlists/examples/rlc_series.yaml",
         "netlists/examples/rlc_ladder.yaml"]


@pytest.mark.parametrize("method", ["radau5", "trapezoid"])
@pytest.mark.parametrize("path", CASES)
def test_sparse_steppers_match_the_exact_engine(path, method):
    net = netsim.load(path)
    tr = net.analyses["transient"]
    tr.rtol = 1e-10
    ref = netsim.simulate(net)
    fast = copy.copy(tr)
    fast.method, fast.rtol = method, 1e-4
    res = netsim.simulate(net, analysis=fast)
    assert res.method.startswith(method)
    for p in ref.probes:
        peak = np.abs(ref[p]).max()
        assert np.abs(res[p] - ref[p]).max() <= 5 * 1e-4 * peak, p


@pytest.mark.parametrize("rtol", [1e-4, 1e-7])
def test_radau5_rc_step_against_the_closed_form(rtol):
    """Closed form: v_C = V (1 − e^(−(t−t0)/τ)) after the 5 V step at t0 = 1 ms, τ = 1 ms,
    i = (V/R) e^(−(t−t0)/τ). Tolerance: 3 × rtol × peak (5 V, 5 mA) on every sample."""
    net = netsim.load("netlists/examples/rc_step.yaml")
    tr = copy.copy(net.analyses["transient"])
    tr.method, tr.rtol = "radau5", rtol
    res = netsim.simulate(net, analysis=tr)
    t = res.t
    on = t >= 1e-3
    vc = np.where(on, 5.0 * (1 - np.exp(-(t - 1e-3) / 1e-3)), 0.0)
    i = np.where(on, 5e-3 * np.exp(-(t - 1e-3) / 1e-3), 0.0)
    assert np.abs(res["v(out)"] - vc).max() <= 3 * rtol * 5.0
    assert np.abs(res["i(R1)"] - i).max() <= 3 * rtol * 5e-3


def test_radau5_underdamped_rlc_against_the_closed_form():
    """A series RLC (R = 2 Ω, L = 1 mH, C = 10 µF: ω0 = 1e4 rad/s, ζ = 0.1) switched onto
    1 V at t = 0: v_C = 1 − e^(−ζω0 t)(cos ωd t + ζω0/ωd sin ωd t), over 40 periods.
    Tolerance: 1e-6 of the 2 V peak-to-peak scale at rtol 1e-6 (a wave-like, lightly
    damped case: the trapezoid's phase error would need far more steps)."""
    net = netsim.loads("""
netsim: 1
name: rlc
domain: electrical
elements:
  V1: {type: voltage_source, nodes: [in, 0], waveform: 1}
  R1: {type: resistor, nodes: [in, a], R: 2}
  L1: {type: inductor, nodes: [a, b], L: 1 mH}
  C1: {type: capacitor, nodes: [b, 0], C: 10 uF}
analyses:
  transient: {stop: 25 ms, step: 10 us, rtol: 1e-6, method: radau5}
probes: [v(b)]
""")
    res = netsim.simulate(net)
    assert res.method.startswith("radau5")
    w0, z = 1e4, 0.1
    wd = w0 * np.sqrt(1 - z * z)
    t = res.t
    vc = 1 - np.exp(-z * w0 * t) * (np.cos(wd * t) + z * w0 / wd * np.sin(wd * t))
    assert np.abs(res["v(b)"] - vc).max() <= 1e-6 * 2.0


@pytest.mark.parametrize("method", ["radau5", "trapezoid"])
def test_sample_on_a_jump_holds_the_value_after_it(method):
    net = netsim.load("netlists/examples/rc_step.yaml")
    tr = copy.copy(net.analyses["transient"])
    tr.method, tr.rtol = method, 1e-6
    res = netsim.simulate(net, analysis=tr)
    i = int(np.argmin(np.abs(res.t - 1e-3)))
    assert res["v(in)"][i] == pytest.approx(5.0) and res["v(in)"][i - 1] == 0.0
    assert res["i(R1)"][i] == pytest.approx(5e-3, rel=1e-6)


def test_index_detection():
    assert index_one(netsim.load("netlists/rail2dof_mech.yaml"))
    assert index_one(netsim.load("netlists/examples/rlc_ladder.yaml"))
    vmass = netsim.loads("""
netsim: 1
name: vmass
elements:
  M: {type: mass, nodes: [a], m: 1 kg}
  V: {type: velocity_source, nodes: [a, ground], waveform: 1}
""")
    assert not index_one(vmass)
    fspring = netsim.loads("""
netsim: 1
name: fspring
elements:
  M: {type: mass, nodes: [a], m: 1 kg}
  K: {type: spring, nodes: [a, j], k: 10 N/m}
  F: {type: force_source, nodes: [ground, j], waveform: 1}
""")
    assert not index_one(fspring)
    with pytest.raises(netsim.InputError):
        tr = netsim.model.analyses.Transient(1.0, 0.01, method="trapezoid")
        netsim.simulate(vmass, analysis=tr)


@pytest.mark.parametrize("method", ["dop853", "radau"])
def test_ode_solvers_agree_with_the_exponential_integrator(method):
    """`auto` integrates small networks exponentially (exact but for the forcing's Gauss
    interpolation); scipy's DOP853 and Radau on the same reduced ODE are the reference.
    Tolerance: 1e-7 of each probe's peak at rtol 1e-9."""
    net = netsim.load("netlists/rail2dof_mech.yaml")
    ref = netsim.simulate(net)
    assert ref.method == "exponential"
    tr = copy.copy(net.analyses["transient"])
    tr.method = method
    res = netsim.simulate(net, analysis=tr)
    for p in ref.probes:
        assert np.abs(res[p] - ref[p]).max() <= 1e-7 * np.abs(ref[p]).max(), p


def _chain(n, rtol, method):
    lines = ["netsim: 1", f"name: chain{n}", "domain: translational", "elements:",
             "  V1: {type: velocity_source, nodes: [base, ground], waveform: {shape: sine, "
             "amplitude: 1, frequency: 50}}"]
    prev = "base"
    for k in range(1, n + 1):
        lines += [f"  K{k}: {{type: spring, nodes: [{prev}, m{k}], k: 1e6}}",
                  f"  B{k}: {{type: damper, nodes: [{prev}, m{k}], b: 50}}",
                  f"  M{k}: {{type: mass, nodes: [m{k}], m: 1}}"]
        prev = f"m{k}"
    lines += ["analyses:", f"  transient: {{stop: 0.3, step: 1e-4, rtol: {rtol}, method: {method}}}",
              f"probes: [v(m1), v(m{n // 2}), v(m{n}), f(K{n})]"]
    return netsim.loads("\n".join(lines))


@pytest.mark.parametrize("rtol", [1e-3, 1e-5])
def test_auto_picks_radau5_on_a_long_chain_and_keeps_each_probes_promise(rtol):
    """A 250-mass chain (501 unknowns, so `auto` takes the sparse path): the wave from the
    driven end reaches the far end after 0.25 s, so errors made anywhere on the way arrive
    at the far probes. Reference: the exact dense engine (DOP853 on the reduced ODE at
    rtol 1e-10). Tolerance: each probe within 3 × rtol × its own peak."""
    ref = netsim.simulate(_chain(250, 1e-10, "dop853"))
    res = netsim.simulate(_chain(250, rtol, "auto"))
    assert res.method.startswith("radau5")
    for p in ref.probes:
        peak = np.abs(ref[p]).max()
        assert np.abs(res[p] - ref[p]).max() <= 3 * rtol * peak, p


def test_run_json_says_which_method_ran(tmp_path, capsys):
    """`netsim run --json` names the integrator (the issue's "say in --json which method ran")."""
    import json

    from netsim.cli.main import main

    src = tmp_path / "rc.yaml"
    text = "\n".join(["netsim: 1", "name: rc", "domain: electrical", "elements:",
                      "  V1: {type: voltage_source, nodes: [in, 0], waveform: 1}",
                      "  R1: {type: resistor, nodes: [in, out], R: 1 kohm}",
                      "  C1: {type: capacitor, nodes: [out, 0], C: 1 uF}",
                      "analyses:", "  transient: {stop: 5 ms, step: 10 us, method: radau5}"])
    src.write_text(text)
    assert main(["run", str(src), "--json", "--out", str(tmp_path)]) == 0
    entry = json.loads(capsys.readouterr().out)["analyses"]["transient"]
    assert entry["method"].startswith("radau5") and entry["seconds"] >= 0
