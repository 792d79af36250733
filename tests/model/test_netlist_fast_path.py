"""netsim.model.netlist: the fast path for plain elements against the careful path alone.

Reference: the same netlists built with the fast path switched off (every element through
`_element`, the code that existed before it). Both must give the same network -- elements
in order with their types, nodes, values, raw entries and positions; nodes in order with
their domains; probes and analyses -- or the same error at the same FILE:LINE:COL.
Netlists: random ones of both domains, then each mutated by one of the mistakes a user
makes in an element (or by a value that only the careful path can evaluate).
"""
from __future__ import annotations

import random

import pytest

import netsim
from netsim.model import netlist
from netsim.errors import NetsimError

MECH = [("mass", "m", 1), ("spring", "k", 2), ("damper", "b", 2)]
ELEC = [("capacitor", "C", 2), ("inductor", "L", 2), ("resistor", "R", 2)]
UNITS = {"m": "kg", "k": "N/m", "b": "N*s/m", "C": "F", "L": "H", "R": "ohm"}


def netlist_text(rnd: random.Random, n: int, default_domain: bool = True) -> str:
    mech = rnd.random() < 0.5
    kinds = MECH if mech else ELEC
    src = "velocity_source" if mech else "voltage_source"
    nodes = ["ground", "gnd", "0", 0, 1, "a", "b", "c", "n1", "n2", "x y"]
    lines = ["netsim: 1", "name: fast", "parameters:", "  p1: 2.5", "  p2: 3 " + ("kg" if mech else "F")]
    if default_domain:
        lines.insert(2, f"domain: {'translational' if mech else 'electrical'}")
    lines.append("elements:")
    lines.append(f"  S: {{type: {src}, nodes: [a, ground], waveform: 1}}")
    for e in range(n):
        etype, param, arity = rnd.choice(kinds)
        if arity == 1:
            ends = [rnd.choice(nodes[3:])]
        else:
            a = rnd.choice(nodes)
            ends = [a, rnd.choice([x for x in nodes if x != a])]
        value = rnd.choice(["1", "2.5e-3", "7", "p1", f"4 {UNITS[param]}", "1e3"])
        lines.append(f"  E{e}: {{type: {etype}, nodes: [{', '.join(map(str, ends))}], {param}: {value}}}")
    lines += ["analyses:", "  transient: {stop: 1 ms, step: 0.1 ms}"]
    return "\n".join(lines) + "\n"


MISTAKES = [
    lambda t: t.replace("type: spring", "type: sprung", 1),
    lambda t: t.replace("type: resistor", "type: [resistor]", 1),
    lambda t: t.replace("type: damper", "type: 3", 1),
    lambda t: t.replace("nodes: [", "nodes: [[", 1).replace("],", "]],", 1),
    lambda t: t.replace("nodes: [a, b]", "nodes: [a, a]", 1),
    lambda t: t.replace("nodes: [a", "nodes: [1.5", 1),
    lambda t: t.replace("nodes: [b", "nodes: [true", 1),
    lambda t: t.replace("nodes: [c", "nodes: [null", 1),
    lambda t: t.replace("nodes: [n1", "nodes: [{x: 1}", 1),
    lambda t: t.replace("type: mass, nodes: [", "type: mass, nodes: [q, ", 1),
    lambda t: t.replace("type: spring, nodes: [", "type: spring, nodes: [q, ", 1),
    lambda t: t.replace("nodes: [a, b]", "nodes: []", 1),
    lambda t: t.replace("nodes: [a, b]", "nodes: a", 1),
    lambda t: t.replace(", k: 1}", "}", 1).replace(", R: 1}", "}", 1),
    lambda t: t.replace(", k: 1}", ", k: 1, x: 2}", 1).replace(", R: 1}", ", R: 1, x: 2}", 1),
    lambda t: t.replace(", k: 1}", ", k: 1, domain: translational}", 1)
               .replace(", R: 1}", ", R: 1, domain: electrical}", 1),
    lambda t: t.replace(", k: 1}", ", k: 1, domain: electrical}", 1)
               .replace(", R: 1}", ", R: 1, domain: translational}", 1),
    lambda t: t.replace(": 7}", ": -7}", 1),
    lambda t: t.replace(": 7}", ": 0}", 1),
    lambda t: t.replace(": 7}", ": .nan}", 1),
    lambda t: t.replace(": 7}", ": .inf}", 1),
    lambda t: t.replace(": 7}", ": true}", 1),
    lambda t: t.replace(": 7}", ": [7]}", 1),
    lambda t: t.replace(": 7}", ": 7 s}", 1),
    lambda t: t.replace(": 7}", ": p3}", 1),
    lambda t: t.replace(": 7}", ": 1" + "0" * 400 + "}", 1),
    lambda t: t.replace("  E1:", "  1.5:", 1),
    lambda t: t.replace("  E1:", "  true:", 1),
    lambda t: t.replace("  E1:", "  7:", 1),
    lambda t: t.replace("  E2:", "  S.x:", 1),
    lambda t: t.replace("  E1: {", "  E1: 5 #", 1),
    lambda t: t + "  K9: {type: spring, nodes: [a, b], k: 1}\n  R9: {type: resistor, nodes: [a, b], R: 1}\n",
    lambda t: t + "  P1: {type: part, part: suspension, ports: {top: a, bottom: b}, k: 1, b: 1}\n",
    # ground in any case; values beyond the float range or below its normal numbers
    lambda t: t.replace("ground", "GND").replace("gnd", "Ground"),
    lambda t: t.replace("nodes: [a, b]", "nodes: [a, gNd]", 1),
    lambda t: t.replace("type: mass, nodes: [", "type: mass, nodes: [GROUND, ", 1),
    lambda t: t.replace(": 7}", ": 1e-310}", 1),
    lambda t: t.replace(": 7}", ": -1e-310}", 1),
    lambda t: t.replace(": 7}", ": 1 km^103}", 1),
]


