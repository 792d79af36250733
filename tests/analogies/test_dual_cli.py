"""`netsim dual NET [--analogy A] [--scale S | --scale DOMAIN=S ...] [--domains D1,D2] [--to D]`
on the command line (contract extension A3), then `netsim compare NET GENERATED.yaml` with no
more input at the default tolerance 1e-6. Needs netsim/cli/main.py's dual options (A3)."""
from __future__ import annotations

import os

import pytest

from netsim.cli.main import main

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "netlists")


def _path(name):
    return os.path.join(HERE, f"{name}.yaml")


@pytest.mark.parametrize("name,args", [
    ("dcm_spring", ["--analogy", "impedance", "--scale", "rotational=100"]),
    ("loudspeaker", ["--scale", "translational=100"]),
    ("cylinder", ["--analogy", "impedance", "--scale", "10", "--scale", "translational=100"]),
    ("cylinder", ["--domains", "translational"]),
    ("thermal_rc", ["--analogy", "impedance"]),
])
def test_cli_dual_then_compare(name, args, tmp_path, capsys):
    out = str(tmp_path / "analog.yaml")
    assert main(["dual", _path(name), *args, "-o", out]) == 0
    assert main(["compare", _path(name), out]) == 0
    assert "every pair within tolerance" in capsys.readouterr().out


@pytest.mark.parametrize("args,message", [
    (["--scale", "nope=3"], "'nope' is no domain"),
    (["--scale", "0"], "must be positive"),
    (["--scale", "hydraulic=2"], "hydraulic is not a converted domain"),
    (["--domains", "thermal"], "has no thermal domain"),
    (["--to", "translational"], "only an electrical network is converted back"),
])
def test_cli_dual_bad_options_exit_2(args, message, tmp_path, capsys):
    assert main(["dual", _path("dcm_spring"), *args]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
