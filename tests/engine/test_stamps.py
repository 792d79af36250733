"""netsim.engine.assemble: the MNA stamp of one element of every kind (netsim.model.kinds).

Each case is one element between nodes a and b (and, for the kinds with a coefficient, the
same between a and ground), assembled alone. Reference: the MNA matrices of E·ẋ + G·x = B·u
written out by hand below for the unknowns [v(a), v(b), (its through variable)], not
computed by netsim; p is the kind's coefficient (C, L, R here; m, 1/k, 1/b in mechanics).
"""
from __future__ import annotations

import numpy as np
import pytest

from netsim.engine.assemble import assemble
from netsim.model import kinds
from netsim.model.netlist import loads

C, L, R = 2.0, 3.0, 5.0      # F, H, ohm: p = C, L, R
K, BD = 400.0, 8.0           # N/m, N*s/m: p = 1/k, 1/b

# kind -> (element YAML between a and b, E, G, B), unknowns [v(a), v(b), through...]
CASES = {
    kinds.A: ("{type: capacitor, nodes: [a, b], C: 2}",
              [[C, -C], [-C, C]],
              [[0, 0], [0, 0]],
              np.zeros((2, 0))),
    kinds.T: ("{type: inductor, nodes: [a, b], L: 3}",
              [[0, 0, 0], [0, 0, 0], [0, 0, L]],
              [[0, 0, 1], [0, 0, -1], [-1, 1, 0]],
              np.zeros((3, 0))),
    kinds.D: ("{type: resistor, nodes: [a, b], R: 5}",
              [[0, 0], [0, 0]],
              [[1 / R, -1 / R], [-1 / R, 1 / R]],
              np.zeros((2, 0))),
    kinds.ACROSS_SOURCE: ("{type: voltage_source, nodes: [a, b], waveform: 1}",
                          [[0, 0, 0], [0, 0, 0], [0, 0, 0]],
                          [[0, 0, 1], [0, 0, -1], [1, -1, 0]],
                          [[0], [0], [1]]),
    kinds.THROUGH_SOURCE: ("{type: current_source, nodes: [a, b], waveform: 1}",
                           [[0, 0], [0, 0]],
                           [[0, 0], [0, 0]],
                           [[-1], [1]]),
    # laws (B1): the linear part of the row of the law's unknown (its −g(argument) is the
    # engine's nonlinear term, not in G); unknowns [v(a), v(b), j (, d)]
    kinds.LAW_D: ("{type: resistor, nodes: [a, b], current: 1e-12 A*(exp(v/(25 mV)) - 1)}",
                  [[0, 0, 0], [0, 0, 0], [0, 0, 0]],
                  [[0, 0, 1], [0, 0, -1], [0, 0, 1]],
                  np.zeros((3, 0))),
    kinds.LAW_T: ("{type: inductor, nodes: [a, b], current: x/(3 V*s/A) + x^3*1 A/V^3/s^3}",
                  [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, 1]],
                  [[0, 0, 1, 0], [0, 0, -1, 0], [0, 0, 1, 0], [-1, 1, 0, 0]],
                  np.zeros((4, 0))),
    kinds.LAW_A: ("{type: capacitor, nodes: [a, b], charge: 2 F*v + 1 F/V^2*v^3}",
                  [[0, 0, 1], [0, 0, -1], [0, 0, 0]],
                  [[0, 0, 0], [0, 0, 0], [0, 0, 1]],
                  np.zeros((3, 0))),
}


def _system(element: str, domain: str = "electrical", nodes=("a", "b")):
    """The assembled system of a netlist holding one element E (its nodes are a and b, in
    that order, as the first probe names them)."""
    text = (f"netsim: 1\nname: one\ndomain: {domain}\nelements:\n  E: {element}\n"
            f"probes: [{', '.join(f'v({n})' for n in nodes)}]\n")
    net = loads(text)
    assert net.nodes == list(nodes)
    return assemble(net)


def test_every_kind_has_a_case():
    """A kind added to the table needs its hand-written stamp here (a switched kind's rows
    depend on its mode: tests/engine/test_switched_stamp.py, by mode)."""
    assert set(CASES) | NOT_ONE_PORT | set(kinds.SWITCHED) == set(kinds.KINDS)


@pytest.mark.parametrize("kind", list(CASES))
def test_stamp_between_two_nodes(kind):
    element, E, G, B = CASES[kind]
    sysm = _system(element)
    assert sysm.E.toarray().tolist() == np.asarray(E, dtype=float).tolist()
    assert sysm.G.toarray().tolist() == np.asarray(G, dtype=float).tolist()
    assert sysm.B.toarray().tolist() == np.asarray(B, dtype=float).tolist()


