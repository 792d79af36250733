"""What `method: auto` picks, and that an explicit method is obeyed: the method table of
netsim.engine.transient, read from `netsim run --json`'s "method" (what a user sees).

auto's rules, in order: more than SPARSE_MIN unknowns, index 1, no impulse -> radau5; no
state -> dop853; up to MAX_EXPO_STATES states -> exponential; index 1, no impulse -> radau5;
else scipy's Radau or DOP853 by stiffness.
"""
from __future__ import annotations

import json

import pytest

from conftest import EXAMPLES, run

from netsim.engine import transient
from netsim.model.analyses import METHODS as NETLIST_METHODS


def _chain(n, drive, stop="20 ms", step="1 ms"):
    """A chain of `n` masses on springs ∥ dampers, from a wall to ground, driven at n0."""
    lines = ["netsim: 1", f"name: chain{n}", "domain: translational", "elements:", f"  S: {drive}"]
    for i in range(n):
        lines.append(f"  M{i}: {{type: mass, nodes: [n{i}], m: 1 kg}}")
        nxt = f"n{i + 1}" if i + 1 < n else "ground"
        lines.append(f"  K{i}: {{type: spring, nodes: [n{i}, {nxt}], k: 100 N/m}}")
        lines.append(f"  B{i}: {{type: damper, nodes: [n{i}, {nxt}], b: 1 N*s/m}}")
    lines += ["probes: [v(n0)]", "analyses:", f"  transient: {{stop: {stop}, step: {step}}}"]
    return "\n".join(lines) + "\n"


FORCE = "{type: force_source, nodes: [n0, ground], waveform: {shape: step, value: 1 N, at: 5 ms}}"
# a displacement step: its velocity is a Dirac impulse the sparse steppers cannot apply
JUMP = ("{type: displacement_source, nodes: [w, ground], waveform: {shape: step, value: 1 mm, at: 5 ms}}"
        "\n  KW: {type: spring, nodes: [w, n0], k: 100 N/m}\n  BW: {type: damper, nodes: [w, n0], b: 1 N*s/m}")


# a series RLC with a voltage step (index 1), at the default rtol
RLC = """netsim: 1
name: rlc
domain: electrical
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: step, value: 1 V, at: 1 ms}}
  R1: {type: resistor, nodes: [in, a], R: 20 ohm}
  L1: {type: inductor, nodes: [a, out], L: 10 mH}
  C1: {type: capacitor, nodes: [out, ground], C: 1 uF}
probes: [v(out), i(L1)]
analyses:
  transient: {stop: 5 ms, step: 10 us}
"""


def _method(tmp_path, text=None, path=None, method=None):
    """The "method" `netsim run --json` reports for a netlist (text or file), optionally
    with `method:` set in its transient."""
    if text is None:
        text = path.read_text()
    if method is not None:
        text = text.replace("transient: {", f"transient: {{method: {method}, ", 1)
    f = tmp_path / "net.yaml"
    f.write_text(text)
    status, out, err = run(["run", "--json", "--out", str(tmp_path), str(f)])
    assert status == 0, err
    return json.loads(out)["analyses"]["transient"]["method"]


def test_the_table_knows_every_method_a_netlist_may_name():
    assert set(NETLIST_METHODS) - {"auto"} <= set(transient.METHODS)


def test_auto_integrates_a_small_linear_network_exponentially(tmp_path):
    assert _method(tmp_path, RLC) == "exponential"


def test_auto_takes_radau5_on_a_large_chain(tmp_path):
    # 250 masses: about 500 unknowns, beyond SPARSE_MIN (radau5 before any reduction)
    assert _method(tmp_path, _chain(250, FORCE)).startswith("radau5 (sparse Radau IIA")


def test_auto_takes_radau5_beyond_the_exponential_reach(tmp_path):
    # 100 masses: 200 states, beyond MAX_EXPO_STATES but under SPARSE_MIN unknowns
    assert 2 * 100 > transient.MAX_EXPO_STATES
    assert _method(tmp_path, _chain(100, FORCE)).startswith("radau5 (sparse Radau IIA")


def test_auto_keeps_the_reduced_ode_where_an_input_carries_an_impulse(tmp_path):
    """The same chain driven by a displacement step: only the reduced ODE applies the impulse
    (reduce.jump), so scipy integrates it, not the sparse stepper."""
    assert _method(tmp_path, _chain(100, JUMP)) in ("DOP853", "Radau")


def test_auto_integrates_a_small_network_with_an_impulse_exponentially(tmp_path):
    assert _method(tmp_path, path=EXAMPLES / "base_step.yaml") == "exponential"


@pytest.mark.parametrize("method,want", [("dop853", "DOP853"), ("radau", "Radau"), ("bdf", "BDF"),
                                         ("lsoda", "LSODA"), ("radau5", "radau5 (sparse Radau IIA"),
                                         ("trapezoid", "trapezoid (")])
def test_an_explicit_method_is_obeyed(tmp_path, method, want):
    got = _method(tmp_path, RLC, method=method)
    assert got == want or want.endswith(("(", "IIA")) and got.startswith(want)


def test_an_explicit_sparse_method_refuses_an_impulse(tmp_path):
    f = tmp_path / "net.yaml"
    f.write_text((EXAMPLES / "base_step.yaml").read_text().replace(
        "transient: {", "transient: {method: radau5, ", 1))
    status, _out, err = run(["run", "--json", "--out", str(tmp_path), str(f)])
    assert status != 0 and "cannot apply the impulse" in err
