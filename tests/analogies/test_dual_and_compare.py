"""`netsim dual` and `netsim compare`: both analogies, both directions, signs, planarity.

Reference: the source netlist itself. An analog is correct when every probe of the source
pairs with one of the analog and agrees after scaling, to 1e-6 of the source probe's RMS
(the contract's default `compare --tol`), with rtol 1e-9 in both simulations.
"""
from __future__ import annotations

import glob
import os
import subprocess
import sys

import networkx as nx
import pytest

import netsim
from netsim.analogies.compare import compare
from netsim.analogies.dual import build, write

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
RAIL = os.path.join(ROOT, "netlists", "rail2dof_mech.yaml")
QCAR = os.path.join(ROOT, "netlists", "examples", "quarter_car.yaml")


def _dual(path_or_net, analogy, scale, tmp_path, name="dual.yaml"):
    net = netsim.load(path_or_net) if isinstance(path_or_net, str) else path_or_net
    out = tmp_path / name
    d = build(net, analogy, scale)
    out.write_text(write(d, str(out)))
    return net, netsim.load(str(out)), d


def _tight(net):
    net.analyses["transient"].rtol = 1e-9
    return net


@pytest.mark.parametrize("path", [RAIL, QCAR])
@pytest.mark.parametrize("analogy,scale", [("mobility", 100.0), ("impedance", 100.0), ("impedance", 1.0)])
def test_dual_then_compare_pairs_every_probe(path, analogy, scale, tmp_path):
    """Every probe of the source pairs with the analog's and agrees to 1e-6 relative."""
    src, dual, d = _dual(path, analogy, scale, tmp_path)
    assert not d.unpaired
    cmp = compare(_tight(src), _tight(dual), tol=1e-6)
    assert not cmp.unpaired
    assert {p.a for p in cmp.pairs} >= {p.text for p in src.probes}
    worst = max(p.rel_diff for p in cmp.pairs)
    assert cmp.ok, cmp.table()
    assert worst <= 1e-6


def test_mobility_dual_of_dual_is_the_original(tmp_path):
    """mech -> elec -> mech gives back the same elements, values, nodes and names."""
    src, elec, _ = _dual(RAIL, "mobility", 100.0, tmp_path, "e.yaml")
    _, back, _ = _dual(elec, "mobility", 100.0, tmp_path, "m.yaml")
    assert list(back.elements) == list(src.elements)
    for name, el in src.elements.items():
        b = back.elements[name]
        assert b.etype.name == el.etype.name and b.nodes == el.nodes
        if el.value is not None:      # sources carry waveforms, not values
            assert b.value == pytest.approx(el.value, rel=1e-14)


def _graph(net):
    g = nx.MultiGraph()
    for el in net.elements.values():
        g.add_edge(*el.nodes, type=el.etype.name, value=round(el.value, 9) if el.value else None)
    return g


def test_impedance_dual_of_dual_is_isomorphic_for_a_3_connected_network(tmp_path):
    """A 3-connected planar network has one embedding, so its double dual is the original."""
    text = """
netsim: 1
name: k4
domain: translational
elements:
  Ma: {type: mass, nodes: [a], m: 1 kg}
  Mb: {type: mass, nodes: [b], m: 2 kg}
  Mc: {type: mass, nodes: [c], m: 3 kg}
  Kab: {type: spring, nodes: [a, b], k: 100 N/m}
  Kbc: {type: spring, nodes: [b, c], k: 200 N/m}
  Bca: {type: damper, nodes: [c, a], b: 5 N*s/m}
analyses: {transient: {stop: 2 s, step: 10 ms, rtol: 1e-9, initial: {v(a): 1 m/s}}}
probes: [v(a), v(b), v(c), f(Kab), f(Kbc), f(Bca)]
"""
    src = netsim.loads(text, file=str(tmp_path / "k4.yaml"))
    (tmp_path / "k4.yaml").write_text(text)
    _, elec, _ = _dual(src, "impedance", 10.0, tmp_path, "e.yaml")
    _, back, _ = _dual(elec, "impedance", 10.0, tmp_path, "m.yaml")
    match = lambda x, y: x["type"] == y["type"] and x["value"] == y["value"]  # noqa: E731
    assert nx.is_isomorphic(_graph(src), _graph(back), edge_match=lambda a, b: sorted(
        (v["type"], v["value"]) for v in a.values()) == sorted((v["type"], v["value"]) for v in b.values()))
    assert match({"type": 1, "value": 2}, {"type": 1, "value": 2})
    cmp = compare(src, elec, tol=1e-6)
    assert cmp.ok, cmp.table()


def test_impedance_double_dual_of_rail_model_is_element_for_element_equivalent(tmp_path):
    """The rail model is only 2-connected: its double dual may reorder a series chain (a Whitney
    twist), but every element keeps its value and its through and across waveforms."""
    src, elec, _ = _dual(RAIL, "impedance", 100.0, tmp_path, "e.yaml")
    _, back, _ = _dual(elec, "impedance", 100.0, tmp_path, "m.yaml")
    assert sorted(back.elements) == sorted(src.elements)
    for name, el in src.elements.items():
        assert back.elements[name].etype.name == el.etype.name
        if el.value is not None:
            assert back.elements[name].value == pytest.approx(el.value, rel=1e-14)
    probes = [f"f({n})" for n in src.elements]
    a = netsim.simulate(src, probes=probes)
    b = netsim.simulate(back, probes=probes)
    for p in probes:
        peak = max(abs(a[p]).max(), 1e-30)
        assert abs(a[p] - b[p]).max() <= 1e-7 * peak, p


