"""Index 1 with couplers, controlled sources and couplings: `topology.index_one` and the sparse
stepper on such networks.

References:
- an exact one, written here: the pencil s·E + G of the assembled matrices in rational
  arithmetic (sympy); index ≤ 1 exactly when det(s·E + G) is not identically zero and its
  degree equals rank E (no infinite eigenvalue of higher index: Kronecker form);
- the dense exact reduction's verdict (`reduce.reduce_system`: no hidden constraints means
  index 1), which netsim's index_one may only be more careful than;
- hand cases that are index 2 for a known reason (two inertias on a gear; a transformer
  port across a capacitor whose other port a voltage source drives; a cut-set of inductors
  through a transformer's ports) and index-1 ones;
- the sparse Radau IIA run of a motor chain against the hand-derived ODE of
  benchmarks/motors.py (DOP853, rtol 1e-12).
"""
from __future__ import annotations

import random
import sys
import warnings
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import netsim
from netsim.engine import topology
from netsim.engine.assemble import assemble
from netsim.engine.reduce import reduce_system
from netsim.errors import NetsimError, SimulationError
from netsim.model.netlist import loads

HEAD = "netsim: 1\nname: r\ndomain: electrical\nelements:\n"


def random_network(rng) -> str:
    """A small random electrical network of R, C, L, sources, transformers, gyrators, the
    four controlled sources and mutual inductances (values whose products stay rational:
    sqrt(L1·L2) of L in {1, 4})."""
    nodes = ["ground"] + [f"n{i}" for i in range(rng.randint(2, 4))]
    counts: dict = {}
    lines, inductors, sensed = [], [], []

    def name(p):
        counts[p] = counts.get(p, 0) + 1
        return f"{p}{counts[p]}"

    for _ in range(rng.randint(2, 7)):
        t = rng.choice("RRCCLLVIXYEGHFK")
        a, b = rng.sample(nodes, 2)
        c, d = rng.sample(nodes, 2)
        if t == "R":
            sensed.append(name("R"))
            lines.append(f"{sensed[-1]}: {{type: resistor, nodes: [{a}, {b}], R: {rng.choice([1, 2, 5])}}}")
        elif t == "C":
            lines.append(f"{name('C')}: {{type: capacitor, nodes: [{a}, {b}], C: {rng.choice([1, 3])}}}")
        elif t == "L":
            inductors.append(name("L"))
            sensed.append(inductors[-1])
            lines.append(f"{inductors[-1]}: {{type: inductor, nodes: [{a}, {b}], L: {rng.choice([1, 4])}}}")
        elif t == "V":
            sensed.append(name("V"))
            lines.append(f"{sensed[-1]}: {{type: voltage_source, nodes: [{a}, {b}], waveform: 1}}")
        elif t == "I":
            lines.append(f"{name('I')}: {{type: current_source, nodes: [{a}, {b}], waveform: 1}}")
        elif t == "X":
            lines.append(f"{name('X')}: {{type: transformer, nodes: [{a}, {b}, {c}, {d}], "
                         f"n: {rng.choice([2, -3, 0.5])}}}")
        elif t == "Y":
            lines.append(f"{name('Y')}: {{type: gyrator, nodes: [{a}, {b}, {c}, {d}], r: {rng.choice([2, 5])}}}")
        elif t in "EG":
            unit = "" if t == "E" else " S"
            lines.append(f"{name(t)}: {{type: {'vcvs' if t == 'E' else 'vccs'}, nodes: [{a}, {b}], "
                         f"control: 'v({c},{d})', gain: {rng.choice([2, -1, 0.5])}{unit}}}")
        elif t in "HF" and sensed:
            unit = " ohm" if t == "H" else ""
            lines.append(f"{name(t)}: {{type: {'ccvs' if t == 'H' else 'cccs'}, nodes: [{a}, {b}], "
                         f"control: 'i({rng.choice(sensed)})', gain: {rng.choice([2, -1, 0.5])}{unit}}}")
        elif t == "K" and len(inductors) >= 2:
            l1, l2 = rng.sample(inductors, 2)
            lines.append(f"{name('K')}: {{type: mutual_inductance, inductors: [{l1}, {l2}], "
                         f"k: {rng.choice([0.5, 0.9, 1])}}}")
    return HEAD + "".join(f"  {ln}\n" for ln in lines) + "probes: [v(n1)]\n"


