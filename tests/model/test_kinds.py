"""netsim.model.kinds and the library's element types: every type's kind is in the kind table,
every type's ports are read from its `nodes:`, and a type name two domain files define is an
input error naming both files (NETSIM_COMPONENTS pointed at a copy of components/ with one
type duplicated). Reference: the domain files themselves, read as plain YAML data here.
"""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from netsim.errors import InputError
from netsim.model import kinds, library
from netsim.model.netlist import loads
from netsim.read.yamlpos import load_file

COMPONENTS = Path(__file__).resolve().parents[2] / "components"


def _clear():
    library.clear_caches()


@pytest.fixture
def library_at(monkeypatch):
    """Point the library at another folder for one test (and back, caches cleared)."""
    def point(folder):
        monkeypatch.setenv("NETSIM_COMPONENTS", str(folder))
        _clear()
    yield point
    monkeypatch.delenv("NETSIM_COMPONENTS", raising=False)
    _clear()


def _domain_files():
    for path in sorted(COMPONENTS.glob("*.yaml")):
        doc = load_file(str(path))
        if isinstance(doc, dict) and "domain" in doc:
            yield path, doc


def test_every_type_kind_is_in_the_table():
    types = library.element_types()
    assert types
    for et in types.values():
        assert et.kind in kinds.KINDS, et.name
        assert et.kind in kinds.TITLE


def test_every_type_ports_are_read():
    """Each domain file's types: their terminals and one port per pair in the file's domain;
    the coupler file's: two ports in the domains its `ports:` names; a coupling (mutual
    inductance) has none."""
    types = library.element_types()
    seen = 0
    for path in sorted(COMPONENTS.glob("*.yaml")):
        doc = load_file(str(path))
        entries = doc.get("elements") or doc.get("couplers") or {}
        for tname, spec in entries.items():
            et = types[tname]
            seen += 1
            if kinds.KINDS[et.kind].couples:
                assert et.ports == () and et.couples, tname
                continue
            assert et.terminals == tuple(spec["nodes"]), tname
            assert len(et.ports) == kinds.KINDS[et.kind].ports == len(spec["nodes"]) // 2
            want = [doc["domain"]] * len(et.ports) if "domain" in doc else list(spec["ports"].values())
            assert [port.domain for port in et.ports] == want, tname
    assert seen == len(types)


def test_kind_table_is_complete():
    """Each kind says its stamp, state, probes, symbolic law and analogs; check's titles."""
    assert set(kinds.TITLE) == set(kinds.KINDS) == {
        kinds.A, kinds.T, kinds.D, kinds.ACROSS_SOURCE, kinds.THROUGH_SOURCE,
        kinds.TRANSFORMER, kinds.GYRATOR, kinds.CONTROLLED_ACROSS, kinds.CONTROLLED_THROUGH,
        kinds.MUTUAL, kinds.LAW_T, kinds.LAW_D, kinds.LAW_A, kinds.STOP, kinds.FRICTION, kinds.DIODE, kinds.SWITCH}
    assert set(kinds.SWITCHED) == {kinds.STOP, kinds.FRICTION, kinds.DIODE, kinds.SWITCH}
    for kind in kinds.KINDS.values():
        assert kind.title
        if kind.modes:                  # switched: no analog in the library (B4), rows by mode
            assert len(kind.modes) == 2 and not kind.analog and not kind.rows
            assert "f" in kind.probes
            continue
        if kind.law_row:                # a law: the mobility analog only (B4)
            assert {a for a, _ in kind.analog} == {"mobility"} and kind.law_arg
            continue
        if kind.couples:                # a coupling of other elements: no port, no probe
            assert not kind.through and not kind.probes
            continue
        assert kind.stamp and "f" in kind.probes
        assert {a for a, _ in kind.analog} == {"mobility", "impedance"}
        assert kind.passive == (kind.name in kinds.PASSIVE)
    assert kinds.KINDS[kinds.A].analog_of("impedance") == kinds.T
    assert kinds.KINDS[kinds.A].state == kinds.ACROSS_STORE
    assert kinds.KINDS[kinds.T].state == kinds.THROUGH_STORE
    assert "a" not in kinds.KINDS[kinds.A].probes      # the rate of p·ẋ would need ẍ


def test_duplicate_type_name_across_domains(tmp_path, library_at):
    lib = tmp_path / "components"
    shutil.copytree(COMPONENTS, lib)
    elec = lib / "electrical.yaml"
    elec.write_text(elec.read_text() + "  mass:\n    kind: A\n    parameter: {name: C, unit: F}\n"
                    "    p: direct\n    nodes: [p, n]\n")
    library_at(lib)
    with pytest.raises(InputError) as err:
        library.element_types()
    msg = err.value.message
    assert "'mass'" in msg and str(elec) in msg and str(lib / "translational.yaml") in msg


def test_node_count_follows_the_ports():
    """The error for a wrong node count, as it has always read for two-terminal types."""
    def net(element):
        return ("netsim: 1\nname: n\ndomain: translational\nelements:\n"
                f"  X: {element}\n  M: {{type: mass, nodes: [a], m: 1}}\n")
    with pytest.raises(InputError, match=r"element X: spring takes two nodes \[p, n\], got 3"):
        loads(net("{type: spring, nodes: [a, b, c], k: 1}"))
    with pytest.raises(InputError, match=r"element X: spring takes two nodes \[p, n\], got 1"):
        loads(net("{type: spring, nodes: [a], k: 1}"))
    with pytest.raises(InputError, match=r"element X: mass takes \[node\] or \[node, ground\], got 3"):
        loads(net("{type: mass, nodes: [a, b, c], m: 1}"))
    el = loads(net("{type: spring, nodes: [a, ground], k: 1}")).elements["X"]
    assert el.nodes == ("a", "ground") and [p.nodes for p in el.ports] == [("a", "ground")]
    assert el.ports[0].domain == "translational"


def test_duplicate_domain_name(tmp_path, library_at):
    """Two files of one domain: an error naming both, not one file hiding the other."""
    lib = tmp_path / "components"
    shutil.copytree(COMPONENTS, lib)
    (lib / "electrical2.yaml").write_text((lib / "electrical.yaml").read_text())
    library_at(lib)
    with pytest.raises(InputError, match="domain 'electrical' is defined twice") as err:
        library.domains()
    assert str(lib / "electrical.yaml") in err.value.message
    assert str(lib / "electrical2.yaml") in err.value.message
