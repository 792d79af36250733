"""The nonlinear benchmark families (benchmarks/nonlinear.py) at small N: the netsim netlist,
the ngspice deck and the reference are the same circuit.

Each family is solved on a short run by scipy's Radau at rtol 1e-11 on the hand-derived ODE
(the benchmark's reference, itself checked against DOP853 at rtol 1e-12), by netsim at rtol
1e-7, by the benchmark's ngspice deck with its tolerances tightened (RELTOL 1e-6, a bounded
step) and by that deck as benchmarked (ngspice's defaults). Errors are max |y - y_ref| over
the probes / the largest probe peak; ngspice's is its trapezoid rule's, so its bound follows
its step bound (the measured values are given at each assertion).
"""
from __future__ import annotations

import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import netsim

BENCH = Path(__file__).resolve().parents[2] / "benchmarks"
NGSPICE = shutil.which("ngspice")
needs_ngspice = pytest.mark.skipif(NGSPICE is None, reason="ngspice not installed")


@pytest.fixture(scope="module")
def nl():
    sys.path.insert(0, str(BENCH))
    try:
        import nonlinear
    finally:
        sys.path.remove(str(BENCH))
    return nonlinear


def _short(nl, family, n, stop):
    c = nl.circuit(family, n)
    return type(c)(family, n, stop, c.step, c.probes)


def _err(values, ref):
    return float(np.abs(values - ref).max() / np.abs(ref).max())


def _ngspice(nl, c, tmp_path, **tight):
    """Run the family's deck in the folder `tmp_path`; (times, probe values)."""
    tmp_path.mkdir(exist_ok=True)
    stem = tmp_path / c.name
    cir = tmp_path / f"{c.name}.cir"
    cir.write_text(nl.spice_deck(c, str(stem), **tight))
    out = subprocess.run([NGSPICE, "-b", str(cir)], capture_output=True, text=True, timeout=300,
                         cwd=tmp_path)
    data = Path(f"{stem}_tran.txt")
    assert data.exists(), out.stdout[-2000:] + out.stderr[-2000:]
    with open(data) as fh:
        fh.readline()
        z = np.loadtxt(fh, ndmin=2)
    return z[:, 0], z[:, 1:1 + len(c.probes)].T


def _three_ways(nl, c, tmp_path, tmax):
    """Errors of the reference (vs DOP853), of netsim (rtol 1e-7), of the deck with tightened
    tolerances and of the deck as benchmarked (ngspice's defaults), all against one reference
    run evaluated on netsim's grid and at both ngspice runs' time points."""
    errs = {}
    runs = []
    if NGSPICE:
        runs = [_ngspice(nl, c, tmp_path / "tight", reltol=1e-6, tmax=tmax),
                _ngspice(nl, c, tmp_path / "default")]
    extra = np.concatenate([t for t, _ in runs]) if runs else None
    ref = nl.solve(c, extra_times=extra)
    if runs:
        ref, own = ref
        cut = runs[0][0].size
        errs["ngspice"] = _err(runs[0][1], own[:, :cut])
        errs["ngspice_default"] = _err(runs[1][1], own[:, cut:])
    other = nl.solve(c, nl.RTOL / 10, nl.ATOL / 10, method="DOP853")
    res = netsim.simulate(netsim.loads(nl.netsim_netlist(c, 1e-7), file=f"{c.name}.yaml"))
    errs.update(reference=_err(ref, other), netsim=_err(res.values, ref))
    return errs


