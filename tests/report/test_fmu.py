"""`netsim fmu`: FMI 2.0 Model Exchange FMUs of linear netlists, checked by FMPy.

References and tolerances:

- FMPy validates each FMU (`fmpy.validation.validate_fmu`: no problem) and reads its
  modelDescription (`read_model_description`: the probes as outputs with their units, the
  states and derivatives, no event indicators, an input per `--input`).
- FMPy simulates it (`simulate_fmu`, CVode, relative tolerance 1e-10, output interval = the
  netlist's step); each output against `netsim run` (`netsim.simulate`: netsim's own exact
  integrator, an independent path from the state-space matrices the FMU is compiled from)
  at the same times: within `TOL` = 1e-6 of the output's peak (issue 17). Measured: the rail
  model (crank-slider, compiled exactly) 4.7e-9, the DC motor with its gear (electrical and
  rotational, two couplers) 1.4e-9, the RLC ladder's pulse train (its 12 corners as time
  events) 1.6e-8, the step of rc_step fed through an FMU input 1.0e-9; rail2dof_gravity
  (started from its static equilibrium) 1.8e-8, rail4dof_mech (a delayed crank-slider)
  1.6e-8, quarter_car 8.2e-9, thermal_ladder (two sources) 1.1e-7, base_step (a displacement
  step: its velocity's impulse ΔY·δ makes the states jump by B·ΔY at that event) 1.4e-8; a
  shape the C writer does not know, sampled as a PWL of 90 412 points at rtol 1e-9, 6.1e-9;
  rail2dof_tf (no transient: from rest, no default experiment) 9.4e-9; loudspeaker (v(plus)
  follows di/dt: the FMU's input is the current's derivative, compiled, the current a
  state) 1.8e-8.
- `--input`: FMPy's `input=` array equal to the netlist's own waveform (a step: FMPy holds
  an input between communication points in Model Exchange, so a piecewise-constant input
  is fed exactly; its jump is an input event) gives the same outputs as `netsim run`.
- The C waveforms against netsim's Python ones (`netsim.model.waveforms`), compiled into a
  small program: every shape, at its corners and between, orders 0..3, within 4 ulps of the
  value's size (the same float expressions: measured 0 for most, 1 ulp for the crank-slider's
  jets).
- Bad input (a law, a stop, an improper output, the derivative of an impulse, no compiler,
  a compiler that fails): exit 2, the message at the netlist, and no file written.

The tests that build an FMU are skipped only when there is no C compiler (cc) on the PATH;
the refusals and the missing or failing compiler run everywhere.
"""
from __future__ import annotations

import math
import shutil
import subprocess
import zipfile

import fmpy            # in the test extras (pip install -e '.[test]')
import numpy as np
import pytest

from conftest import EXAMPLES, NETLISTS, run

needs_cc = pytest.mark.skipif(shutil.which("cc") is None,
                              reason="no C compiler (cc) on the PATH: an FMU cannot be built")

TOL = 1e-6          # of each output's peak (issue 17)
RAIL = NETLISTS / "rail2dof_mech.yaml"
MOTOR = EXAMPLES / "dc_motor_gear.yaml"
LADDER = EXAMPLES / "rlc_ladder.yaml"
RC = EXAMPLES / "rc_step.yaml"


def build(netlist, path, *extra):
    """`netsim fmu NETLIST -o PATH EXTRA...` in-process; the FMU's path."""
    status, out, err = run(["fmu", netlist, "-o", path, *extra])
    assert status == 0, err
    assert f"wrote {path}" in err
    return path


def simulate_fmu(path, net, **kw):
    """FMPy's CVode run of an FMU over the netlist's transient, at its step."""
    tr = net.analyses["transient"]
    return fmpy.simulate_fmu(str(path), solver="CVode", relative_tolerance=1e-10,
                             output_interval=tr.step, stop_time=tr.stop, record_events=False,
                             **kw)


