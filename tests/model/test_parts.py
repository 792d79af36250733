"""Parts: `components/parts/` sub-networks with named ports, and the paper's model built from them.

`netlists/rail2dof_parts.yaml` is `rail2dof_mech.yaml` assembled from two `suspension` parts
and the `crank_slider_rail` part; both must give the same probes to 1e-9 of each probe's peak.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import netsim
from netsim.model.library import parts

REPO = Path(__file__).resolve().parents[2]
MECH = REPO / "netlists" / "rail2dof_mech.yaml"
PARTS = REPO / "netlists" / "rail2dof_parts.yaml"
# rail2dof_mech probe -> rail2dof_parts probe
PAIRS = {"v(body)": "v(body)", "a(body)": "a(body)", "x(body)": "x(body)", "v(bogie)": "v(bogie)",
         "x(bogie)": "x(bogie)", "x(rail)": "x(rail)", "v(rail)": "v(rail)",
         "f(K2)": "f(primary.K)", "f(Y)": "f(drive.Y)"}


def test_library_has_the_parts():
    lib = parts()
    assert list(lib["suspension"].spec["ports"]) == ["top", "bottom"]
    assert set(lib["suspension"].spec["parameters"]) == {"k", "b"}
    assert list(lib["crank_slider_rail"].spec["ports"]) == ["rail"]


def test_parts_netlist_uses_parts():
    doc = netsim.load(str(PARTS)).doc
    used = [e.get("part") for e in doc["elements"].values() if e.get("type") == "part"]
    assert used.count("suspension") == 2 and used.count("crank_slider_rail") == 1


def test_same_network_as_the_mechanical_netlist():
    a, b = netsim.load(str(MECH)), netsim.load(str(PARTS))
    ea = {(e.etype.name, e.nodes, e.value) for e in a.elements.values()}
    eb = {(e.etype.name, e.nodes, e.value) for e in b.elements.values()}
    assert ea == eb
    assert a.nodes == b.nodes


@pytest.fixture(scope="module")
def results():
    """Both netlists simulated once: (mech, parts)."""
    a, b = netsim.load(str(MECH)), netsim.load(str(PARTS))
    return netsim.simulate(a), netsim.simulate(b, probes=list(PAIRS.values()))


@pytest.mark.parametrize("pa", list(PAIRS))
def test_same_results(results, pa):
    ra, rb = results
    np.testing.assert_array_equal(ra.t, rb.t)
    x, y = ra[pa], rb[PAIRS[pa]]
    peak = np.max(np.abs(x))
    assert peak > 0
    assert np.max(np.abs(x - y)) <= 1e-9 * peak, f"{pa}: {np.max(np.abs(x - y)):.3g} vs peak {peak:.3g}"


def test_compare_command(capsys):
    """`netsim compare mech parts` pairs every probe through the parts netlist's map: exit 0."""
    import os

    from netsim.cli.main import main

    cwd = os.getcwd()
    os.chdir(REPO)
    try:
        status = main(["compare", "mech", "parts", "--json"])
    finally:
        os.chdir(cwd)
    import json

    out = json.loads(capsys.readouterr().out)
    assert status == 0 and out["ok"]
    assert {p["a"] for p in out["pairs"]} == set(PAIRS)