def test_force_source_signs_under_both_analogies(tmp_path):
    """A through source pushes into its second node; its dual carries the sign exactly."""
    text = """
netsim: 1
name: pushed
domain: translational
elements:
  M: {type: mass, nodes: [a], m: 2 kg}
  K: {type: spring, nodes: [a, ground], k: 50 N/m}
  B: {type: damper, nodes: [a, ground], b: 3 N*s/m}
  F: {type: force_source, nodes: [ground, a], waveform: {shape: pulse, high: 4 N, delay: 0.1 s, width: 0.2 s}}
analyses: {transient: {stop: 1.5 s, step: 5 ms, rtol: 1e-9}}
probes: [v(a), x(a), f(F), f(K), f(M), f(B)]
"""
    (tmp_path / "pushed.yaml").write_text(text)
    src = netsim.load(str(tmp_path / "pushed.yaml"))
    res = netsim.simulate(src)
    # pushing into a (F from ground to a) moves a in the positive direction first
    i_first = (res.t > 0.1) & (res.t < 0.2)
    assert (res["v(a)"][i_first] > 0).all()
    assert res["f(F)"].max() == pytest.approx(4.0)
    # KCL at a: the element forces leaving a balance the source pushing in
    import numpy as np
    assert np.abs(res["f(M)"] + res["f(K)"] + res["f(B)"] - res["f(F)"]).max() < 1e-8
    for analogy in ("mobility", "impedance"):
        _, dual, d = _dual(src, analogy, 10.0, tmp_path, f"{analogy}.yaml")
        cmp = compare(src, dual, tol=1e-6)
        assert cmp.ok and not cmp.unpaired, cmp.table()


def test_non_planar_network_has_no_impedance_dual(tmp_path):
    """K5 of masses and springs (ground is one of the five nodes): exit 2, message says planar."""
    nodes = ["a", "b", "c", "d"]
    lines = ["netsim: 1", "name: k5", "domain: translational", "elements:"]
    lines += [f"  M{n}: {{type: mass, nodes: [{n}], m: 1 kg}}" for n in nodes]
    lines += [f"  K{x}{y}: {{type: spring, nodes: [{x}, {y}], k: 10 N/m}}"
              for i, x in enumerate(nodes) for y in nodes[i + 1:]]
    path = tmp_path / "k5.yaml"
    path.write_text("\n".join(lines) + "\n")
    r = subprocess.run([sys.executable, "-m", "netsim", "dual", str(path), "--analogy", "impedance"],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert "planar" in r.stderr and "mobility" in r.stderr
    assert f"{path}:" in r.stderr and "Traceback" not in r.stderr
    r = subprocess.run([sys.executable, "-m", "netsim", "dual", str(path)], capture_output=True, text=True)
    assert r.returncode == 0 and "capacitor" in r.stdout


def test_cli_compare_mech_elec_in_project_root(tmp_path):
    """`netsim compare mech elec` resolves the names and passes; the as-built circuit does not."""
    r = subprocess.run([sys.executable, "-m", "netsim", "compare", "mech", "elec", "--json", "--plot",
                        str(tmp_path / "fig7.png")], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    import json
    out = json.loads(r.stdout)
    assert out["ok"] is True and len(out["pairs"]) >= 9
    assert all(p["rel_diff"] <= 1e-6 for p in out["pairs"])
    assert (tmp_path / "fig7.png").stat().st_size > 10_000
    r = subprocess.run([sys.executable, "-m", "netsim", "compare", "netlists/rail2dof_mech.yaml",
                        "netlists/rail2dof_elec_built.yaml", "--json"], capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 1
    worst = max(p["rel_diff"] for p in json.loads(r.stdout)["pairs"])
    assert 1e-4 < worst < 0.02   # a fraction of a percent to about one percent: Table III rounding


def test_name_resolution_ambiguity_is_an_input_error(tmp_path):
    """A name that matches several netlists/*_NAME.yaml is an input error listing them."""
    (tmp_path / "netlists").mkdir()
    for n in ("a_x", "b_x"):
        (tmp_path / "netlists" / f"{n}.yaml").write_text(open(RAIL).read())
    r = subprocess.run([sys.executable, "-m", "netsim", "compare", "x", "x"], capture_output=True,
                       text=True, cwd=tmp_path)
    assert r.returncode == 2 and "a_x.yaml" in r.stderr and "b_x.yaml" in r.stderr


@pytest.mark.parametrize("path", sorted(glob.glob(os.path.join(ROOT, "tests", "others", "*.yaml"))))
def test_duals_of_netlists_written_by_others(path, tmp_path):
    """Netlists netsim has never seen: both analogies, then compare, every probe paired."""
    src = netsim.load(path)
    if set(src.node_domain.values()) != {"translational"}:
        pytest.skip("electrical netlist")
    for analogy in ("mobility", "impedance"):
        try:
            _, dual, d = _dual(src, analogy, 1.0, tmp_path, f"{analogy}.yaml")
        except netsim.InputError as exc:
            pytest.fail(f"{analogy}: {exc.lines()}")
        cmp = compare(_tight(src), _tight(dual), tol=1e-6)
        assert not cmp.unpaired and cmp.ok, (analogy, cmp.unpaired, cmp.table())
