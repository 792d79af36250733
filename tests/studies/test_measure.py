"""`netsim compare NETLIST MEASURED.csv` (netsim.studies.measure): the paper's Tables IV/V from measured data.

The measurement is the issue's synthetic one (tests/data/synthetic.py): the rail model with
b1 = 45 N·s/m, recorded from 0.3 s of simulation time on, 2 % noise, a DC offset, 200 Hz.
It is compared with the Table II netlist (b1 = 57.53 N·s/m); the report's error % must equal
a direct numpy computation on the reported shift, and come close to the error % between the
two noise-free models.
"""
from __future__ import annotations

import argparse
import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pytest

import netsim
from netsim.cli.study import add_measured_arguments, compare_measured
from netsim.errors import InputError
from netsim.studies.align import Aligner, estimate_shift
from netsim.studies.measure import compare_with_measured, read_measured
from netsim.studies.options import parse_bandpass, parse_map, parse_window

HERE = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("synthetic", HERE / "data" / "synthetic.py")
synthetic = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(synthetic)
NETLIST = str(synthetic.NETLIST)


@pytest.fixture(scope="module")
def measured(tmp_path_factory):
    path = tmp_path_factory.mktemp("meas") / "synthetic.csv"
    data = synthetic.make(path)
    return path, data


@pytest.fixture(scope="module")
def table2():
    """The Table II simulation of a(body), as compare runs it."""
    return netsim.simulate(netsim.load(NETLIST), probes=["a(body)"])


def _parser():
    """The compare subparser of cli.py, with the measured-data options (as the lead wires them)."""
    p = argparse.ArgumentParser()
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--tol", type=float, default=1e-6)
    p.add_argument("--plot", nargs="?", const="", default=None)
    p.add_argument("--json", action="store_true")
    p.add_argument("--out", default="results")
    add_measured_arguments(p)
    return p


def _run(capsys, *argv):
    code = compare_measured(_parser().parse_args([str(a) for a in argv]))
    return code, capsys.readouterr().out


def _direct(res, path, shift, detrend):
    """Error % computed here with numpy: the measured column interpolated on the simulation grid."""
    raw = np.genfromtxt(path, delimiter=",", comments="#", skip_header=2)
    tm, x = raw[:, 0], raw[:, 1]
    sel = (res.t >= tm[0] + shift) & (res.t <= tm[-1] + shift)
    m, s = np.interp(res.t[sel] - shift, tm, x), res["a(body)"][sel]
    if detrend:
        m, s = m - m.mean(), s - s.mean()
    rm, rs = np.sqrt(np.mean(m ** 2)), np.sqrt(np.mean(s ** 2))
    return 100 * abs(rm - rs) / rs, rm, rs, np.corrcoef(m, s)[0, 1], sel.sum()


@pytest.mark.parametrize("detrend", ["none", "constant"])
def test_error_pct_matches_direct_computation(measured, table2, capsys, detrend):
    path, _ = measured
    code, out = _run(capsys, NETLIST, path, "--map", "a(body)=acc_z", "--detrend", detrend, "--json")
    rep = json.loads(out)
    assert code == 0
    shift = rep["shift"]["value"]
    assert rep["shift"]["method"] == "cross-correlation"
    assert shift == pytest.approx(synthetic.SHIFT, abs=2e-3)      # Table II vs b1 = 45: phase differs a little
    (pair,) = rep["pairs"]
    err, rm, rs, corr, n = _direct(table2, path, shift, detrend == "constant")
    assert pair["points"] == n
    assert pair["rms_measured"] == pytest.approx(rm, rel=1e-9)
    assert pair["rms_simulated"] == pytest.approx(rs, rel=1e-9)
    assert pair["error_pct"] == pytest.approx(err, rel=1e-7)
    assert pair["correlation"] == pytest.approx(corr, rel=1e-9)
    assert rep["processing"]["detrend"] == detrend


def test_detrended_error_is_the_models_difference(measured, table2, capsys):
    """With the offset removed, noise and shift handling leave the error % of the two clean models."""
    path, _ = measured
    _, out = _run(capsys, NETLIST, path, "--map", "a(body)=acc_z", "--detrend", "constant", "--json")
    err = json.loads(out)["pairs"][0]["error_pct"]
    net45 = netsim.load(NETLIST, overrides={"b1": "45 N*s/m"})
    truth = netsim.simulate(net45, probes=["a(body)"])
    sel = table2.t >= synthetic.SHIFT
    a, b = truth["a(body)"][sel], table2["a(body)"][sel]
    a, b = a - a.mean(), b - b.mean()
    clean = 100 * abs(np.sqrt(np.mean(a ** 2)) - np.sqrt(np.mean(b ** 2))) / np.sqrt(np.mean(b ** 2))
    assert err == pytest.approx(clean, abs=0.2)
    assert 0.5 < err < 5