def exact_verdict(net) -> str:
    """'one', 'higher' or 'singular', from det(s·E + G) in rational arithmetic."""
    import sympy

    s = assemble(net, probes=[])

    def q(M):
        return sympy.Matrix([[sympy.Rational(Fraction(x).limit_denominator(10 ** 6)) for x in row]
                             for row in M.toarray()])

    E, G = q(s.E), q(s.G)
    z = sympy.Symbol("s")
    det = sympy.Poly((z * E + G).det(method="berkowitz"), z)
    if det.is_zero:
        return "singular"
    return "one" if det.degree() == E.rank() else "higher"


def dense_verdict(net) -> str:
    """The exact reduction's: 'one' (no hidden constraint), 'higher' or 'singular'."""
    s = assemble(net, probes=[])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            red = reduce_system(s.E, s.G, s.B, s.names)
        except SimulationError:
            return "singular"
    return "one" if red.H.shape[0] == 0 else "higher"


def _coupler_networks(count, seed):
    """Random networks with a coupler, controlled source or coupling that pass the topology
    check (singular ones are refused before any index question)."""
    rng = random.Random(seed)
    out = []
    while len(out) < count:
        text = random_network(rng)
        try:
            net = loads(text)
            topology.check(net)
        except NetsimError:
            continue
        if topology._has_constraints(net):
            out.append((text, net))
    return out


def test_index_one_against_exact_and_dense_verdicts():
    """index_one equals the exact verdict on every network; where it says index 1, the dense
    reduction agrees (it is never less careful than the reduction)."""
    seen = {}
    for text, net in _coupler_networks(120, seed=14):
        exact = exact_verdict(net)
        got = topology.index_one(net)
        seen[exact, got] = seen.get((exact, got), 0) + 1
        assert got == (exact == "one"), text
        if got:
            assert dense_verdict(net) == "one", text
    assert seen.get(("one", True), 0) >= 30 and seen.get(("higher", False), 0) >= 15, seen


CASES = {   # name -> (element lines, index 1?)
    "two inertias on a gear": ("""
  T1: {type: torque_source, nodes: [ground, a], waveform: 1}
  J1: {type: inertia, nodes: [a], J: 1}
  G: {type: gear, nodes: [a, ground, b, ground], n: 3}
  J2: {type: inertia, nodes: [b], J: 2}
""", False),
    "an inertia on one side of a gear only": ("""
  T1: {type: torque_source, nodes: [ground, a], waveform: 1}
  G: {type: gear, nodes: [a, ground, b, ground], n: 3}
  J2: {type: inertia, nodes: [b], J: 2}
  B: {type: rotary_damper, nodes: [a, ground], b: 1}
""", True),
    "a transformer port across a capacitor, the other port driven by a voltage source": ("""
  V1: {type: voltage_source, nodes: [a, ground], waveform: 1}
  X: {type: transformer, nodes: [a, ground, b, ground], n: 2}
  C1: {type: capacitor, nodes: [b, ground], C: 1}
""", False),
    "the same with a resistor in series with the source": ("""
  V1: {type: voltage_source, nodes: [in, ground], waveform: 1}
  R1: {type: resistor, nodes: [in, a], R: 1}
  X: {type: transformer, nodes: [a, ground, b, ground], n: 2}
  C1: {type: capacitor, nodes: [b, ground], C: 1}
""", True),
    "inductors in series through a transformer (a cut-set of T kinds)": ("""
  V1: {type: voltage_source, nodes: [in, ground], waveform: 1}
  L1: {type: inductor, nodes: [in, a], L: 1}
  X: {type: transformer, nodes: [a, ground, b, ground], n: 2}
  L2: {type: inductor, nodes: [b, ground], L: 1}
""", False),
    "an inductor through a transformer into a resistor": ("""
  V1: {type: voltage_source, nodes: [in, ground], waveform: 1}
  L1: {type: inductor, nodes: [in, a], L: 1}
  X: {type: transformer, nodes: [a, ground, b, ground], n: 2}
  R2: {type: resistor, nodes: [b, ground], R: 1}
""", True),
    "a current source into an inductor through a gyrator": ("""
  I1: {type: current_source, nodes: [ground, a], waveform: 1}
  Y: {type: gyrator, nodes: [a, ground, b, ground], r: 2}
  L2: {type: inductor, nodes: [b, ground], L: 1}
""", True),
    "a vcvs across a capacitor": ("""
  V1: {type: voltage_source, nodes: [c, ground], waveform: 1}
  R1: {type: resistor, nodes: [c, ground], R: 1}
  E1: {type: vcvs, nodes: [a, ground], control: v(c), gain: 2}
  C1: {type: capacitor, nodes: [a, ground], C: 1}
""", False),
    "ideal coupling k = 1 into a resistor (a transformer with its magnetizing inductance)": ("""
  V1: {type: voltage_source, nodes: [in, ground], waveform: 1}
  R1: {type: resistor, nodes: [in, p], R: 1}
  L1: {type: inductor, nodes: [p, ground], L: 1}
  L2: {type: inductor, nodes: [s, ground], L: 4}
  R2: {type: resistor, nodes: [s, ground], R: 2}
  K: {type: mutual_inductance, inductors: [L1, L2], k: 1}
""", True),
    "ideal coupling k = 1, a voltage source on one winding, a capacitor on the other": ("""
  V1: {type: voltage_source, nodes: [p, ground], waveform: 1}
  L1: {type: inductor, nodes: [p, ground], L: 1}
  L2: {type: inductor, nodes: [s, ground], L: 4}
  C2: {type: capacitor, nodes: [s, ground], C: 2}
  K: {type: mutual_inductance, inductors: [L1, L2], k: 1}
""", False),
    "coupling k = 0.5 of two inductors": ("""
  V1: {type: voltage_source, nodes: [in, ground], waveform: 1}
  R1: {type: resistor, nodes: [in, p], R: 1}
  L1: {type: inductor, nodes: [p, ground], L: 1}
  L2: {type: inductor, nodes: [s, ground], L: 4}
  R2: {type: resistor, nodes: [s, ground], R: 2}
  K: {type: mutual_inductance, inductors: [L1, L2], k: 0.5}
""", True),
}


