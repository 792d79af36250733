"""First-hour: what `netsim check` says before a run (issue 11.1, 11.18)."""
from __future__ import annotations

import netsim
from netsim.report.check import explain

BASE = """netsim: 1
name: few
domain: translational
elements:
  M: {type: mass, nodes: [x1], m: 2 kg}
  K: {type: spring, nodes: [base, x1], k: 800 N/m}
  Y: {type: displacement_source, nodes: [base, ground], waveform: WAVE}
ANALYSES"""


def _warnings(wave="0", analyses="analyses:\n  transient: {stop: 2 s, step: 1 ms}\n"):
    net = netsim.loads(BASE.replace("WAVE", wave).replace("ANALYSES", analyses))
    return [w.message for w in explain(net).warnings]


def test_too_few_and_very_many_points_are_said():
    few = _warnings(analyses="analyses:\n  transient: {stop: 2 s, step: 1 s}\n")
    assert any("only 3 output points" in m for m in few)   # 0, 1 and 2 s
    many = _warnings(analyses="analyses:\n  transient: {stop: 2 s, step: 1 us}\n")
    assert any("2e+06 output points" in m and "MiB" in m for m in many)
    assert not [m for m in _warnings() if "points" in m]


def test_a_displacement_jump_is_announced_as_an_impulse():
    msgs = _warnings("{shape: step, value: 1 m, at: 0.5 s}")
    assert any("jumps by 1 m at t = 0.5 s" in m for m in msgs)
    assert not [m for m in _warnings("{shape: step, value: 1 m, at: 0 s}") if "jumps" in m]


def test_schema_takes_ground_in_any_case_and_input_as():
    """Editors validate what netsim runs: GND is ground (issue 11.8), input_as a field (11.19)."""
    import jsonschema
    import yaml

    from netsim.model.schema import schema

    doc = yaml.safe_load(BASE.replace("WAVE", "0").replace("[x1], m", "[x1, GND], m").replace(
        "ANALYSES", "analyses:\n  ac: {start: 1 Hz, stop: 1 Hz, input_as: waveform}\n"))
    jsonschema.validate(doc, schema())
    doc["elements"]["M"]["nodes"] = ["x1", "floor"]
    try:
        jsonschema.validate(doc, schema())
    except jsonschema.ValidationError:
        pass
    else:
        raise AssertionError("a mass on a node other than ground validated")


def test_check_takes_a_single_ac_frequency_and_says_the_values_warnings():
    text = BASE.replace("WAVE", "{shape: sine, amplitude: 1 mm, frequency: sqrt(k/m)}").replace(
        "ANALYSES", "analyses:\n  ac: {start: 3 Hz, stop: 3 Hz}\n").replace(
        "elements:", "parameters: {m: 2 kg, k: 800 N/m}\nelements:")
    net = netsim.loads(text)
    msgs = [w.message for w in explain(net).warnings]
    assert any("cycles per second" in m for m in msgs), msgs


def test_check_does_not_call_a_netlist_without_analyses_ready(tmp_path, capsys):
    """Issue 11.18: `check` said "ready for netsim run", then `run` exited 2."""
    from netsim.cli.main import main

    p = tmp_path / "none.yaml"
    p.write_text(BASE.replace("WAVE", "0").replace("ANALYSES", ""))
    assert main(["check", str(p)]) == 0
    out = capsys.readouterr().out
    assert "ready for netsim run" not in out and "no analyses" in out
    assert main(["run", str(p), "--out", str(tmp_path)]) == 2
