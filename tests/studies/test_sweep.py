"""`netsim sweep` (netsim.studies.sweep): b1 × k1 on the rail model, local pool, Dask, interrupt and resume.

The suite keeps the sweeps small (12–16 points of the 6 s rail model); the 200-point
speed-up measurement is a one-off, not part of the suite.
"""
from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import netsim
from netsim.cli.main import main
from netsim.errors import InputError
from netsim.studies.comfort import metric_value
from netsim.studies.sweep import Outcome, Sweep, build, parse_vary, plan_points, run
from netsim.studies.sweep_file import Results

ROOT = Path(__file__).resolve().parents[2]
NETLIST = str(ROOT / "netlists" / "rail2dof_mech.yaml")
VARY = ["b1=-5,30,60,90", "k1=300:500:3"]          # b1 = -5 fails: a failed point is recorded
METRICS = ["rms a(body)", "peak a(body)", "sperling a(body)", "iso2631 a(body)"]


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    """The 12-point sweep on the local process pool, through the command line."""
    out = tmp_path_factory.mktemp("local")
    argv = ["sweep", NETLIST, "--metric", METRICS[0], "--metric", METRICS[1], "--metric", METRICS[2],
            "--metric", METRICS[3], "--jobs", "2", "--out", str(out), "--json", "--quiet"]
    for v in VARY:
        argv += ["--vary", v]
    import io
    from contextlib import redirect_stdout

    buf = io.StringIO()
    with redirect_stdout(buf):
        code = main(argv)
    return code, json.loads(buf.getvalue()), out


def test_values_in_the_parameters_unit():
    net = netsim.load(NETLIST)
    v = parse_vary(net, "b1=20:100:17")
    assert v.unit == "N*s/m" and len(v.values) == 17 and v.values[0] == 20 and v.values[-1] == 100
    assert v.values[1] == pytest.approx(25.0)
    assert parse_vary(net, "k1=0.3 kN/m,400,500 N/m").values == pytest.approx([300, 400, 500])
    assert parse_vary(net, "b1=20 N*s/m:0.1 kN*s/m:3").values == pytest.approx([20, 60, 100])
    # a bare number is SI, as for --set (first-hour issue, item 6): speed (74 rpm) is in rad/s
    v = parse_vary(net, "speed=60 rpm,74 rpm,8")
    assert v.unit == "rad/s" and v.values == pytest.approx([2 * np.pi, 74 * 2 * np.pi / 60, 8.0],
                                                           rel=1e-15)
    with pytest.raises(InputError, match="does not fit"):
        parse_vary(net, "k1=300 N*s/m,400")
    with pytest.raises(InputError, match="no parameter 'b3'"):
        parse_vary(net, "b3=1,2")
    with pytest.raises(InputError, match="COUNT"):
        parse_vary(net, "b1=20:100")


def test_sampling_plans():
    net = netsim.load(NETLIST)
    vs = [parse_vary(net, "b1=20:100", need_count=False), parse_vary(net, "k1=300,400,500")]
    pts = plan_points(vs, 10, "lhs", seed=1)
    assert len(pts) == 10 and pts == plan_points(vs, 10, "lhs", seed=1)
    b = sorted(p[0] for p in pts)
    assert all(20 + 8 * i <= x < 20 + 8 * (i + 1) for i, x in enumerate(b))   # one per stratum
    assert {p[1] for p in pts} == {300, 400, 500}
    rnd = plan_points(vs, 50, "random", seed=2)
    assert all(20 <= p[0] <= 100 and p[1] in (300, 400, 500) for p in rnd)
    assert len(plan_points([parse_vary(net, "b1=1:2:3"), parse_vary(net, "k1=1,2")])) == 6


def test_metric_functions():
    t = np.arange(0, 2, 0.001)
    y = 3 * np.sin(2 * np.pi * 2 * t) + 1
    assert metric_value("rms", t, y) == pytest.approx(np.sqrt(9 / 2 + 1), rel=1e-6)
    assert metric_value("peak", t, y) == pytest.approx(4, rel=1e-5)
    assert metric_value("min", t, y) == pytest.approx(-2, rel=1e-5)
    assert metric_value("mean", t, y) == pytest.approx(1, rel=1e-6)
    assert metric_value("p2p", t, y) == pytest.approx(6, rel=1e-5)


def test_local_pool_sweep(local):
    code, rep, out = local
    assert code == 0 and rep["points"] == 12 and rep["ran"] == 12 and rep["failed"] == 3
    assert rep["backend"] == "local" and rep["workers"] == 2
    rows = _rows(rep["csv"])
    assert [int(r["point"]) for r in rows] == list(range(12))            # rewritten in point order
    assert set(rows[0]) >= {"b1 [N*s/m]", "k1 [N/m]", "rms a(body) [m/s^2]", "sperling a(body)",
                            "iso2631 a(body) [m/s^2]", "status", "error", "finished"}
    bad = [r for r in rows if r["status"] == "error"]
    assert len(bad) == 3 and all(float(r["b1 [N*s/m]"]) == -5 for r in bad)
    assert all("must be positive" in r["error"] and r["rms a(body) [m/s^2]"] == "" for r in bad)
    # a point's numbers are those of a plain simulation with --set semantics
    r = rows[7]                                   # b1 = 60, k1 = 400
    assert (float(r["b1 [N*s/m]"]), float(r["k1 [N/m]"])) == (60.0, 400.0)
    net = netsim.load(NETLIST, overrides={"b1": "60.0 N*s/m", "k1": "400.0 N/m"}, probes=["a(body)"])
    a = netsim.simulate(net)["a(body)"]
    assert float(r["rms a(body) [m/s^2]"]) == float(np.sqrt(np.mean(a * a)))
    best = rep["best"]["rms a(body) [m/s^2]"]
    assert best["at"] == {"b1": 90.0, "k1": 300.0}
    try:
        import pyarrow.parquet as pq
    except ImportError:
        assert rep["parquet"] is None
    else:
        table = pq.read_table(rep["parquet"])
        assert table.num_rows == 12 and "rms a(body) [m/s^2]" in table.column_names


