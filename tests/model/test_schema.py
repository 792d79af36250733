"""The JSON Schema of the netlist format: valid draft 2020-12, in sync with the library, and
accepting every netlist the project ships (and rejecting structural mistakes)."""
from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
import yaml

jsonschema = pytest.importorskip("jsonschema")

from conftest import OTHER_NETLISTS, ROOT, SHIPPED_NETLISTS, run  # noqa: E402
from netsim.cli.main import main  # noqa: E402
from netsim.model.library import element_types, parts  # noqa: E402
from netsim.model.netlist import TOP_KEYS  # noqa: E402
from netsim.model.schema import SCHEMA_FILE, schema, schema_text  # noqa: E402
from netsim.model.sources import SHAPES  # noqa: E402

NETLISTS = [str(p) for p in SHIPPED_NETLISTS + OTHER_NETLISTS]


def plain(path_or_text):
    """A netlist loaded plainly (PyYAML's safe_load), as an editor's language server sees it."""
    text = Path(path_or_text).read_text() if os.path.isfile(str(path_or_text)) else path_or_text
    return json.loads(json.dumps(yaml.safe_load(text), default=str))


@pytest.fixture(scope="module")
def validator():
    """A draft 2020-12 validator of the generated schema (itself checked first)."""
    s = schema()
    jsonschema.Draft202012Validator.check_schema(s)
    return jsonschema.Draft202012Validator(s)


def test_schema_is_draft_2020_12(validator):
    assert schema()["$schema"] == "https://json-schema.org/draft/2020-12/schema"


def test_checked_in_file_is_current():
    """netsim/model/netlist.schema.json is what `netsim schema` prints (regenerate: python -m netsim.model.schema)."""
    with open(SCHEMA_FILE, encoding="utf-8") as fh:
        assert fh.read() == schema_text(), "run `python -m netsim.model.schema` to regenerate it"


def test_netsim_schema_prints_it(tmp_path):
    status, out, _ = run(["schema"])
    assert status == 0
    assert json.loads(out) == schema()
    out = tmp_path / "s.json"
    assert main(["schema", "-o", str(out)]) == 0
    assert json.loads(out.read_text()) == schema()


def test_in_sync_with_the_library():
    s = schema()
    el = s["$defs"]["element"]
    assert set(el["properties"]["type"]["enum"]) == set(element_types()) | {"part"}
    branches = {b["if"]["properties"]["type"]["const"]: b["then"] for b in el["allOf"]}
    for name, et in element_types().items():
        props = branches[name]["properties"]
        if et.params:               # several parameters (a switched element): each a key
            assert {n for n, _ in et.params} | {"type", "nodes", "domain"} == set(props), name
        else:
            assert (et.param or ("control" if et.control else "waveform")) in props, name
        if et.law:                  # its law key: a text, standing for the parameter
            assert props[et.law]["type"] == "string", name
            assert branches[name]["oneOf"] == [{"required": [et.param]}, {"required": [et.law]}]
        if len(et.ports) == 1:      # (a coupler's domains are its ports')
            assert props["domain"] == {"const": et.domain}
        else:
            assert "domain" not in props
            if et.ports:
                assert props["nodes"]["minItems"] == props["nodes"]["maxItems"] == 2 * len(et.ports)
    part_branch = branches["part"]
    assert set(part_branch["properties"]["part"]["enum"]) == set(parts())
    assert set(s["properties"]) == set(TOP_KEYS)
    shapes = s["$defs"]["waveform"]["anyOf"][1]["properties"]["shape"]["enum"]
    assert shapes == list(SHAPES)


@pytest.mark.parametrize("path", NETLISTS, ids=[os.path.relpath(p, ROOT) for p in NETLISTS])
def test_every_netlist_validates(validator, path):
    errors = [f"{list(e.absolute_path)}: {e.message}" for e in validator.iter_errors(plain(path))]
    assert not errors, "\n".join(errors)


GOOD = """
netsim: 1
name: s
domain: translational
elements:
  M: {type: mass, nodes: [a], m: 1 kg}
  K: {type: spring, nodes: [a, ground], k: 100 N/m}
"""


@pytest.mark.parametrize("old, new", [
    ("type: spring", "type: sprin"),                        # unknown type
    ("k: 100 N/m}", "kk: 100 N/m}"),                        # unknown key
    ("k: 100 N/m}", "k: 100 N/m, b: 1}"),                   # extra parameter
    ("nodes: [a, ground], k", "nodes: [a, ground, b], k"),  # three nodes
    ("nodes: [a], m", "nodes: [a, b], m"),                  # mass not to ground
    ("netsim: 1", "netsim: 2"),                             # unknown version
    ("elements:", "element:"),                              # misspelt top-level key
    ("domain: translational", "domain: thermal"),           # unknown domain
])
def test_structural_mistakes_are_rejected(validator, old, new):
    assert not list(validator.iter_errors(plain(GOOD)))
    bad = GOOD.replace(old, new)
    assert bad != GOOD
    assert list(validator.iter_errors(plain(bad))), f"schema accepts:\n{bad}"


def test_part_instances(validator):
    good = GOOD + "  S: {type: part, part: suspension, ports: {top: a, bottom: ground}, k: 1, b: 2}\n"
    assert not list(validator.iter_errors(plain(good)))
    for bad in (good.replace("part: suspension", "part: suspensio"),
                good.replace("bottom: ground", "botom: ground"),
                good.replace(", b: 2", ""),
                good.replace("b: 2", "b: 2, c: 3")):
        assert list(validator.iter_errors(plain(bad))), bad


def test_waveforms(validator):
    src = "  F: {type: force_source, nodes: [0, a], waveform: %s}\n"
    for ok in ("1 N", "{shape: sine, amplitude: 1 N, frequency: 2 Hz}",
               "{shape: pwl, points: [[0, 0], [1 s, 2 N]]}", "{shape: step, value: 1, gain: 2, derivative: 1}"):
        assert not list(validator.iter_errors(plain(GOOD + src % ok))), ok
    for bad in ("{shape: sinus, amplitude: 1}", "{shape: sine, amplitude: 1}",
                "{shape: sine, amplitude: 1, frequency: 1, phaze: 0}", "{amplitude: 1}",
                "{shape: step, value: 1, derivative: 3}"):
        assert list(validator.iter_errors(plain(GOOD + src % bad))), bad