@pytest.mark.parametrize("case", list(CASES))
def test_index_of_hand_cases(case):
    """Each case's verdict, and the exact reference's, as the reasoning in its name says."""
    body, expected = CASES[case]
    net = loads("netsim: 1\nname: h\nelements:" + body + "probes: []\n")
    topology.check(net)
    assert topology.index_one(net) is expected
    assert (exact_verdict(net) == "one") is expected


BENCH = Path(__file__).resolve().parents[2] / "benchmarks"


def _motors(n, rtol, method=None):
    sys.path.insert(0, str(BENCH))
    try:
        import circuits
        import reference
    finally:
        sys.path.remove(str(BENCH))
    c = circuits.circuit("motors", n)
    net = netsim.loads(circuits.netsim_netlist(c, rtol, method), file=f"{c.name}.yaml")
    return c, net, reference


def test_motor_chain_takes_the_sparse_path():
    """A 500-section motor chain (4,000 unknowns): index 1, so `auto` runs radau5."""
    from netsim.engine.signals import prepare
    from netsim.engine.transient import choose

    _, net, _ = _motors(500, 1e-4)
    assert topology.index_one(net)
    prep = prepare(net, None, (), reduce=False)
    assert choose(net, prep, "auto", 0.5)[0] == "sparse"


def test_sparse_radau5_on_a_motor_chain_matches_the_hand_ode():
    """radau5 (rtol 1e-7) on 12 sections against DOP853 rtol 1e-11 on the hand-derived ODE
    of benchmarks/motors.py: error below 1e-6 of the largest probe peak."""
    c, net, reference = _motors(12, 1e-7, "radau5")
    res = netsim.simulate(net)
    assert res.method.startswith("radau5")
    ref = reference.solve(c)
    assert reference.max_error(res.values, ref) < 1e-6


def test_radau5_matches_the_exact_path_on_random_index_one_coupler_networks():
    """On every random network index_one accepts (with a source), the sparse radau5 run at
    rtol 1e-9 agrees with `auto`'s exact path (the reduced ODE) to 1e-7 of the largest
    probe peak: the sparse stepper takes couplers and controlled sources as they are."""
    ran = 0
    for text, net in _coupler_networks(120, seed=14):
        if not topology.index_one(net):
            continue
        probes = ", ".join(f"v({n})" for n in sorted(net.nodes))
        full = (text.replace("probes: [v(n1)]\n", f"probes: [{probes}]\n")
                + "analyses:\n  transient: {stop: 2, step: 0.05, rtol: 1e-9, method: %s}\n")
        exact = netsim.simulate(netsim.loads(full % "auto"))
        peak = np.abs(exact.values).max()
        if peak == 0:
            continue                        # no source reaches the probes
        sparse = netsim.simulate(netsim.loads(full % "radau5"))
        assert sparse.method.startswith("radau5")
        assert np.abs(sparse.values - exact.values).max() <= 1e-7 * peak, full
        ran += 1
    assert ran >= 25