def test_netlists_hold_laws_and_the_runner_dispatches(nl):
    """The chain's springs are law elements (k3 ≠ 0: not linear), the ladder's diodes LAW_D
    elements; run.py takes the nonlinear families from nonlinear.py, the linear ones from
    circuits.py as before."""
    from netsim.model import kinds

    net = netsim.loads(nl.netsim_netlist(nl.circuit("cubic", 3), 1e-4), file="c.yaml")
    springs = [e for name, e in net.elements.items() if name.startswith("K")]
    assert len(springs) == 3 and all(e.law is not None and e.value is None for e in springs)
    net = netsim.loads(nl.netsim_netlist(nl.circuit("diodes", 3), 1e-4), file="d.yaml")
    diodes = [e for name, e in net.elements.items() if name.startswith("D")]
    assert len(diodes) == 3 and all(e.kind is kinds.LAWS["D"] for e in diodes)

    sys.path.insert(0, str(BENCH))
    try:
        import circuits
        import run
    finally:
        sys.path.remove(str(BENCH))
    assert run.family_module("cubic") is nl and run.family_module("diodes") is nl
    assert run.family_module("chain").netsim_netlist is circuits.netsim_netlist


@needs_ngspice
def test_the_decks_diode_has_netsims_vt(nl, tmp_path):
    """The deck's `.options temp = tnom` gives ngspice's diode vt = 25.85 mV: at 1 mA forward
    (IS 1e-14, N 1.5) v = n·vt·ln((i − GMIN·v)/is + 1) to 1e-8 (measured 8e-10)."""
    d = nl.DIODES
    opts = next(ln for ln in nl.spice_deck(nl.circuit("diodes", 1), "x").splitlines()
                if ln.startswith(".options"))
    cir = tmp_path / "vt.cir"
    cir.write_text("* vt\nI1 0 a DC 1e-3\nD1 a 0 dmod\n"
                   f".model dmod D(IS={d['i_s']!r} N={d['n']!r} RS=0 CJO=0 TT=0)\n{opts}\n"
                   ".control\nset numdgt=15\nop\nprint v(a)\n.endc\n.end\n")
    out = subprocess.run([NGSPICE, "-b", str(cir)], capture_output=True, text=True, timeout=60).stdout
    v = float(next(ln for ln in out.splitlines() if ln.strip().startswith("v(a)")).split("=")[1])
    vt = v / (d["n"] * math.log((1e-3 - 1e-12 * v) / d["i_s"] + 1))
    assert abs(vt / d["vt"] - 1) < 1e-8


def test_cubic_chain_three_ways(nl, tmp_path):
    """4 masses, 30 ms. Reference vs DOP853 below 1e-9 (measured 2.4e-11); netsim rtol 1e-7
    below 1e-7 (1.7e-8); ngspice RELTOL 1e-6, step <= 1 us, below 1e-5 (2.2e-6: the
    trapezoid rule's error, 2.1e-4 with the step <= 10 us); the benchmarked deck (ngspice's
    defaults) below 3e-2 (2.1e-2; 9e-3 to 1.3e-2 over the full 1 s at N = 10)."""
    errs = _three_ways(nl, _short(nl, "cubic", 4, 0.03), tmp_path, tmax=1e-6)
    assert errs["reference"] < 1e-9
    assert errs["netsim"] < 1e-7
    if NGSPICE:
        assert errs["ngspice"] < 1e-5
        assert errs["ngspice_default"] < 3e-2


def test_diode_ladder_three_ways(nl, tmp_path):
    """3 sections, 0.6 ms (every diode turns on and off). Reference vs DOP853 below 1e-9
    (measured 1.1e-11); netsim rtol 1e-7 below 1e-7 (5.7e-9); ngspice RELTOL 1e-6, step
    <= 100 ns, below 1e-5 (4.0e-6, at the third diode's turn-on); the benchmarked deck below
    3e-4 (8.8e-5; 1.6e-4 over the full 10 ms at N = 10)."""
    errs = _three_ways(nl, _short(nl, "diodes", 3, 0.6e-3), tmp_path, tmax=1e-7)
    assert errs["reference"] < 1e-9
    assert errs["netsim"] < 1e-7
    if NGSPICE:
        assert errs["ngspice"] < 1e-5
        assert errs["ngspice_default"] < 3e-4
