"""Hardening: extreme ac bands (item 12) and kill -9 during runs (the issue's acceptance check:
no partial file left visible or hidden after the next run)."""
from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import netsim

ROOT = Path(__file__).resolve().parents[2]
RC = """netsim: 1
name: acx
domain: electrical
elements:
  V: {type: voltage_source, nodes: [in, ground], waveform: 1}
  R: {type: resistor, nodes: [in, out], R: 1 kohm}
  C: {type: capacitor, nodes: [out, ground], C: 1 uF}
analyses:
  ac: {AC}
probes: [v(out)]
"""


@pytest.mark.parametrize("band", ["start: 1e-300 Hz, stop: 1e300 Hz, points: 2",
                                  "start: 1e-300 Hz, stop: 1e-300 Hz",
                                  "start: 1e300 Hz, stop: 1e300 Hz"])
def test_extreme_ac_bands_run(tmp_path, band):
    """start 1e-308 Hz overflowed stop/start (OverflowError, exit 3 'please report it')."""
    p = tmp_path / "acx.yaml"
    p.write_text(RC.replace("{AC}", "{" + band + "}"))
    r = subprocess.run([sys.executable, "-m", "netsim", "run", str(p), "--out", str(tmp_path), "--json"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert "internal error" not in r.stderr


def test_an_ac_band_below_the_float_range_is_an_input_error(tmp_path):
    p = tmp_path / "acx.yaml"
    p.write_text(RC.replace("{AC}", "{start: 1e-308 Hz, stop: 100 Hz}"))
    r = subprocess.run([sys.executable, "-m", "netsim", "run", str(p), "--out", str(tmp_path)],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and f"{p}:9:" in r.stderr and "internal error" not in r.stderr


LONG = """netsim: 1
name: long
domain: translational
elements:
  M: {type: mass, nodes: [x], m: 1 kg}
  K: {type: spring, nodes: [x, ground], k: 400 N/m}
  B: {type: damper, nodes: [x, ground], b: 0.1 N*s/m}
analyses:
  transient: {stop: 60 s, step: 0.1 ms, initial: {v(x): 1 m/s}}
probes: [v(x), x(x), a(x), f(K), f(B)]
"""


def test_kill_minus_nine_during_runs_leaves_no_partial_file(tmp_path):
    """kill -9 at seeded random moments of N runs (8; 20 with NETSIM_LONG_TESTS=1): after
    each kill, and after the next complete run, the results folder holds no temporary and
    either no CSV or a complete one (600,001 rows)."""
    net = tmp_path / "long.yaml"
    net.write_text(LONG)
    out = tmp_path / "results"
    rng = random.Random(20261216)
    runs = 20 if os.environ.get("NETSIM_LONG_TESTS") else 8
    cmd = [sys.executable, "-m", "netsim", "run", str(net), "--out", str(out)]

    def complete_or_absent():
        csv = out / "long.csv"
        if csv.exists():
            with open(csv) as fh:
                assert sum(1 for _ in fh) == 600_002     # header + 600,001 samples
    for _ in range(runs):
        p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.3, 3.0))
        p.send_signal(signal.SIGKILL)
        p.wait()
        visible = [f.name for f in out.iterdir()] if out.exists() else []
        assert all(n == "long.csv" or n.startswith(".netsim-") for n in visible), visible
        complete_or_absent()
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    left = sorted(f.name for f in out.iterdir())
    assert left == ["long.csv"], left                      # the dead writers' temporaries are gone
    complete_or_absent()


def test_a_bad_cell_of_a_table_is_reported_at_its_line_of_the_file(tmp_path):
    """A row error mentions its column; it was placed at the netlist's `file:` key."""
    from netsim.errors import InputError

    (tmp_path / "tab.csv").write_text("t [s],v [N]\n0,1\n1,x\n2,3\n")
    text = ("netsim: 1\nname: tb\ndomain: translational\nelements:\n"
            "  M: {type: mass, nodes: [x], m: 1 kg}\n  K: {type: spring, nodes: [x, ground], k: 1 N/m}\n"
            "  F: {type: force_source, nodes: [ground, x], waveform: {shape: table, file: tab.csv}}\n"
            "analyses:\n  transient: {stop: 2 s}\n")
    with pytest.raises(InputError) as info:
        netsim.loads(text, file=str(tmp_path / "tb.yaml"))
    assert str(info.value.pos).endswith("tab.csv:3:1")
