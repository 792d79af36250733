"""First-hour: what `netsim check` says before a run (issue 11.1, 11.18)."""
from __future__ import annotations

import netsim
from netsim.check import explain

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
    assert any("only 4 output points" in m for m in few)
    many = _warnings(analyses="analyses:\n  transient: {stop: 2 s, step: 1 us}\n")
    assert any("2e+06 output points" in m and "MiB" in m for m in many)
    assert not [m for m in _warnings() if "points" in m]


def test_a_displacement_jump_is_announced_as_an_impulse():
    msgs = _warnings("{shape: step, value: 1 m, at: 0.5 s}")
    assert any("jumps by 1 m at t = 0.5 s" in m for m in msgs)
    assert not [m for m in _warnings("{shape: step, value: 1 m, at: 0 s}") if "jumps" in m]