def outcome(text: str):
    try:
        net = netsim.loads(text, file="f.yaml")
    except NetsimError as exc:
        return ("error", exc.lines())
    except OverflowError as exc:        # an integer too large for a float: as before, not ours
        return ("overflow", str(exc))
    els = [(e.name, e.etype.name, e.nodes, e.value, e.waveform is None, e.raw is not None and
            dict(e.raw), tuple(e.pos), e.env is net.parameters, e.in_part)
           for e in net.elements.values()]
    return ("ok", els, list(net.nodes), dict(net.node_domain), [p.text for p in net.probes],
            sorted(net.analyses))


def compare(text: str, monkeypatch):
    fast = outcome(text)
    with monkeypatch.context() as m:
        m.setattr(netlist, "_fast_types", lambda types, default_domain: {})
        careful = outcome(text)
    assert fast == careful, text
    return fast[0]


def test_random_netlists(monkeypatch):
    rnd = random.Random(3)
    results = set()
    for _ in range(150):
        results.add(compare(netlist_text(rnd, rnd.randint(1, 25), rnd.random() < 0.8), monkeypatch))
    assert results == {"ok", "error"}


@pytest.mark.parametrize("i", range(len(MISTAKES)))
def test_mistakes(i, monkeypatch):
    rnd = random.Random(100 + i)
    for _ in range(12):
        text = netlist_text(rnd, 20)
        compare(MISTAKES[i](text), monkeypatch)
        compare(MISTAKES[i](text.replace("E3: {", "E3: {type: spring, nodes: [a, b], k: 1}\n  E3b: {")),
                monkeypatch)


def test_ground_in_any_case_on_both_paths(monkeypatch):
    """`GND`, `Ground`, `gNd` are the reference node (first-hour issue, item 8), on the fast
    path as on the careful one: no node of that name, every such end is `ground`."""
    rnd = random.Random(7)
    for _ in range(20):
        text = netlist_text(rnd, 15)
        for a, b in (("ground", "GND"), ("gnd", "Ground"), ("0", "gNd")):
            text = text.replace(f"[{a}", f"[{b}").replace(f"{a}]", f"{b}]")
        assert compare(text, monkeypatch) in ("ok", "error")
        fast = outcome(text)
        if fast[0] == "ok":
            assert not {"GND", "Ground", "gNd"} & set(fast[2]), text


def test_ports_on_both_paths(monkeypatch):
    """Elements with ports: the fast path's elements have the same ports (nodes and domain
    of each) as the careful path's, one port per two-terminal element."""
    def ports(text):
        try:
            net = netsim.loads(text, file="f.yaml")
        except NetsimError:             # a random netlist with a mistake: test_random_netlists
            return []
        return [(e.name, e.ports) for e in net.elements.values()]

    rnd = random.Random(11)
    seen = 0
    for _ in range(60):
        text = netlist_text(rnd, 15)
        fast = ports(text)
        seen += len(fast)
        with monkeypatch.context() as m:
            m.setattr(netlist, "_fast_types", lambda types, default_domain: {})
            assert ports(text) == fast
        for _name, el_ports in fast:
            assert len(el_ports) == 1 and el_ports[0].domain in ("translational", "electrical")
    assert seen > 60