def test_dask_local_cluster_gives_identical_numbers(local, tmp_path):
    distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed"
                                      " (pip install \"dask[distributed]\")")
    _, rep, _ = local
    plan = build(NETLIST, VARY, METRICS)
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=40)
    try:
        res = run(plan, str(tmp_path), scheduler=cluster.scheduler_address, progress=False)
    finally:
        cluster.close()
    assert res.backend == "dask" and res.ran == 12 and res.failed == 3
    ours, theirs = _rows(res.csv), _rows(rep["csv"])
    keep = [c for c in plan.header if c not in ("seconds", "finished", "worker")]
    assert [[r[c] for c in keep] for r in ours] == [[r[c] for c in keep] for r in theirs]
    assert {r["worker"] for r in ours} != {r["worker"] for r in theirs}       # really elsewhere


def test_plots(local, tmp_path):
    from netsim.cli.study import plot_sweep

    _, rep, _ = local
    plan = build(NETLIST, VARY, METRICS[:1])
    rows = {int(r["point"]): r for r in _rows(rep["csv"])}
    png = plot_sweep(plan, Outcome(rep["csv"], None, rows, 12, 0, 3, 1.0, "local", 2), tmp_path / "heat.png")
    assert Path(png).read_bytes()[:4] == b"\x89PNG"
    one = build(NETLIST, ["b1=30,60,90"], METRICS[:1])
    fake = {i: {"b1 [N*s/m]": str(x), "rms a(body) [m/s^2]": str(1 + i)} for i, (x,) in enumerate(one.points)}
    png = plot_sweep(one, Outcome("", None, fake, 3, 0, 0, 1.0, "serial", 1), tmp_path / "line.png")
    assert Path(png).read_bytes()[:4] == b"\x89PNG"


def test_torn_last_row_is_dropped(tmp_path):
    header = ["point", "b1", "status", "error", "seconds", "finished", "worker"]
    p = tmp_path / "r.csv"
    p.write_text(",".join(header) + "\n0,1.0,ok,,0.1,5.0,h:1\n1,2.0,ok,,0.1,6.0,h:1\n2,3.0,o")
    done = Results(str(p), header).finished()
    assert sorted(done) == [0, 1] and p.read_text().endswith("h:1\n")
    with pytest.raises(InputError, match="another sweep"):
        Results(str(p), header[:-1] + ["x"]).finished()


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_interrupt_then_resume_loses_and_recomputes_nothing(tmp_path, sig):
    out = tmp_path / "sw"
    argv = [sys.executable, "-m", "netsim", "sweep", NETLIST, "--vary", "b1=30:90:16", "--vary",
            "k1=300,450" if sig == signal.SIGINT else "k1=300,400,500", "--metric", "rms a(body)",
            "--jobs", "2", "--out", str(out)]
    total = 32 if sig == signal.SIGINT else 48
    csv_path = out / "rail2dof_mech_sweep.csv"
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        time.sleep(0.02)
        if csv_path.exists() and len(csv_path.read_text().splitlines()) >= 4:   # header + 3 points
            break
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 128 + sig, err
    assert "--resume" in err
    before = {int(r["point"]): r["finished"] for r in _rows(csv_path)}
    assert 3 <= len(before) < total
    res = subprocess.run(argv + ["--resume", "--json", "--quiet"], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    rep = json.loads(res.stdout)
    assert rep["skipped"] == len(before) and rep["ran"] == total - len(before)
    after = _rows(csv_path)
    assert sorted(int(r["point"]) for r in after) == list(range(total))      # nothing lost, no duplicate
    for r in after:                                                          # nothing recomputed
        if int(r["point"]) in before:
            assert r["finished"] == before[int(r["point"])]
        else:
            assert float(r["finished"]) > max(map(float, before.values()))
    plan = json.loads((out / "rail2dof_mech_sweep.json").read_text())
    assert len(plan["points"]) == total


def test_sweep_input_errors(tmp_path, capsys):
    assert main(["sweep", NETLIST, "--vary", "b1=1,2", "--metric", "rms a(nowhere)", "--out", str(tmp_path)]) == 2
    assert main(["sweep", NETLIST, "--vary", "b1=1,2", "--metric", "sperling x(body)", "--out", str(tmp_path)]) == 2
    assert "acceleration" in capsys.readouterr().err
    assert main(["sweep", NETLIST, "--vary", "b1=1,2", "--metric", "median a(body)", "--out", str(tmp_path)]) == 2
    assert isinstance(build(NETLIST, ["b1=30,60"]), Sweep)
    assert not os.listdir(tmp_path)                      # nothing written before the plan is valid