@pytest.mark.parametrize("kind", list(CASES))
def test_stamp_to_ground_drops_the_ground_rows(kind):
    """The same element from a to ground: the rows and columns of b are gone, nothing else."""
    element, E, G, B = CASES[kind]
    sysm = _system(element.replace("[a, b]", "[a, ground]"), nodes=("a",))
    keep = [0] + list(range(2, np.shape(E)[0]))
    sub = np.ix_(keep, keep)
    assert sysm.E.toarray().tolist() == np.asarray(E, dtype=float)[sub].tolist()
    assert sysm.G.toarray().tolist() == np.asarray(G, dtype=float)[sub].tolist()
    assert sysm.B.toarray().tolist() == np.asarray(B, dtype=float)[keep].tolist()


def test_reciprocal_coefficients_in_mechanics():
    """A spring's p is its compliance 1/k, a damper's 1/b: the same stamps as L and R."""
    spring = _system("{type: spring, nodes: [a, b], k: 400}", "translational")
    assert spring.E.toarray().tolist() == [[0, 0, 0], [0, 0, 0], [0, 0, 1 / K]]
    assert spring.G.toarray().tolist() == [[0, 0, 1], [0, 0, -1], [-1, 1, 0]]
    damper = _system("{type: damper, nodes: [a, b], b: 8}", "translational")
    assert damper.G.toarray().tolist() == [[BD, -BD], [-BD, BD]]


def test_through_probe_rows():
    """f(E) of each kind: p·(ẋa − ẋb) (A), (xa − xb)/p (D), its unknown (T, across source),
    its drive (through source)."""
    cases = {kinds.A: ("Cd", [[C, -C]]), kinds.D: ("Cx", [[1 / R, -1 / R]]),
             kinds.T: ("Cx", [[0, 0, 1]]), kinds.ACROSS_SOURCE: ("Cx", [[0, 0, 1]]),
             kinds.THROUGH_SOURCE: ("Du", [[1]])}
    for kind, (matrix, row) in cases.items():
        text = ("netsim: 1\nname: one\ndomain: electrical\nelements:\n"
                f"  E: {CASES[kind][0]}\nprobes: [v(a), v(b), i(E)]\n")
        sysm = assemble(loads(text))
        assert getattr(sysm, matrix).toarray()[2:].tolist() == row, kind


def test_transformer_stamp_and_run():
    """The library's ideal transformer (kind transformer, couplers.yaml): four nodes in two
    ports, its MNA rows, a run and its symbolic transfer function. Reference: by hand,
    v(in) = n·v(out) and through(b) = −n·through(a): 1 V, n = 2, 10 ohm give v(out) = 0.5 V,
    i(R) = 0.05 A and the source's i(V) = −0.025 A (the power 0.025 W of the resistor)."""
    import netsim

    net = loads("netsim: 1\nname: tr\ndomain: electrical\nelements:\n"
                "  V: {type: voltage_source, nodes: [in, ground], waveform: 1}\n"
                "  X: {type: transformer, nodes: [in, ground, out, ground], n: 2}\n"
                "  R: {type: resistor, nodes: [out, ground], R: 10}\n"
                "analyses:\n  transient: {stop: 1 ms, step: 0.5 ms}\n"
                "probes: [v(in), v(out), i(R), i(V), i(X.a), i(X.b), v(X.b)]\n")
    assert [p.nodes for p in net.elements["X"].ports] == [("in", "ground"), ("out", "ground")]
    sysm = assemble(net)
    assert sysm.names == ["v(in)", "v(out)", "f(V)", "f(X)"]
    assert sysm.G.toarray().tolist() == [[0, 0, 1, 1], [0, 1 / 10, 0, -2],
                                         [1, 0, 0, 0], [1, -2, 0, 0]]
    res = netsim.simulate(net)
    assert np.allclose(res.values[:, -1], [1.0, 0.5, 0.05, -0.025, 0.025, -0.05, 0.5],
                       rtol=1e-12, atol=1e-15)
    from netsim.analysis.symbolic import symbolic_transfer_function

    tf = symbolic_transfer_function(net, "V", "v(out)")     # the same stamp, in s
    assert (str(tf.num), str(tf.den)) == ("1", "n")         # the ratio a symbol, n = 2


# the kinds whose elements are not one port between a and b (tested in test_couplers.py)
NOT_ONE_PORT = {kinds.TRANSFORMER, kinds.GYRATOR, kinds.CONTROLLED_ACROSS,
                kinds.CONTROLLED_THROUGH, kinds.MUTUAL}