def worst(fmu_res, ref, outputs) -> dict:
    """Each output's largest difference from netsim's at netsim's times, over its peak."""
    assert np.allclose(fmu_res["time"], ref.t, rtol=0, atol=1e-9 * ref.t[-1])
    out = {}
    for p in outputs:
        b = np.asarray(ref[p])
        out[p] = float(np.abs(fmu_res[p] - b).max() / np.abs(b).max())
    return out


@pytest.fixture(scope="module")
def rail_fmu(tmp_path_factory):
    return build(RAIL, tmp_path_factory.mktemp("fmu") / "rail.fmu")


@needs_cc
def test_rail_fmu_is_valid(rail_fmu):
    """FMPy finds nothing wrong; the probes are the outputs, with netsim's names and units."""
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu

    import netsim

    assert validate_fmu(str(rail_fmu)) == []
    md = read_model_description(str(rail_fmu))
    net = netsim.load(RAIL)
    assert md.fmiVersion == "2.0" and md.modelExchange is not None and md.coSimulation is None
    assert md.modelExchange.modelIdentifier == "rail2dof_mech"
    assert md.numberOfEventIndicators == 0 and md.numberOfContinuousStates == 7
    outs = {v.name: v for v in md.modelVariables if v.causality == "output"}
    assert list(outs) == [p.text for p in net.probes]
    assert outs["v(body)"].unit == "m/s" and outs["f(Y)"].unit == "N"
    assert outs["a(body)"].unit == "m/s^2" and outs["x(rail)"].unit == "m"
    assert not [v for v in md.modelVariables if v.causality == "input"]
    assert len(md.derivatives) == 7 and len(md.outputs) == 9
    with zipfile.ZipFile(rail_fmu) as z:
        names = set(z.namelist())
    assert {"modelDescription.xml", "binaries/linux64/rail2dof_mech.so",
            "sources/rail2dof_mech.c", "sources/fmi2Functions.h"} <= names


@needs_cc
def test_rail_fmu_equals_netsim_run(rail_fmu):
    """The crank-slider-driven rail model: FMPy's run of the FMU equals netsim run."""
    import netsim

    net = netsim.load(RAIL)
    errs = worst(simulate_fmu(rail_fmu, net), netsim.simulate(net), [p.text for p in net.probes])
    assert max(errs.values()) < TOL, errs


@needs_cc
def test_dc_motor_fmu_equals_netsim_run(tmp_path):
    """Multi-domain: the DC motor (an electrical-rotational coupler) and its gear."""
    import netsim

    path = build(MOTOR, tmp_path / "motor.fmu")
    net = netsim.load(MOTOR)
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(path)) == []
    errs = worst(simulate_fmu(path, net), netsim.simulate(net), [p.text for p in net.probes])
    assert max(errs.values()) < TOL, errs


@needs_cc
@pytest.mark.parametrize("netlist", [
    EXAMPLES / "rail2dof_gravity.yaml",     # initial: equilibrium (the weights at rest)
    EXAMPLES / "rail4dof_mech.yaml",        # a delayed crank-slider, 12 states
    EXAMPLES / "quarter_car.yaml",          # a PWL bump's velocity, its corners as events
    EXAMPLES / "thermal_ladder.yaml",       # two sources
    EXAMPLES / "base_step.yaml",            # a displacement step: the states jump by B·ΔY
    EXAMPLES / "loudspeaker.yaml",          # v(plus) follows di/dt: the input is d/dt i(amp)
], ids=lambda p: p.stem)
def test_more_examples_equal_netsim_run(tmp_path, netlist):
    import netsim

    path = build(netlist, tmp_path / "m.fmu")
    net = netsim.load(netlist)
    errs = worst(simulate_fmu(path, net), netsim.simulate(net), [p.text for p in net.probes])
    assert max(errs.values()) < TOL, errs


