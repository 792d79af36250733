"""The report floor works port by port: a network with a two-port element (an ideal
transformer, added as in tests/engine/test_stamps.py to the kind table and a copy of the
library, not a kind of netsim yet) is explained by `netsim check` and drawn by `netsim draw`
with no change to them: its ports listed, one symbol per port."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from netsim.model import kinds, library
from netsim.model.kinds import Entry, Kind, Term, X
from netsim.model.netlist import loads

TEXT = ("netsim: 1\nname: tr\ndomain: electrical\nelements:\n"
        "  V: {type: voltage_source, nodes: [in, ground], waveform: 1}\n"
        "  X: {type: ideal_transformer, nodes: [in, ground, out, ground], n: 2}\n"
        "  R: {type: resistor, nodes: [out, ground], R: 10}\n"
        "analyses:\n  transient: {stop: 1 ms, step: 0.05 ms}\n"
        "probes: [v(in), v(out)]\n")


@pytest.fixture
def transformer_net(tmp_path, monkeypatch):
    """The network V -> X (n = 2) -> R, with the transformer kind and type added.

    The kind and the library type are test_stamps.py's, written again on purpose until a
    shared fixture in conftest.py holds them (one test file does not import another)."""
    lib = tmp_path / "components"
    shutil.copytree(Path(__file__).resolve().parents[2] / "components", lib)
    with open(lib / "electrical.yaml", "a") as fh:
        fh.write("  ideal_transformer:\n    kind: transformer\n    parameter: {name: n, unit: ''}\n"
                 "    p: direct\n    nodes: [a_p, a_n, b_p, b_n]\n"
                 "    ports: {a: electrical, b: electrical}\n")
    kind = Kind("transformer", "transformers", "across(a) = p·across(b)",
                through=((Term(X, "j0", "1"),), (Term(X, "j0", "-p"),)), unknowns=("j0",),
                rows=(Entry("G", "j0", "p0", "1"), Entry("G", "j0", "n0", "-1"),
                      Entry("G", "j0", "p1", "-p"), Entry("G", "j0", "n1", "p")))
    monkeypatch.setitem(kinds.KINDS, "transformer", kind)
    monkeypatch.setenv("NETSIM_COMPONENTS", str(lib))
    caches = [getattr(library, n) for n in ("domains", "_all_types", "parts", "analogies")
              if hasattr(getattr(library, n, None), "cache_clear")]
    for fn in caches:
        fn.cache_clear()
    yield loads(TEXT)
    monkeypatch.delenv("NETSIM_COMPONENTS")
    for fn in caches:
        fn.cache_clear()


def test_check_lists_each_port(transformer_net):
    from netsim.report.check import explain
    from netsim.report.check_text import as_dict, text

    rep = explain(transformer_net)
    out = text(rep)
    assert "  transformers (1):" in out
    assert "    X  ideal_transformer  in -> ground, out -> ground  2\n" in out
    assert rep.states["order"] == 0 and rep.topology is None
    assert as_dict(rep)["elements"]["X"]["nodes"] == ["in", "ground", "out", "ground"]


def test_draw_gives_each_port_a_symbol(transformer_net, tmp_path):
    from netsim.report.draw import draw_file
    from netsim.report.draw_layout import branches, ground_drops

    assert [(b.el.name, b.p, b.n) for b in branches(transformer_net)] == [
        ("V", "in", "ground"), ("X", "in", "ground"), ("X", "out", "ground"), ("R", "out", "ground")]
    drops = ground_drops(transformer_net)
    assert [b.el.name for b in drops["in"][0]] == ["V", "X"]
    assert [b.el.name for b in drops["out"][0]] == ["X", "R"]
    path, names = draw_file(transformer_net, str(tmp_path / "tr.svg"))
    svg = Path(path).read_text()
    assert names == ["tr"] and svg.count('id="label:X"') == 2      # a labelled symbol per port
