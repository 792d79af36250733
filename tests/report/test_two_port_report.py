"""The report floor knows two-port elements: a network with the library's ideal
transformer is explained by `netsim check` (its ports listed with their domains, the order
from the exact reduction) and drawn by `netsim draw` (one box joining both sides)."""
from __future__ import annotations

from pathlib import Path

import pytest

from netsim.model.netlist import loads

TEXT = ("netsim: 1\nname: tr\ndomain: electrical\nelements:\n"
        "  V: {type: voltage_source, nodes: [in, ground], waveform: 1}\n"
        "  X: {type: transformer, nodes: [in, ground, out, ground], n: 2}\n"
        "  R: {type: resistor, nodes: [out, ground], R: 10}\n"
        "analyses:\n  transient: {stop: 1 ms, step: 0.05 ms}\n"
        "probes: [v(in), v(out)]\n")


@pytest.fixture
def transformer_net():
    """The network V -> X (n = 2) -> R."""
    return loads(TEXT)


def test_check_lists_each_port(transformer_net):
    from netsim.report.check import explain
    from netsim.report.check_text import as_dict, text

    rep = explain(transformer_net)
    out = text(rep)
    assert "  couplers (1):" in out
    assert "    X  transformer     a (electrical): in -> ground, b (electrical): out -> ground  2\n" in out
    assert rep.states["order"] == 0 and rep.topology is None
    assert as_dict(rep)["elements"]["X"]["nodes"] == ["in", "ground", "out", "ground"]


def test_draw_gives_the_coupler_one_box(transformer_net, tmp_path):
    """The transformer is not a branch of either side: it is one box (a `Link`) between
    its ports' nodes, port a's terminals wired to `in` and ground, port b's to `out`."""
    from netsim.report.draw import draw_file
    from netsim.report.draw_layout import branches, ground_drops, layout, links

    assert [(b.el.name, b.p, b.n) for b in branches(transformer_net)] == [
        ("V", "in", "ground"), ("R", "out", "ground")]
    (ln,) = links(transformer_net)
    assert ln.el.name == "X" and ln.tops == ("in", "out") and ln.bottoms == ("ground", "ground")
    assert ln.line is None and ln.edges() == [("in", "out")]
    drops = ground_drops(transformer_net)
    assert [b.el.name for b in drops["in"][0]] == ["V"]
    assert [b.el.name for b in drops["out"][0]] == ["R"]
    pos = layout(transformer_net)
    assert pos["in"][1] == pos["out"][1] and pos["out"][0] > pos["in"][0]   # one line
    path, names = draw_file(transformer_net, str(tmp_path / "tr.svg"))
    svg = Path(path).read_text()
    assert names == ["tr"] and svg.count('id="coupler:X"') == 1 and svg.count('id="label:X"') == 1
