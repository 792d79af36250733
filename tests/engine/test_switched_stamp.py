"""The rows of the switched kinds per mode (B2's table), read from the assembled matrices.

Reference: the contract's law of each mode, written here as the expected row over the
unknowns (v(p), v(n) the across variables, j0 the through, d a stop's deflection, "1" the
constant input's column of B): exact (the entries are the values themselves, or their
products with a bound: equal to rounding, 1e-15 relative). Also: a network too large for
the exact per-mode integration is refused with a clear message, and the bound is the
exponential integrator's (engine/transient.MAX_EXPO_STATES).
"""
from __future__ import annotations

import pytest

import netsim
from netsim.engine.assemble import assemble
from netsim.errors import SimulationError

NET = """\
netsim: 1
name: rows
elements:
  M1: {type: mass, nodes: [p], m: 1 kg}
  M2: {type: mass, nodes: [n], m: 1 kg}
  S1: {type: stop, nodes: [p, n], k: 300 N/m, b: 7 N*s/m, lower: -2 mm, upper: 5 mm}
  F1: {type: friction, nodes: [p, n], coulomb: 3 N, static: 4 N, b: 0.5 N*s/m}
  C1: {type: capacitor, nodes: [a, ground], C: 1 uF}
  C2: {type: capacitor, nodes: [c, ground], C: 1 uF}
  D1: {type: diode, nodes: [a, c], vf: 0.6 V, r_on: 2 ohm, r_off: 1 Mohm}
  D2: {type: diode, nodes: [a, c]}
  W1: {type: switch, nodes: [a, c], closed: 1, r_on: 0.5 ohm}
  W2: {type: switch, nodes: [a, c], closed: 0, r_off: 1 kohm}
"""

# mode -> the row {unknown: coefficient} of G and its B entry on the constant column
EXPECT = {
    ("S1", "free"): ({"j0": 1.0}, 0.0),
    ("S1", "contact+"): ({"j0": 1.0, "d": -300.0, "p": -7.0, "n": 7.0}, -300.0 * 5e-3),
    ("S1", "contact-"): ({"j0": 1.0, "d": -300.0, "p": -7.0, "n": 7.0}, 300.0 * 2e-3),
    ("F1", "stuck"): ({"p": 1.0, "n": -1.0}, 0.0),
    ("F1", "sliding+"): ({"j0": 1.0, "p": -0.5, "n": 0.5}, 3.0),
    ("F1", "sliding-"): ({"j0": 1.0, "p": -0.5, "n": 0.5}, -3.0),
    ("D1", "on"): ({"j0": 2.0, "a": -1.0, "c": 1.0}, -0.6),
    ("D1", "off"): ({"j0": 1e6, "a": -1.0, "c": 1.0}, -0.6),
    ("D2", "on"): ({"a": 1.0, "c": -1.0}, 0.0),
    ("D2", "off"): ({"j0": 1.0}, 0.0),
    ("W1", "closed"): ({"j0": 0.5, "a": -1.0, "c": 1.0}, 0.0),
    ("W1", "open"): ({"j0": 1.0}, 0.0),
    ("W2", "closed"): ({"a": 1.0, "c": -1.0}, 0.0),
    ("W2", "open"): ({"j0": 1e3, "a": -1.0, "c": 1.0}, 0.0),
}


@pytest.fixture(scope="module")
def net(tmp_path_factory):
    path = tmp_path_factory.mktemp("rows") / "rows.yaml"
    path.write_text(NET)
    return netsim.load(str(path))


@pytest.mark.parametrize("name, mode", sorted(EXPECT))
def test_row_per_mode(net, name, mode):
    s = assemble(net, [], (), {name: mode})
    ix = {nm: i for i, nm in enumerate(s.names)}
    col = {"j0": ix[f"f({name})"], "d": ix.get(f"f({name}#1)")}
    col.update({n: ix[f"v({n})"] for n in ("p", "n", "a", "c")})
    row = ix[f"f({name})"]
    want, offset = EXPECT[name, mode]
    G = s.G.toarray()
    got = {k: G[row, j] for k, j in col.items() if j is not None and G[row, j] != 0.0}
    assert got.keys() == want.keys()
    for k, v in want.items():
        assert got[k] == pytest.approx(v, rel=1e-15)
    B = s.B.toarray()
    assert (B[row, s.const] if s.const is not None else 0.0) == pytest.approx(offset, rel=1e-15)
    assert not s.E.toarray()[row].any()
    # KCL: the through j0 leaves p (or a) and enters n (or c)
    ends = ("p", "n") if name in ("S1", "F1") else ("a", "c")
    assert G[col[ends[0]], col["j0"]] == 1.0 and G[col[ends[1]], col["j0"]] == -1.0
    if name == "S1":              # its deflection: ḋ = v(p) − v(n) in every mode
        d = col["d"]
        assert s.E.toarray()[d, d] == 1.0
        assert (G[d, col["p"]], G[d, col["n"]]) == (-1.0, 1.0)


def test_contract_words_stand_for_a_side_and_a_direction(net):
    """`contact` is the upper side (the lower when only a lower bound is given),
    `sliding` the positive direction."""
    a = assemble(net, [], (), {"S1": "contact", "F1": "sliding"})
    b = assemble(net, [], (), {"S1": "contact+", "F1": "sliding+"})
    assert (a.G != b.G).nnz == 0 and (a.B != b.B).nnz == 0


def test_too_many_states_refused(tmp_path):
    from netsim.engine.switched.modes import MAX_STATES
    from netsim.engine.transient import MAX_EXPO_STATES, simulate_transient

    assert MAX_STATES == MAX_EXPO_STATES
    n = MAX_STATES // 2 + 1           # a chain of masses and springs, 2 states each (+ d)
    lines = ["netsim: 1", "name: chain", "domain: translational", "elements:"]
    for i in range(n):
        prev = "ground" if i == 0 else f"m{i - 1}"
        lines.append(f"  M{i}: {{type: mass, nodes: [m{i}], m: 1 kg}}")
        lines.append(f"  K{i}: {{type: spring, nodes: [m{i}, {prev}], k: 100 N/m}}")
    lines.append(f"  S1: {{type: stop, nodes: [m{n - 1}, ground], k: 1e4 N/m, upper: 1 mm}}")
    lines += ["probes: [v(m0)]", "analyses:", "  transient: {stop: 0.1 s, step: 1 ms}"]
    path = tmp_path / "chain.yaml"
    path.write_text("\n".join(lines) + "\n")
    net = netsim.load(str(path))
    with pytest.raises(SimulationError, match=rf"{2 * n + 1} states.*only up to {MAX_STATES}"):
        simulate_transient(net, net.analyses["transient"])
