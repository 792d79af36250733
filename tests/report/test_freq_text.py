"""The texts of the frequency domain (report/freq_text.py): a stage's damping ratio is written in
its own domain's parameters, and it is the number `stages` computes."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

import netsim
from netsim.analysis.modes import modes, stages
from netsim.report.freq_text import mode_summary, zeta_formula

NETLISTS = Path(__file__).resolve().parents[2] / "netlists"


def test_the_formula_is_in_each_domains_parameters():
    assert zeta_formula("translational") == "b/(2√(k·m))"     # the text netsim has always printed
    assert zeta_formula("electrical") == "1/(2R·√(C/L))"      # no b, k, m for an RLC stage


@pytest.mark.parametrize("name, formula", [
    ("rail2dof_mech", lambda v, st: v[st["damper"]] / (2 * math.sqrt(v[st["spring"]] * v[st["mass"]]))),
    ("rail2dof_elec", lambda v, st: 1 / (2 * v[st["damper"]] * math.sqrt(v[st["mass"]] / v[st["spring"]]))),
])
def test_the_formula_written_gives_the_damping_ratio(name, formula):
    """The written formula, evaluated with the elements' values, is each stage's ζ."""
    net = netsim.load(str(NETLISTS / f"{name}.yaml"))
    values = {e.name: e.value for e in net.elements.values()}
    sts = stages(net)
    assert len(sts) == 2
    for st in sts:
        assert formula(values, st) == pytest.approx(st["damping_ratio"], rel=1e-12)


def test_an_rlc_stage_line():
    net = netsim.load(str(NETLISTS / "rail2dof_elec.yaml"))
    lines = mode_summary(net, modes(net), stages(net))
    assert "  stage C1 on L1 ∥ R1: ζ = 1/(2R·√(C/L)) = 1.61 (overdamped), f_n = 3.572 Hz" \
           " (rest held rigid)" in lines
