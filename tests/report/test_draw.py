"""`netsim draw`: a PNG of the network, with symbols by kind; a dual beside its source network."""
from __future__ import annotations

import glob
import os
from pathlib import Path

import pytest

import netsim
from netsim.cli.main import main
from netsim.report.draw_layout import layout
from netsim.report.draw_symbols import symbol

REPO = Path(__file__).resolve().parents[2]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def run(capsys, *argv):
    """cli.main in-process: (status, stdout, stderr)."""
    status = main(list(argv))
    out = capsys.readouterr()
    return status, out.out, out.err


def test_draw_rail(tmp_path, capsys):
    png = tmp_path / "rail.png"
    status, out, err = run(capsys, "draw", str(REPO / "netlists" / "rail2dof_mech.yaml"), "-o", str(png))
    assert status == 0, err
    assert png.read_bytes()[:8] == PNG_MAGIC and png.stat().st_size > 10_000
    assert "rail2dof_mech" in out


def test_default_output_in_out_dir(tmp_path, capsys):
    status, _, err = run(capsys, "draw", str(REPO / "netlists" / "examples" / "rc_step.yaml"),
                         "--out", str(tmp_path))
    assert status == 0, err
    assert (tmp_path / "rc_step_network.png").is_file()


def test_dual_is_drawn_beside_its_source(tmp_path, capsys):
    png = tmp_path / "elec.png"
    status, out, err = run(capsys, "draw", str(REPO / "netlists" / "rail2dof_elec.yaml"), "-o", str(png))
    assert status == 0, err
    assert "rail2dof_mech | rail2dof_elec" in out
    status, out, _ = run(capsys, "draw", str(REPO / "netlists" / "rail2dof_elec.yaml"), "-o", str(png),
                         "--single")
    assert status == 0 and "rail2dof_mech" not in out


def test_impedance_dual(tmp_path, capsys):
    dual = tmp_path / "imp.yaml"
    assert main(["dual", str(REPO / "netlists" / "rail2dof_mech.yaml"), "--analogy", "impedance",
                 "-o", str(dual)]) == 0
    status, out, err = run(capsys, "draw", str(dual), "-o", str(tmp_path / "imp.png"))
    assert status == 0, err
    assert (tmp_path / "imp.png").is_file()


NETS = sorted(glob.glob(str(REPO / "netlists" / "**" / "*.yaml"), recursive=True)
              + glob.glob(str(REPO / "tests" / "others" / "*.yaml")))


@pytest.mark.parametrize("path", NETS, ids=[os.path.relpath(p, REPO) for p in NETS])
def test_every_netlist_draws(tmp_path, capsys, path):
    status, _, err = run(capsys, "draw", path, "-o", str(tmp_path / "x.png"), "--single")
    assert status == 0, err


def test_layout_chain_and_general():
    net = netsim.load(str(REPO / "netlists" / "examples" / "rlc_ladder.yaml"))
    pos = layout(net)
    assert {y for _, y in pos.values()} == {0.0}                  # a chain: one line
    xs = [pos[n][0] for n in ("in", "a1", "n1", "a2", "n2", "a3", "out")]
    assert xs == sorted(xs)                                         # from the source end
    loop = netsim.loads("netsim: 1\nname: loop\ndomain: electrical\nelements:\n"
                        "  V: {type: voltage_source, nodes: [a, 0], waveform: 1 V}\n"
                        "  R1: {type: resistor, nodes: [a, b], R: 1}\n"
                        "  R2: {type: resistor, nodes: [b, c], R: 1}\n"
                        "  R3: {type: resistor, nodes: [c, a], R: 1}\n"
                        "  R4: {type: resistor, nodes: [c, d], R: 1}\n"
                        "  R5: {type: resistor, nodes: [d, b], R: 1}\n"
                        "  C: {type: capacitor, nodes: [d, 0], C: 1}\n")
    pos = layout(loop)
    assert set(pos) == {"a", "b", "c", "d"}
    assert len({p for p in pos.values()}) == 4                      # distinct positions
    assert layout(loop) == pos                                      # deterministic


def test_symbols_by_kind():
    net = netsim.load(str(REPO / "netlists" / "rail2dof_mech.yaml"))
    els = net.elements
    assert len(symbol(els["K1"], True)[0][0]) > 8                   # zigzag spring
    assert symbol(els["Y"], True)[1]                                # a circle for a source
    assert symbol(els["M1"], True) != symbol(els["M1"], False)      # box vs plates
    assert symbol(els["B1"], True) != symbol(els["K1"], True)       # dashpot vs zigzag


def test_bad_netlist_is_an_input_error(tmp_path, capsys):
    p = tmp_path / "bad.yaml"
    p.write_text("netsim: 1\nname: b\nelements:\n  M: {type: mass, nodes: [a], m: -1 kg}\n")
    status, _, err = run(capsys, "draw", str(p), "-o", str(tmp_path / "b.png"))
    assert status == 2 and err.startswith(f"{p}:4:")
    assert not (tmp_path / "b.png").exists()