@needs_cc
def test_a_netlist_without_transient(tmp_path):
    """rail2dof_tf has only frequency analyses: its FMU starts from rest, has no default
    stop, and equals netsim run of the same netlist given a transient."""
    from fmpy import read_model_description

    import netsim

    src = EXAMPLES / "rail2dof_tf.yaml"
    path = build(src, tmp_path / "tf.fmu")
    md = read_model_description(str(path))
    assert md.defaultExperiment.stopTime is None and md.defaultExperiment.tolerance is None
    text = src.read_text().replace("analyses:\n", "analyses:\n  transient: {stop: 3 s, step: 1 ms,"
                                   " rtol: 1e-10}\n", 1)
    net = netsim.loads(text, file=str(tmp_path / "tf.yaml"))
    assert "transient" in net.analyses
    errs = worst(simulate_fmu(path, net), netsim.simulate(net), [p.text for p in net.probes])
    assert max(errs.values()) < TOL, errs


@needs_cc
def test_pulse_train_corners_are_time_events(tmp_path):
    """The RLC ladder's periodic pulse: its corners are the FMU's time events, and the run
    equals netsim's."""
    import netsim
    from netsim.report.fmu import fmu_spec

    net = netsim.load(LADDER)
    spec = fmu_spec(net)
    tr = net.analyses["transient"]
    wave = net.elements["V1"].waveform
    assert spec.events.tolist() == [b for b in wave.breakpoints(tr.stop) if b < tr.stop]
    assert len(spec.events) == 12
    path = build(LADDER, tmp_path / "ladder.fmu")
    errs = worst(simulate_fmu(path, net), netsim.simulate(net), [p.text for p in net.probes])
    assert max(errs.values()) < TOL, errs


@needs_cc
def test_external_input_fed_by_fmpy(tmp_path):
    """--input V1: the step becomes an FMU input; FMPy's input array equal to the netlist's
    waveform (5 V from t0 = 1 ms) gives netsim run's outputs."""
    from fmpy import read_model_description

    import netsim

    path = build(RC, tmp_path / "rc.fmu", "--input", "V1")
    md = read_model_description(str(path))
    ins = [v for v in md.modelVariables if v.causality == "input"]
    assert [(v.name, v.unit, float(v.start)) for v in ins] == [("V1", "V", 0.0)]
    net = netsim.load(RC)
    tr = net.analyses["transient"]
    sig = np.array([(0.0, 0.0), (1e-3, 0.0), (1e-3, 5.0), (tr.stop, 5.0)],
                   dtype=[("time", float), ("V1", float)])
    errs = worst(simulate_fmu(path, net, input=sig), netsim.simulate(net),
                 [p.text for p in net.probes])
    assert max(errs.values()) < TOL, errs
    # without it the input holds its start value (0 V): the capacitor stays empty
    idle = simulate_fmu(path, net)
    assert np.abs(idle["v(out)"]).max() == 0.0


@needs_cc
def test_external_input_multi_domain(tmp_path):
    """The DC motor with its supply as the FMU input (12 V throughout, as the netlist's step
    at 0): the same as netsim run."""
    import netsim

    path = build(MOTOR, tmp_path / "motor_in.fmu", "--input", "Vs")
    net = netsim.load(MOTOR)
    tr = net.analyses["transient"]
    sig = np.array([(0.0, 12.0), (tr.stop, 12.0)], dtype=[("time", float), ("Vs", float)])
    errs = worst(simulate_fmu(path, net, input=sig), netsim.simulate(net),
                 [p.text for p in net.probes])
    assert max(errs.values()) < TOL, errs


