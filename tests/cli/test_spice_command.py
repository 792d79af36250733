"""`netsim spice NETLIST [-o DECK] [--analogy A] [--scale S]`: the deck on stdout or written
atomically, the analog of a mechanical or multi-domain netlist, input errors as exit 2.

Reference for the one run here: the closed form of rc_step, v(out) = 5(1 − e^(−(t − 1 ms)/1 ms)),
against ngspice running the written deck (tolerance 2e-7 of peak: ngspice's own error at the
deck's TMAX and the jump's 0.2 ns ramp, measured 1.0e-7 in tests/report/test_spice_deck.py)."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import netsim
from conftest import EXAMPLES, NETLISTS, run, run_netsim
from netsim.report.spice import deck, electrical

NGSPICE = shutil.which("ngspice")
RC = EXAMPLES / "rc_step.yaml"


def test_stdout_is_the_writer_deck():
    """Without -o the deck goes to stdout, exactly `deck(net)`; nothing on stderr."""
    status, out, err = run(["spice", RC])
    assert status == 0 and err == ""
    assert out == deck(netsim.load(str(RC)))
    assert out.startswith("* rc_step: ") and out.endswith(".end\n")
    assert "V1 in 0 PWL(" in out and "C1 out 0 1e-06" in out and "wrdata rc_step_tran.txt" in out


def test_set_overrides_a_parameter():
    status, out, _ = run(["spice", RC, "--set", "R=2 kohm"])
    assert status == 0 and "R1 in out 2000.0" in out.splitlines()


@pytest.mark.skipif(NGSPICE is None, reason="ngspice is not installed")
def test_output_file_runs_in_ngspice(tmp_path):
    """-o writes the deck (its wrdata file named after it) and says so on stderr; ngspice runs
    it to the closed form within 2e-7 of peak."""
    target = tmp_path / "rc.cir"
    status, out, err = run(["spice", RC, "-o", target])
    assert status == 0 and out == "" and f"wrote {target}" in err
    text = target.read_text()
    assert "wrdata rc_tran.txt v(in) v(out) @r1[i]" in text
    proc = subprocess.run([NGSPICE, "-b", str(target)], capture_output=True, text=True,
                          timeout=120, cwd=tmp_path)
    assert proc.returncode in (0, 1) and "error" not in (proc.stdout + proc.stderr).lower()
    data = np.loadtxt(tmp_path / "rc_tran.txt", skiprows=1)
    t, v = data[:, 0], data[:, 2]
    ref = np.where(t >= 1e-3, 5.0 * (1 - np.exp(-(t - 1e-3) / 1e-3)), 0.0)
    assert np.abs(v - ref).max() / 5.0 < 2e-7


def test_mechanical_netlist_as_its_analogs():
    """rail2dof_mech: the mobility analog at S = 100 (C = m/S, L = S/k, R = S/b, the rail's
    velocity a sampled PWL, said in a comment), and the impedance analog; both are the decks
    of `netsim.dual`'s netlists."""
    mech = netsim.load(str(NETLISTS / "rail2dof_mech.yaml"))
    status, out, _ = run(["spice", NETLISTS / "rail2dof_mech.yaml", "--scale", "100"])
    assert status == 0
    lines = out.splitlines()
    assert f"C_M1 body 0 {0.794 / 100!r}" in lines and "L_K1 bogie body 0.25" in lines
    assert any(x.startswith("* V_Y: derivative 1 of crank_slider sampled as a PWL") for x in lines)
    assert out == deck(electrical(mech, "mobility", 100.0))
    status, imp, _ = run(["spice", NETLISTS / "rail2dof_mech.yaml", "--analogy", "impedance"])
    assert status == 0 and imp == deck(electrical(mech, "impedance", 1.0)) and imp != out


def test_multi_domain_netlist():
    """dc_motor_gear (electrical + rotational, a transformer for the motor, one for the gear):
    its mobility analog's deck has the E + F pair of each, behind a 0 V sense source."""
    status, out, _ = run(["spice", EXAMPLES / "dc_motor_gear.yaml"])
    assert status == 0
    lines = out.splitlines()
    for t in ("N_M", "N_G"):
        assert any(x.startswith(f"Vsense_{t}_a ") and x.endswith(" 0") for x in lines)
        assert any(x.startswith(f"E{t} ") for x in lines)
        assert any(x.startswith(f"F{t} ") and f" Vsense_{t}_a " in x for x in lines)


BAD = {
    "xcontrol.yaml": ("""\
netsim: 1
name: xcontrol
elements:
  V1: {type: voltage_source, nodes: [in, 0], waveform: {shape: step, value: 1 V}}
  R1: {type: resistor, nodes: [in, a], R: 1 kohm}
  C1: {type: capacitor, nodes: [a, 0], C: 1 uF}
  E1: {type: vcvs, nodes: [b, 0], control: x(a), gain: 3 1/s}
  R2: {type: resistor, nodes: [b, 0], R: 1 kohm}
analyses:
  transient: {stop: 1 ms, step: 10 us}
probes: [v(b)]
""", "xcontrol.yaml:7:44: error: "),
    "constdisp.yaml": ("""\
netsim: 1
name: constdisp
domain: translational
elements:
  Y: {type: displacement_source, nodes: [base, ground], waveform: 1 mm}
  K: {type: spring, nodes: [base, body], k: 100 N/m}
  M: {type: mass, nodes: [body], m: 1 kg}
analyses:
  transient: {stop: 1 s, step: 1 ms}
probes: [v(body)]
""", "constdisp.yaml:5:3: error: element Y: a constant displacement has no dual source"),
    "initx.yaml": ("""\
netsim: 1
name: initx
elements:
  V1: {type: voltage_source, nodes: [in, 0], waveform: {shape: step, value: 1 V}}
  R1: {type: resistor, nodes: [in, a], R: 1 kohm}
  C1: {type: capacitor, nodes: [a, 0], C: 1 uF}
analyses:
  transient: {stop: 1 ms, step: 10 us, initial: {x(a): 1 V*s}}
probes: [v(a)]
""", "initx.yaml:8:50: error: spice: initial x(a): SPICE sets node voltages and inductor"
     " currents only"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_input_errors_exit_2_at_their_node(tmp_path, name):
    """A control SPICE cannot read, a network the dual cannot convert (its own message), an
    initial value SPICE cannot set: exit 2, FILE:LINE:COL: error, nothing on stdout."""
    text, expected = BAD[name]
    (tmp_path / name).write_text(text)
    status, out, err = run(["spice", name], cwd=tmp_path)
    assert status == 2 and out == "" and err.startswith(expected), err
    assert "Traceback" not in err


def test_command_line_mistakes_exit_2(tmp_path):
    assert run(["spice", tmp_path / "missing.yaml"])[0] == 2
    proc = run_netsim(["spice", RC, "--scale", "-1"])
    assert proc.returncode == 2 and "must be positive" in proc.stderr and proc.stdout == ""
    deep = tmp_path / "no" / "such" / "x.cir"   # a missing folder is made, as for every output
    assert run(["spice", RC, "-o", deep])[0] == 0 and deep.read_text().endswith(".end\n")
    status, out, err = run(["spice", RC, "-o", tmp_path])   # a folder, not a file
    assert status == 2 and "error" in err and not list(tmp_path.glob("*.cir"))
