"""`netsim fit` (netsim.studies.fit): b1 recovered from the issue's synthetic measurement.

The measurement (tests/data/synthetic.py) is the rail model with b1 = 45 N·s/m, shifted by
0.3 s, with 2 % noise, a DC offset, at 200 Hz. The fit starts from the Table II netlist
(b1 = 57.53 N·s/m) and must land within 2 % of 45, with a 95 % interval that holds it.
"""
from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from netsim.cli.main import main

HERE = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("synthetic", HERE / "data" / "synthetic.py")
synthetic = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(synthetic)
NETLIST = str(synthetic.NETLIST)


@pytest.fixture(scope="module")
def measured(tmp_path_factory):
    path = tmp_path_factory.mktemp("fit") / "synthetic.csv"
    synthetic.make(path)
    return path


def test_fit_recovers_b1(measured, capsys):
    code = main(["fit", NETLIST, str(measured), "--free", "b1", "--map", "a(body)=acc_z",
                 "--detrend", "constant", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0
    b1 = out["parameters"]["b1"]
    assert set(b1) >= {"value", "ci95"} and set(out) >= {"parameters", "residual_rms"}
    assert abs(b1["value"] - synthetic.B1_TRUE) / synthetic.B1_TRUE < 0.02
    lo, hi = b1["ci95"]
    assert lo < synthetic.B1_TRUE < hi and lo < b1["value"] < hi
    assert (hi - lo) / 2 / b1["value"] < 0.03                   # a useful interval, not a vacuous one
    # the residual is the noise: 2 % of the signal's RMS
    rms = out["signals"][0]["rms_measured"]
    assert out["residual_rms"] == pytest.approx(synthetic.NOISE * rms, rel=0.15)
    assert out["shift"]["method"] == "fitted"
    assert out["shift"]["value"] == pytest.approx(synthetic.SHIFT, abs=1e-3)
    assert out["simulations"] < 40


def test_fit_input_errors(measured, capsys):
    assert main(["fit", NETLIST, str(measured), "--free", "b9", "--map", "a(body)=acc_z"]) == 2
    assert "no parameter 'b9'" in capsys.readouterr().err
    assert main(["fit", NETLIST, str(measured), "--free", "b1", "--map", "a(body)=nope"]) == 2
    assert "no column 'nope'" in capsys.readouterr().err
