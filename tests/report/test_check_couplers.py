"""`netsim check` on networks with couplers, controlled sources and couplings (contract
extension A2): the couplers listed with their ports' domains, the controlled sources with
their gain and control, a mutual inductance with its inductors and k, and the states taken
from the engine's exact reduction (the graph rules do not hold across a gear or a motor).

References: the orders are counted by hand; the time scales are the eigenvalues of the
state matrices derived by hand below (numpy, written apart from the engine), to 1e-9.
"""
from __future__ import annotations

import json
import textwrap

import numpy as np
import pytest

import netsim
from netsim.cli.main import main
from netsim.report.check import explain
from netsim.report.check_states import states
from netsim.report.check_text import as_dict, text, unit_ratio

DCM = """
netsim: 1
name: dcm
parameters: {R: 1 ohm, L: 0.5 mH, K: 0.05 V*s/rad, J1: 1e-4 kg*m^2, J2: 4e-3 kg*m^2, n: 5,
             b: 1e-3 N*m*s/rad}
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: step, value: 12 V}}
  R1: {type: resistor, nodes: [in, m1], R: R}
  L1: {type: inductor, nodes: [m1, m2], L: L}
  M:  {type: dc_motor, nodes: [m2, ground, rotor, ground], K: K}
  J1: {type: inertia, nodes: [rotor], J: J1}
  G:  {type: gear, nodes: [rotor, ground, load, ground], n: n}
  J2: {type: inertia, nodes: [load], J: J2}
  B:  {type: rotary_damper, nodes: [load, ground], b: b}
probes: [w(rotor), i(L1)]
analyses:
  transient: {stop: 0.5 s, step: 1 ms}
"""

# two capacitors tied by an ideal transformer: v(a) = n·v(out), so only one is a state
TRANSFORMER = """
netsim: 1
name: tr
domain: electrical
elements:
  V:  {type: voltage_source, nodes: [in, ground], waveform: 1}
  R1: {type: resistor, nodes: [in, a], R: 100}
  C1: {type: capacitor, nodes: [a, ground], C: 1 uF}
  X:  {type: transformer, nodes: [a, ground, out, ground], n: 2}
  C2: {type: capacitor, nodes: [out, ground], C: 8 uF}
  R2: {type: resistor, nodes: [out, ground], R: 50}
probes: [v(out)]
analyses:
  transient: {stop: 1 ms, step: 0.01 ms}
"""

SKYHOOK = """
netsim: 1
name: skyhook
domain: translational
elements:
  Xr: {type: velocity_source, nodes: [road, ground], waveform: {shape: step, value: 0.1 m/s}}
  K:  {type: spring, nodes: [road, body], k: 1e4 N/m}
  M:  {type: mass, nodes: [body], m: 100 kg}
  F:  {type: force_source, nodes: [body, ground], control: v(body), gain: 2000 N*s/m}
probes: [v(body)]
analyses:
  transient: {stop: 1 s, step: 1 ms}
"""

MUTUAL = """
netsim: 1
name: coupled
domain: electrical
parameters: {La: 1 mH, L2: 4 mH}
elements:
  V:  {type: voltage_source, nodes: [in, ground], waveform: 1}
  R1: {type: resistor, nodes: [in, a], R: 10}
  L1: {type: inductor, nodes: [a, ground], L: La}
  L2: {type: inductor, nodes: [b, ground], L: 4 mH}
  K1: {type: mutual_inductance, inductors: [L1, L2], k: KK}
  R2: {type: resistor, nodes: [b, ground], R: 100}
probes: [v(b)]
analyses:
  transient: {stop: 2 ms, step: 0.01 ms}
"""


def load(src: str, **subs):
    text_ = textwrap.dedent(src).lstrip("\n")
    for k, v in subs.items():
        text_ = text_.replace(k, v)
    return netsim.loads(text_)


def test_dc_motor_listing_and_states():
    """The motor and the gear listed port by port with their domains; order 2 (L1, and one
    of the two inertias on the gear), named: v(rotor) and i(L1), J2 not a state."""
    rep = explain(load(DCM))
    out = text(rep)
    assert ("  couplers (2):\n"
            "    M   dc_motor        a (electrical): m2 -> ground, b (rotational): rotor -> ground"
            "    0.05 V*s/rad\n"
            "    G   gear            a (rotational): rotor -> ground, b (rotational): load -> ground"
            "  5\n") in out
    # the one-port elements keep their own column width
    assert "    J1  inertia         rotor -> ground  0.0001 kg*m^2\n" in out
    assert ("states: order 2 (from the exact reduction: the graph rules do not hold with"
            " couplers, controlled sources or couplings):\n"
            "  across (A-kind):  1  v(rotor)\n"
            "  through (T-kind): 1  i(L1)\n"
            "  not states (fixed by the other stores and the sources, through couplers,"
            " controlled sources or couplings): J2\n") in out
    assert rep.topology is None and rep.warnings == []


