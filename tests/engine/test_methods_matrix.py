"""Hardening 15: every documented method runs every example netlist (or refuses it clearly).

`method: lsoda` failed on every netlist (scipy's LSODA takes its Jacobian only as a function);
`radau5` failed on a two-state tank (scipy's tridiagonal wrapper rejects n = 2). Reference:
the exponential integrator of `auto`, each probe within 1e-4 of its peak at rtol 1e-6
(the methods' own promises are of the order of rtol; trapezoid, second order, 1e-3).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import netsim
from netsim.model.analyses import METHODS
from netsim.errors import InputError

ROOT = Path(__file__).resolve().parents[2]
NETLISTS = sorted(p for p in list((ROOT / "netlists").glob("*.yaml"))
                  + list((ROOT / "netlists" / "examples").glob("*.yaml")))
_REF = {}


def _run(path, method):
    net = netsim.load(str(path))
    tr = net.analyses.get("transient")
    if tr is None:
        pytest.skip("no transient analysis")
    tr.stop = min(tr.stop, tr.start + 1000 * tr.step)   # a thousand samples are enough
    tr.method = method
    if method == "trapezoid":   # second order: slow at tight tolerances
        tr.rtol = max(tr.rtol, 1e-5)
    return netsim.simulate(net)


@pytest.mark.parametrize("method", [m for m in METHODS if m != "auto"])
@pytest.mark.parametrize("path", NETLISTS, ids=lambda p: p.stem)
def test_every_method_runs_every_example(path, method):
    if path not in _REF:
        _REF[path] = _run(path, "auto")
    ref = _REF[path]
    try:
        res = _run(path, method)
    except InputError as exc:   # a refusal with its reason is allowed, never a crash
        if "cannot integrate switched elements" in str(exc) or \
                "cannot integrate a network with laws" in str(exc):
            return                  # extension B: only auto (and radau5, for laws) integrate them
        assert method in ("radau5", "trapezoid"), exc
        if "index-1" in str(exc):   # only where the exact reduction finds index > 1 too
            from netsim.engine.signals import prepare

            net = netsim.load(str(path))
            assert prepare(net, None, net.analyses["transient"].initial).red.H.shape[0], exc
        else:
            assert "impulse" in str(exc), exc
        return
    tol = 1e-3 if method == "trapezoid" else 1e-4
    for p in ref.probes:
        peak = np.abs(ref[p]).max()
        assert np.abs(res[p] - ref[p]).max() <= tol * peak + 1e-300, (p, method)