def _instance(path, tmp_path):
    """An instantiated FMPy FMU2Model of an FMU, with its variables' value references."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Model

    md = read_model_description(str(path))
    fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(str(path), str(tmp_path / "x")),
                    modelIdentifier=md.modelExchange.modelIdentifier, instanceName="t")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


@needs_cc
def test_events_choose_the_pieces(tmp_path):
    """The FMI event protocol, step by step (FMPy's low-level API): the step of rc_step at
    t0 = 1 ms is the next event time; before the event is handled the old piece goes on (a
    solver's step past t0 sees 0 V), after it the new one (5 V); the states do not jump."""
    fmu, vr = _instance(build(RC, tmp_path / "rc.fmu"), tmp_path)
    info = fmu.newDiscreteStates()
    assert info[4] and info[5] == 1e-3          # nextEventTimeDefined, nextEventTime
    fmu.enterContinuousTimeMode()
    for t in (0.5e-3, 1e-3, 1.5e-3):            # past t0, the event not yet handled
        fmu.setTime(t)
        assert fmu.getReal([vr["v(in)"]]) == [0.0]
    fmu.setTime(1e-3)
    fmu.enterEventMode()
    info = fmu.newDiscreteStates()
    assert not info[4] and not info[3]           # no next event; states unchanged
    fmu.enterContinuousTimeMode()
    assert fmu.getReal([vr["v(in)"]]) == [5.0]
    fmu.setTime(1.5e-3)
    assert fmu.getReal([vr["v(in)"], vr["i(R1)"]]) == [5.0, 5e-3]   # v(out) still 0: 5 V/1 kΩ
    fmu.terminate()
    fmu.freeInstance()


@needs_cc
def test_a_displacement_jump_makes_the_states_jump(tmp_path):
    """base_step: at its step (0.2 s) the states jump by B·ΔY: the base moves by Y at once,
    the mass does not, and the damper's impulse b·Y sets it moving at b·Y/m = 0.04 m/s
    (netsim's value just after the step)."""
    import netsim

    fmu, vr = _instance(build(EXAMPLES / "base_step.yaml", tmp_path / "bs.fmu"), tmp_path)
    info = fmu.newDiscreteStates()
    assert info[5] == 0.2
    fmu.enterContinuousTimeMode()
    fmu.setTime(0.2)
    before = fmu.getReal([vr["x(mass)"], vr["v(mass)"], vr["x(base)"]])
    fmu.enterEventMode()
    info = fmu.newDiscreteStates()
    assert info[3]                               # valuesOfContinuousStatesChanged
    after = fmu.getReal([vr["x(mass)"], vr["v(mass)"], vr["x(base)"]])
    ref = netsim.simulate(netsim.load(EXAMPLES / "base_step.yaml"))
    k = int(np.argmin(np.abs(ref.t - 0.2)))
    assert before == [0.0, 0.0, 0.0]
    assert after[0] == pytest.approx(0.0, abs=1e-15)
    assert after[2] == pytest.approx(0.01, rel=1e-14)               # x(base) = Y
    assert after[1] == pytest.approx(ref["v(mass)"][k], rel=1e-12)  # b·Y/m = 0.04 m/s
    fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize("netlist, where, what", [
    (EXAMPLES / "duffing.yaml", "duffing.yaml:44:", "K has a nonlinear law"),
    (EXAMPLES / "bump_stop.yaml", "bump_stop.yaml:46:", "S is a switched element"),
])
def test_bad_netlists_exit_2_at_the_netlist(tmp_path, netlist, where, what):
    out = tmp_path / "bad.fmu"
    status, _, err = run(["fmu", netlist, "-o", out])
    assert status == 2
    assert where in err and "error: fmu:" in err and what in err, err
    assert "Traceback" not in err
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_an_output_of_an_input_rate_needs_a_smooth_compiled_drive(tmp_path):
    """loudspeaker's v(plus) follows d/dt i(amp): refused when amp is an FMU input (the FMU
    would need its derivative) or when its waveform jumps (the chain state i(amp) would)."""
    src = EXAMPLES / "loudspeaker.yaml"
    status, _, err = run(["fmu", src, "-o", tmp_path / "a.fmu", "--input", "amp"])
    assert status == 2 and "loudspeaker.yaml:" in err and "v(plus) follows the time" \
        " derivative of the input i(amp)" in err and "no --input" in err, err
    text = src.read_text().replace("waveform: {shape: sine, amplitude: I, frequency: ws}}",
                                   "waveform: {shape: step, value: I, at: 1 ms}}")
    assert "shape: step" in text
    (tmp_path / "ls.yaml").write_text(text)
    status, _, err = run(["fmu", tmp_path / "ls.yaml", "-o", tmp_path / "b.fmu"])
    assert status == 2 and "v(plus) follows the time derivative" in err, err
    assert list(tmp_path.glob("*.fmu")) == []


def test_derivative_of_an_impulse_is_refused(tmp_path):
    """A displacement source driven by a step's derivative: its velocity carries δ', which
    a state-space form cannot take (exit 2 at the source)."""
    text = (EXAMPLES / "base_step.yaml").read_text().replace(
        "waveform: {shape: step, value: Y, at: 0.2 s}}",
        "waveform: {shape: step, value: 10 mm*s, at: 0.2 s, derivative: 1}}")
    assert "derivative: 1" in text
    (tmp_path / "bs.yaml").write_text(text)
    status, _, err = run(["fmu", tmp_path / "bs.yaml", "-o", tmp_path / "bs.fmu"])
    assert status == 2 and "bs.yaml:31:3: error: fmu: the drive of Yb carries the derivative" \
        " of a Dirac impulse at t = 0.2 s" in err, err
    assert not (tmp_path / "bs.fmu").exists()


def test_unknown_input_source(tmp_path):
    status, _, err = run(["fmu", RAIL, "-o", tmp_path / "x.fmu", "--input", "Q"])
    assert status == 2 and "input 'Q' is not an element; sources: Y" in err


def test_no_compiler_and_failing_compiler_leave_no_file(tmp_path):
    out = tmp_path / "out" / "m.fmu"
    status, _, err = run(["fmu", RC, "-o", out, "--cc", str(tmp_path / "no-such-cc")])
    assert status == 2 and "is not found" in err and "install a C compiler" in err
    bad = tmp_path / "badcc"
    bad.write_text("#!/bin/sh\necho 'badcc: error: broken on purpose' >&2\nexit 1\n")
    bad.chmod(0o755)
    status, _, err = run(["fmu", RC, "-o", out, "--cc", bad])
    assert status == 2 and "compiling the FMU's C failed" in err and "broken on purpose" in err
    assert not out.parent.exists() or list(out.parent.iterdir()) == []


class _Bump:
    """A shape netsim's C writer has no case for: 0 until t1, 2.5 V (1 − cos(ω(t − t1)))
    until t2 (ω = 2π·300/s), then held; t1 and t2 are its breakpoints (time events), and
    between them the sampled PWL's own corners are not events."""

    t1, t2, w = 1e-3, 4.5e-3, 2 * math.pi * 300.0

    @classmethod
    def make(cls):
        from netsim.model.waveforms import Waveform

        class Bump(Waveform):
            def _eval(self, t, order, left):
                after = (t > cls.t2) if left else (t >= cls.t2)
                tau = np.where(after, cls.t2, t) - cls.t1
                on = (t > cls.t1) if left else (t >= cls.t1)
                if order == 0:
                    v = 2.5 * (1.0 - np.cos(cls.w * tau))
                else:
                    v = -2.5 * cls.w ** order * np.cos(cls.w * tau + order * math.pi / 2)
                    v = np.where(after, 0.0, v)
                return np.where(on, v, 0.0)

            def breakpoints(self, t_stop):
                return [b for b in (cls.t1, cls.t2) if 0.0 < b <= t_stop]

        return Bump()


@needs_cc
def test_sampled_waveform_fallback(tmp_path):
    """A shape the C generator does not know is sampled to a PWL within rtol × peak (a note
    says so), its breakpoints still events, and the FMU still equals netsim run."""
    import netsim
    from netsim.report.fmu import build_fmu

    net = netsim.load(RC)
    net.elements["V1"].waveform = _Bump.make()
    res = build_fmu(net, str(tmp_path / "s.fmu"))
    assert len(res.spec.notes) == 1 and "sampled as a PWL of" in res.spec.notes[0]
    assert "rtol 1e-09" in res.spec.notes[0]
    assert res.spec.events.tolist() == [_Bump.t1, _Bump.t2]
    with zipfile.ZipFile(res.path) as z:
        assert "sampled as a PWL" in z.read("sources/rc_step.c").decode()
    errs = worst(simulate_fmu(res.path, net), netsim.simulate(net), [p.text for p in net.probes])
    assert max(errs.values()) < TOL, errs


# ------------------------------------------------------------ the C waveforms themselves

def _c_values(waves, times, tmp_path):
    """Each (waveform, order) evaluated by its generated C at `times` (ts = t: the piece at t)."""
    from netsim.report.fmu_waves import CWaves

    cw = CWaves(1.0, 1e-9)
    names = [cw.input_function(j, w, q, f"w{j}") for j, (w, q) in enumerate(waves)]
    calls = "\n".join(f'        printf(" %.17g", {n}(t, t));' for n in names)
    prog = ("#include <math.h>\n#include <stdio.h>\n" + cw.text() +
            "\nint main(void) {\n    double t;\n    while (scanf(\"%lf\", &t) == 1) {\n"
            f"{calls}\n        printf(\"\\n\");\n    }}\n    return 0;\n}}\n")
    src, exe = tmp_path / "w.c", tmp_path / "w"
    src.write_text(prog)
    subprocess.run(["cc", "-O2", "-std=c99", "-ffp-contract=off", "-o", str(exe), str(src), "-lm"],
                   check=True)
    done = subprocess.run([str(exe)], input="\n".join(repr(float(t)) for t in times),
                          capture_output=True, text=True, check=True)
    return np.array([[float(x) for x in line.split()] for line in done.stdout.splitlines()])


@needs_cc
def test_c_waveforms_equal_netsim_waveforms(tmp_path):
    from netsim.model import waveforms as wf
    from netsim.model.delayed import Delayed

    crank = wf.CrankSlider(0.025, 0.084, 7.749261878854822, 0.3)
    pulse = wf.Pulse(low=-1.0, high=2.0, delay=0.05, rise=0.01, fall=0.02, width=0.03, period=0.1)
    sharp = wf.Pulse(low=0.0, high=1.0, delay=0.1, rise=0.0, fall=0.0, width=0.2)
    pwl = wf.PWL([0.0, 0.1, 0.1, 0.4, 0.7], [0.0, 1.0, 3.0, -2.0, 0.5])
    waves = [(wf.Constant(3.5), 0), (wf.Step(2.0, at=0.25, initial=-1.0), 0),
             (wf.Sine(1.5, 3.0, phase=0.4, offset=0.2, delay=0.1), 0),
             (wf.Sine(1.5, 3.0, phase=0.4, offset=0.2, delay=0.1), 2),
             (pulse, 0), (pulse, 1), (sharp, 0), (pwl, 0), (pwl, 1),
             (crank, 0), (crank, 1), (crank, 2), (crank, 3),
             (wf.Derived(crank, 1, 2.5), 0), (wf.Derived(pwl, 1), 0),
             (Delayed(crank, 0.2), 0), (Delayed(crank, 0.2), 1), (Delayed(pwl, 0.15), 0)]
    corners = sorted({b for w, _ in waves for b in w.breakpoints(1.0)})
    times = np.unique(np.concatenate([np.linspace(0.0, 1.0, 401), corners,
                                      np.nextafter(corners, -np.inf)]))
    got = _c_values(waves, times, tmp_path)
    for j, (w, q) in enumerate(waves):
        want = np.asarray(w(times, q), float)
        size = max(np.abs(want).max(), 1e-300)
        err = np.abs(got[:, j] - want).max()
        assert err <= 4 * np.spacing(size), (j, w, q, err)
