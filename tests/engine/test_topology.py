"""netsim.engine.topology: the union-find / scipy checks against the networkx ones they replace.

References: `tests/data/index_one_reference.py` (networkx) for `topology.index_one`, and
tests/data/topology_reference.py (the networkx `check` before this one) for `check`: the same
verdict, and for a singular network the same message, position and hint. Networks: the
project's netlists, the two of test_stepper, and random ones -- small (union-find) and
large (scipy), electrical and mechanical, many of them singular or not index 1.
"""
from __future__ import annotations

import glob
import importlib.util
import random
from pathlib import Path

import pytest

import netsim
from netsim.engine import topology

REPO = Path(__file__).resolve().parents[2]


def _reference(name):
    spec = importlib.util.spec_from_file_location(name, REPO / "tests" / "data" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


ref = _reference("topology_reference")
index_one_nx = _reference("index_one_reference").index_one

NETLISTS = sorted(glob.glob(str(REPO / "netlists" / "**" / "*.yaml"), recursive=True)
                  + glob.glob(str(REPO / "tests" / "others" / "*.yaml")))

VMASS = """
netsim: 1
name: vmass
elements:
  M: {type: mass, nodes: [a], m: 1 kg}
  V: {type: velocity_source, nodes: [a, ground], waveform: 1}
"""
FSPRING = """
netsim: 1
name: fspring
elements:
  M: {type: mass, nodes: [a], m: 1 kg}
  K: {type: spring, nodes: [a, j], k: 10 N/m}
  F: {type: force_source, nodes: [ground, j], waveform: 1}
"""

MECH = [("mass", 1), ("spring", 2), ("damper", 2), ("force_source", 2), ("velocity_source", 2)]
ELEC = [("capacitor", 2), ("inductor", 2), ("resistor", 2), ("current_source", 2),
        ("voltage_source", 2)]
PARAM = {"mass": "m", "spring": "k", "damper": "b", "capacitor": "C", "inductor": "L",
         "resistor": "R"}


def random_netlist(rnd: random.Random, n_elements: int, n_nodes: int, sources: float) -> str:
    """A random network of one domain; `sources` is the share of source elements."""
    domain, kinds = rnd.choice([("translational", MECH), ("electrical", ELEC)])
    passive = [k for k in kinds if k[0] in PARAM]
    active = [k for k in kinds if k[0] not in PARAM]
    nodes = ["ground"] + [f"n{i}" for i in range(n_nodes)]
    lines = ["netsim: 1", "name: random", f"domain: {domain}", "elements:"]
    for e in range(n_elements):
        etype, arity = rnd.choice(active if rnd.random() < sources else passive)
        if etype == "mass":
            ends = [rnd.choice(nodes[1:])]
        else:
            a = rnd.choice(nodes)
            b = rnd.choice([x for x in nodes if x != a])
            ends = [a, b]
        value = f", {PARAM[etype]}: {rnd.choice([1, 2.5, 1e-3])}" if etype in PARAM else ", waveform: 1"
        lines.append(f"  E{e}: {{type: {etype}, nodes: [{', '.join(ends)}]{value}}}")
    return "\n".join(lines) + "\n"


def chain_netlist(rnd: random.Random, n: int) -> str:
    """A long ladder or mass chain with a few random changes (a cut, an extra source, a loop)."""
    mech = rnd.random() < 0.5
    lines = ["netsim: 1", "name: chain", f"domain: {'translational' if mech else 'electrical'}",
             "elements:"]
    src = "velocity_source" if mech else "voltage_source"
    lines.append(f"  S0: {{type: {src}, nodes: [n0, ground], waveform: 1}}")
    for k in range(1, n + 1):
        a, b = f"n{k - 1}", f"n{k}"
        if mech:
            lines += [f"  K{k}: {{type: spring, nodes: [{a}, {b}], k: 1}}",
                      f"  B{k}: {{type: damper, nodes: [{a}, {b}], b: 1}}",
                      f"  M{k}: {{type: mass, nodes: [{b}], m: 1}}"]
        else:
            lines += [f"  R{k}: {{type: resistor, nodes: [{a}, x{k}], R: 1}}",
                      f"  L{k}: {{type: inductor, nodes: [x{k}, {b}], L: 1}}",
                      f"  C{k}: {{type: capacitor, nodes: [{b}, ground], C: 1}}"]
    change = rnd.choice(["none", "cut", "source", "loop", "through", "island"])
    k = rnd.randint(2, n - 1)
    if change == "cut":         # the far end hangs on through sources only
        drop = {f"K{k}", f"B{k}", f"R{k}", f"L{k}"}
        lines = [ln for ln in lines if ln.split(":")[0].strip() not in drop]
        lines.append(f"  F{k}: {{type: {'force' if mech else 'current'}_source,"
                     f" nodes: [n{k - 1}, n{k}], waveform: 1}}")
    elif change == "source":    # an across source on a node with an A-kind element
        lines.append(f"  S{k}: {{type: {src}, nodes: [n{k}, ground], waveform: 1}}")
    elif change == "loop":      # two across sources in parallel
        lines.append(f"  S{k}: {{type: {src}, nodes: [n0, ground], waveform: 2}}")
    elif change == "through":   # a through source in series with a T-kind element
        lines.append(f"  G{k}: {{type: {'force' if mech else 'current'}_source,"
                     f" nodes: [n{k}, z{k}], waveform: 1}}")
        lines.append(f"  T{k}: {{type: {'spring' if mech else 'inductor'}, nodes: [z{k}, ground],"
                     f" {'k' if mech else 'L'}: 1}}")
    elif change == "island":    # two nodes joined to nothing else
        lines.append(f"  I{k}: {{type: {'damper' if mech else 'resistor'}, nodes: [p{k}, q{k}],"
                     f" {'b' if mech else 'R'}: 1}}")
    return "\n".join(lines) + "\n"


def verdict(check, net):
    try:
        check(net)
    except netsim.errors.SimulationError as exc:
        return (type(exc).__name__, exc.message, exc.pos, exc.hint)
    return None


def compare(net):
    assert topology.index_one(net) == index_one_nx(net)
    assert verdict(topology.check, net) == verdict(ref.check, net)


@pytest.mark.parametrize("path", NETLISTS, ids=[str(Path(p).relative_to(REPO)) for p in NETLISTS])
def test_project_netlists(path):
    compare(netsim.load(path))


def test_not_index_one():
    for text in (VMASS, FSPRING):
        net = netsim.loads(text)
        assert topology.index_one(net) is False
        compare(net)


def test_random_small_networks():
    rnd = random.Random(1)
    seen = set()
    for _ in range(400):
        text = random_netlist(rnd, rnd.randint(1, 12), rnd.randint(1, 6), rnd.choice([0.1, 0.3, 0.6]))
        try:
            net = netsim.loads(text)
        except netsim.InputError:
            continue
        compare(net)
        seen.add((topology.index_one(net), verdict(topology.check, net) is None))
    assert seen == {(True, True), (True, False), (False, True), (False, False)}


def test_random_large_networks():
    """Above topology.LARGE elements the components come from scipy."""
    rnd = random.Random(2)
    outcomes = set()
    for _ in range(14):
        net = netsim.loads(chain_netlist(rnd, rnd.randint(700, 1500)))
        assert len(net.elements) > topology.LARGE
        compare(net)
        outcomes.add((topology.index_one(net), verdict(topology.check, net) is None))
    assert (True, True) in outcomes and (False, True) in outcomes and len(outcomes) >= 3
    net = netsim.loads(random_netlist(rnd, 3000, 800, 0.05))
    compare(net)