def test_dc_motor_time_scales_are_the_hand_derived_ones():
    """L di/dt = V − R i − K w, (J1 + J2/n²) dw/dt = K i − (b/n²) w: the reduction's time
    scales are 1/|λ| of that 2×2 matrix (rtol 1e-9)."""
    R, L, K, J1, J2, n, b = 1.0, 0.5e-3, 0.05, 1e-4, 4e-3, 5.0, 1e-3
    J = J1 + J2 / n ** 2
    A = np.array([[-R / L, -K / L], [K / J, -b / n ** 2 / J]])
    want = sorted(1 / abs(np.linalg.eigvals(A)))
    st = states(load(DCM))
    assert st["order"] == 2 and st["method"] == "reduction"
    np.testing.assert_allclose(st["scales"], want, rtol=1e-9)


def test_stiff_dc_motor_warned_from_the_reduction():
    """With L = 1 nH the electrical time constant L/R is 1 ns against the mechanical
    R·J/K² ≈ 0.1 s: stiff (the node sums alone never see the mechanical side)."""
    notes = [w.line() for w in explain(load(DCM.replace("L: 0.5 mH", "L: 1 nH"))).warnings]
    assert len(notes) == 1 and "time scales span 1.02e+08x, from 1 ns" in notes[0]
    assert "(eigenvalues of the reduced system): the system is stiff" in notes[0]


def test_transformer_ties_two_capacitors():
    """C2's across is C1's divided by n: order 1 (hand count). Seen from port a an
    impedance Z on port b is n²·Z (v(a) = n·v(b), i(a) = −i(b)/n), so C2 → C2/n² and
    R2 → n²·R2: τ = (C1 + C2/n²)·(R1 ∥ n²·R2)."""
    R1, C1, n, C2, R2 = 100.0, 1e-6, 2.0, 8e-6, 50.0
    tau = (C1 + C2 / n ** 2) * (R1 * n ** 2 * R2) / (R1 + n ** 2 * R2)
    rep = explain(load(TRANSFORMER))
    st = rep.states
    assert st["order"] == 1 and st["across"] == [("v(a)", "C1")]
    assert st["fixed_across"] == [("v(out)", "C2")]
    np.testing.assert_allclose(st["scales"], [tau], rtol=1e-9)
    assert ("    X   transformer     a (electrical): a -> ground, b (electrical): out -> ground  2\n"
            in text(rep))