def test_same_model_matches_and_table_reads_like_the_paper(measured, capsys):
    path, _ = measured
    code, out = _run(capsys, NETLIST, path, "--map", "a(body)=acc_z,x(body)=disp_z", "--set", "b1=45 N*s/m",
                     "--detrend", "constant", "--comfort")
    assert code == 0
    assert "RMS measured" in out and "RMS simulated" in out and "error %" in out
    assert "detrend constant" in out and "time shift +0.3" in out
    assert "Sperling Wz" in out and "ISO 2631-1 a_w" in out
    lines = [ln for ln in out.splitlines() if ln.startswith(("a(body)", "x(body)"))]
    assert len(lines) == 2
    for ln in lines:
        assert float(ln.split()[-2]) < 0.5            # error % (noise only)
        assert float(ln.split()[-1]) > 0.999          # correlation


def test_units_from_headers_and_given(measured, tmp_path):
    path, data = measured
    m = read_measured(path)
    assert m.time_column == "time" and m.units["disp_z"] == "mm" and m.rate == pytest.approx(200.0)
    net = netsim.load(NETLIST, overrides={"b1": "45 N*s/m"})
    cmp = compare_with_measured(net, m, [("x(body)", "disp_z")], shift=0.3, detrend="constant")
    assert cmp.rows()[0]["rms_measured"] == pytest.approx(cmp.rows()[0]["rms_simulated"], rel=2e-3)
    # no header unit: --unit says it; a wrong dimension is an input error
    bare = tmp_path / "bare.csv"
    bare.write_text("t;acc\n" + "".join(f"{t:.3f};{v * 1000:.6f}\n".replace(".", ",")
                                         for t, v in zip(data["t"], data["acc_z"])))
    m2 = read_measured(bare, units={"acc": "mm/s^2"})
    assert m2.columns["acc"][5] == pytest.approx(data["acc_z"][5] * 1000, rel=1e-6)
    cmp2 = compare_with_measured(net, m2, [("a(body)", "acc")], shift=0.3)
    assert cmp2.rows()[0]["rms_measured"] == pytest.approx(1.31, rel=0.02)
    with pytest.raises(InputError, match="does not fit"):
        compare_with_measured(net, read_measured(bare, units={"acc": "N"}), [("a(body)", "acc")], shift=0.3)


def test_window_and_never_extrapolate(measured, table2):
    path, data = measured
    m = read_measured(path)
    short = read_measured(path)
    keep = short.t <= 2.0                                # a record of 2 s only
    short.t, short.columns = short.t[keep], {k: v[keep] for k, v in short.columns.items()}
    net = netsim.load(NETLIST)
    cmp = compare_with_measured(net, short, [("a(body)", "acc_z")], shift=0.3)
    t = cmp.aligned[0].t
    assert t[0] >= 0.3 - 1e-12 and t[-1] <= 2.3 + 1e-12         # only inside the overlap
    cmp = compare_with_measured(net, m, [("a(body)", "acc_z")], shift=0.3, window=parse_window("1:4"))
    t = cmp.aligned[0].t
    assert t[0] == pytest.approx(1.0) and t[-1] == pytest.approx(4.0) and t.size == 3001
    assert cmp.as_dict()["window"] == [pytest.approx(1.0), pytest.approx(4.0)]


def test_shift_estimate_periodic_excitation():
    """A periodic signal correlates one period apart: the longest overlap is taken, others reported."""
    dt = 1e-3
    t = np.arange(0, 6.0, dt)
    sim = np.sin(2 * np.pi * 1.25 * t) + 0.3 * np.sin(2 * np.pi * 3.75 * t + 1)
    tm = np.arange(0, 5.0, 1 / 200)
    meas = np.interp(tm + 0.537, t, sim)
    shift, r, others = estimate_shift(t, [sim], [(tm, meas)])
    assert shift == pytest.approx(0.537, abs=2e-5) and r > 0.9999
    assert any(abs(o - (0.537 + 0.8)) < 2e-3 for o in others)
    shift, _, _ = estimate_shift(t, [sim], [(tm - 3.0, meas)])      # a measurement clock starting at -3 s
    assert shift == pytest.approx(3.537, abs=2e-5) or shift == pytest.approx(3.537 - 0.8, abs=2e-5)