def test_check_json_has_the_ports(capsys, tmp_path):
    """`check --json`: each coupler's ports with name, domain and nodes; the states with
    how they were found and the stores that are not states."""
    path = tmp_path / "dcm.yaml"
    path.write_text(textwrap.dedent(DCM).lstrip("\n"))
    assert main(["check", "--json", str(path)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["elements"]["M"]["ports"] == [
        {"name": "a", "domain": "electrical", "nodes": ["m2", "ground"]},
        {"name": "b", "domain": "rotational", "nodes": ["rotor", "ground"]}]
    assert d["elements"]["G"]["ports"][1] == {"name": "b", "domain": "rotational",
                                              "nodes": ["load", "ground"]}
    assert "ports" not in d["elements"]["J1"]
    assert d["states"] == {"order": 2, "across": ["v(rotor)"], "through": ["i(L1)"],
                           "integrals": [], "method": "reduction", "failed": None,
                           "not_states": ["J2"]}


def test_controlled_source_listed_with_gain_and_control():
    rep = explain(load(SKYHOOK))
    out = text(rep)
    assert "  controlled sources (1):\n    F   force_source     body -> ground  gain 2000 N*s/m × v(body)" in out
    assert rep.states["order"] == 2                          # the mass and the spring
    e = as_dict(rep)["elements"]["F"]
    assert (e["control"], e["gain"], e["gain_unit"]) == ("v(body)", 2000.0, "N*s/m")


@pytest.mark.parametrize("top, bottom, want", [
    ("N", "m/s", "N*s/m"), ("V", "V", ""), ("A", "V", "A/V"), ("N*m", "rad/s", "N*m*s/rad"),
    ("m^3/s", "Pa", "m^3/(s*Pa)"), ("V", "A", "V/A")])
def test_unit_ratio(top, bottom, want):
    assert unit_ratio(top, bottom) == want


def test_mutual_inductance_listed_and_ideal_coupling_order():
    """k = 0.9: two states, M = 0.9·√(1 mH · 4 mH) = 1.8 mH; k = 1: one (the flux)."""
    rep = explain(load(MUTUAL, KK="0.9"))
    out = text(rep)
    assert "  couplings (1):\n    K1  mutual_inductance  L1, L2        k 0.9, M 1.8 mH\n" in out
    assert rep.states["order"] == 2
    d = as_dict(rep)["elements"]["K1"]
    assert d["couples"] == ["L1", "L2"] and d["k"] == 0.9
    assert d["M"] == pytest.approx(1.8e-3, rel=1e-12)
    st = states(load(MUTUAL, KK="1"))
    assert st["order"] == 1 and st["through"] == [("i(L1)", "L1")]
    assert st["fixed_through"] == [("i(L2)", "L2")]


def test_inductors_list_does_not_use_a_parameter():
    """`inductors: [L1, L2]` names elements: the parameter L2 is still unused."""
    lines = [w.line() for w in explain(load(MUTUAL, KK="0.9")).warnings]
    assert any("parameter 'L2' is not used" in ln for ln in lines), lines
    assert not any("'La'" in ln for ln in lines)


def test_without_couplers_the_graph_rules_stand():
    """A network with none of them keeps the graph count and says nothing about a reduction."""
    net = load(TRANSFORMER.replace(
        "  X:  {type: transformer, nodes: [a, ground, out, ground], n: 2}\n", "").replace(
        "[out, ground], C: 8 uF", "[a, out], C: 8 uF"))
    rep = explain(net)
    assert rep.states["method"] == "graph" and rep.states["order"] == 2
    assert "exact reduction" not in text(rep)
    assert set(as_dict(rep)["states"]) == {"order", "across", "through", "integrals"}


def test_singular_through_a_coupler_is_exit_3(capsys, tmp_path):
    """Two across sources tied by a transformer (1 V = 2 × 1 V cannot hold): the graph
    sees no loop, the reduction finds the equations singular; `check` says so and exits
    3, as `run` does."""
    path = tmp_path / "sing.yaml"
    path.write_text("netsim: 1\nname: sing\ndomain: electrical\nelements:\n"
                    "  V: {type: voltage_source, nodes: [in, ground], waveform: 1}\n"
                    "  X: {type: transformer, nodes: [in, ground, out, ground], n: 2}\n"
                    "  V2: {type: voltage_source, nodes: [out, ground], waveform: 1}\n"
                    "  R: {type: resistor, nodes: [out, ground], R: 10}\n")
    assert main(["check", str(path)]) == 3
    out, err = capsys.readouterr()
    states_line = next(ln for ln in out.splitlines() if ln.startswith("states:"))
    assert "the exact reduction failed: " in states_line and "singular" in states_line
    assert out.rstrip().endswith("0 warnings; the network is singular (see below)")
    assert "error: " in err and "singular" in err


def test_current_driven_coil_is_not_a_state():
    """A loudspeaker driven by a current source: i(Le) is the source's (a cut-set through
    a coupler), the states are the cone's v and the suspension's f: order 2 by hand."""
    st = states(load("""
        netsim: 1
        name: spk
        elements:
          I1: {type: current_source, nodes: [ground, plus], waveform: 1 A}
          Re: {type: resistor, nodes: [plus, coil], R: 6 ohm}
          Le: {type: inductor, nodes: [coil, emf], L: 0.5 mH}
          VC: {type: voice_coil, nodes: [emf, ground, cone, ground], Bl: 7 T*m}
          Mm: {type: mass, nodes: [cone], m: 20 g}
          Ks: {type: spring, nodes: [cone, ground], k: 2000 N/m}
          Cd: {type: damper, nodes: [cone, ground], b: 1.5 N*s/m}
        """))
    assert st["order"] == 2
    assert st["across"] == [("v(cone)", "Mm")] and st["through"] == [("f(Ks)", "Ks")]
    assert st["fixed_through"] == [("i(Le)", "Le")]