def test_bandpass_is_stated_and_applied_alike(measured, capsys):
    path, _ = measured
    _, out = _run(capsys, NETLIST, path, "--map", "a(body)=acc_z", "--set", "b1=45 N*s/m",
                  "--bandpass", "0.2:30", "--json")
    rep = json.loads(out)
    assert rep["processing"]["bandpass"] == [0.2, 30.0]
    assert rep["pairs"][0]["error_pct"] < 0.3              # the DC offset is gone, the signals still agree
    assert parse_bandpass("0:20") == (0.0, 20.0) and parse_bandpass("0.5:") == (0.5, None)
    with pytest.raises(InputError):
        parse_bandpass("30:2")


def test_plot_and_max_error(measured, tmp_path, capsys):
    path, _ = measured
    png = tmp_path / "overlay.png"
    code, out = _run(capsys, NETLIST, path, "--map", "a(body)=acc_z", "--plot", png, "--max-error", "0.1")
    assert code == 1 and "above --max-error" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_input_errors(measured, tmp_path):
    path, _ = measured
    net = netsim.load(NETLIST)
    m = read_measured(path)
    with pytest.raises(InputError, match="no column 'acc'"):
        compare_with_measured(net, m, parse_map(["a(body)=acc"]))
    with pytest.raises(InputError, match="PROBE=COLUMN"):
        parse_map(["a(body)"])
    with pytest.raises(InputError, match="names a probe"):
        compare_with_measured(net, m)                     # no --map and no column named like a probe
    bad = tmp_path / "bad.csv"
    bad.write_text("t,acc\n0,1\n0.1,x\n0.2,3\n")
    with pytest.raises(InputError) as exc:
        read_measured(bad)
    assert exc.value.pos.line == 3
    back = tmp_path / "back.csv"
    back.write_text("t,acc\n0,1\n0.2,2\n0.1,3\n")
    with pytest.raises(InputError, match="must increase"):
        read_measured(back)


def test_netsim_csv_pairs_by_name(tmp_path):
    """A CSV written by `netsim run` compares with its netlist without --map: every probe matches."""
    net = netsim.load(NETLIST, probes=["a(body)", "x(body)"])
    res = netsim.simulate(net)
    csv = res.to_csv(tmp_path / "run.csv")
    cmp = compare_with_measured(net, read_measured(csv))
    assert [r["probe"] for r in cmp.rows()] == ["a(body)", "x(body)"]
    assert abs(cmp.shift) < 1e-6
    for r in cmp.rows():
        assert r["error_pct"] < 1e-6 and math.isclose(r["correlation"], 1.0, abs_tol=1e-9)


def test_cli_compare_wired(measured, capsys):
    """Once cmd_compare hands a .csv B to compare_measured, the real command line works."""
    from netsim.cli.main import build_parser, main

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    if "--map" not in sub.choices["compare"]._option_string_actions:
        pytest.skip("cli.py's compare does not take --map yet (the lead wires compare_measured)")
    path, _ = measured
    assert main(["compare", NETLIST, str(path), "--map", "a(body)=acc_z", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["pairs"][0]["column"] == "acc_z"


def test_aligner_at_samples_fixed_set(measured, table2):
    path, _ = measured
    al = Aligner(read_measured(path), [("a(body)", "acc_z")], {"a(body)": "m/s^2"})
    al.set_shift(0.3)
    a1 = al.at_samples(table2, margin=0.02)[0]
    a2 = al.at_samples(table2, 0.3 + 0.004, margin=0.02)[0]
    assert a1.t.size == a2.t.size == a1.n_measured
    assert np.array_equal(a1.meas, a2.meas) and not np.array_equal(a1.sim, a2.sim)


@pytest.mark.parametrize("rms_m,rms_s,paper", [(1.084, 1.159, 6.47), (1.266, 1.159, 9.23),
                                               (0.11717, 0.15773, 25.71), (0.12749, 0.15773, 19.17)])
def test_error_pct_is_the_papers(rms_m, rms_s, paper):
    """The paper's Tables IV/V: error % = |RMS measured − RMS theoretical| / RMS theoretical."""
    from netsim.studies.align import Aligned

    t = np.arange(0, 6, 0.001)
    unit = np.sqrt(2) * np.sin(2 * np.pi * 1.2333 * t)
    unit /= np.sqrt(np.mean(unit ** 2))
    row = Aligned("a(body)", "acc", "m/s^2", t, rms_s * unit, rms_m * unit, t.size).stats()
    assert round(row["error_pct"], 2) == paper
