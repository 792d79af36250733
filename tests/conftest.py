"""Shared test data: the project's folders, its netlists, and the two ways tests run netsim.

Plain module constants (``from conftest import ROOT, OTHERS``: pytest puts tests/ on sys.path
for this file) and the same as fixtures (``root``, ``netlists``, ``examples``, ``data_dir``,
``others_dir``) for tests that prefer arguments. netsim is run either in-process
(`run`: `netsim.cli.main` with its output captured) or as the real command line
(`run_netsim`: ``python -m netsim`` in a subprocess, on the netsim under test). The reference
tests share `simulate`, the accuracy measure (`rel_err`, `check_probe`, `TOL`) and the damped
oscillator's closed form (`damped_free`).
"""
from __future__ import annotations

import contextlib
import importlib.util
import io
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]          # the repository (a checkout)
NETLISTS = ROOT / "netlists"                        # the netlists the project ships
EXAMPLES = NETLISTS / "examples"                    # the teaching examples
COMPONENTS = ROOT / "components"                    # the component library, as data
DATA = ROOT / "tests" / "data"                      # reference implementations and synthetic data
OTHERS = ROOT / "tests" / "others"                  # netlists written from the spec by another user
# the folder holding the netsim under test: this checkout for an editable install, site-packages
# for a wheel (found without importing netsim, so that no test pays for its imports here)
PKG_ROOT = Path(importlib.util.find_spec("netsim").origin).resolve().parents[1]

SHIPPED_NETLISTS = sorted(NETLISTS.glob("**/*.yaml"))
OTHER_NETLISTS = sorted(OTHERS.glob("*.yaml"))


def netsim_env(**extra: str) -> dict:
    """The environment for a netsim subprocess: this one, with the netsim under test first on
    PYTHONPATH, without NETSIM_DEBUG (which turns internal errors into tracebacks), plus `extra`."""
    env = dict(os.environ, **extra)
    env.pop("NETSIM_DEBUG", None)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(PKG_ROOT), os.environ.get("PYTHONPATH")) if p)
    return env


def run_netsim(args, cwd=None, timeout=120, env=None, **kw) -> subprocess.CompletedProcess:
    """`python -m netsim ARGS` in a subprocess (text output captured); a run longer than
    `timeout` seconds fails the test. `env` defaults to `netsim_env()`; `kw` goes to
    `subprocess.run` (e.g. preexec_fn for a memory limit)."""
    cmd = [sys.executable, "-m", "netsim", *map(str, args)]
    try:
        return subprocess.run(cmd, capture_output=True, text=True, cwd=cwd, timeout=timeout,
                              env=netsim_env() if env is None else env, **kw)
    except subprocess.TimeoutExpired:
        pytest.fail(f"netsim {' '.join(cmd[3:])} did not finish within {timeout} s")


def run_ngspice(tmp_path, name, text, out, timeout=120):
    """Run ngspice deck `text` (written to NAME.cir in `tmp_path`) in batch mode; return
    {column: values} of the `wrdata` table `out` ('time' and the vectors, as its header
    names them). The tests that compare with ngspice share it."""
    import shutil

    import numpy as np

    cir = tmp_path / f"{name}.cir"
    cir.write_text(text)
    proc = subprocess.run([shutil.which("ngspice"), "-b", str(cir)], capture_output=True,
                          text=True, timeout=timeout, cwd=tmp_path)
    # in batch mode with only a .control block ngspice notes "no simulations run" and exits 1
    log = proc.stdout + proc.stderr
    ok = proc.returncode in (0, 1) and out.exists() and "error" not in log.lower()
    assert ok, f"ngspice failed (exit {proc.returncode}):\n{log}"
    with open(out) as fh:
        header = fh.readline().split()
    data = np.loadtxt(out, skiprows=1, ndmin=2)
    assert header[0] == "time" and len(header) == data.shape[1], header
    return {h: data[:, j] for j, h in enumerate(header)}


@contextlib.contextmanager
def _inside(folder):
    """The working directory set to `folder` for the block (contextlib.chdir is Python 3.11+)."""
    before = os.getcwd()
    os.chdir(folder)
    try:
        yield
    finally:
        os.chdir(before)


def run(args, cwd=None) -> tuple:
    """`netsim.cli.main(ARGS)` in-process, in the folder `cwd` if given: (status, stdout, stderr)."""
    from netsim.cli import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.ExitStack() as stack:
        if cwd is not None:
            stack.enter_context(_inside(cwd))
        stack.enter_context(contextlib.redirect_stdout(out))
        stack.enter_context(contextlib.redirect_stderr(err))
        status = main([str(a) for a in args])
    return status, out.getvalue(), err.getvalue()


# The folders as fixtures: five one-line functions kept explicit (a fixture is found by its
# function's name; generating them would hide the names tests ask for).

@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def netlists() -> Path:
    return NETLISTS


@pytest.fixture(scope="session")
def examples() -> Path:
    return EXAMPLES


@pytest.fixture(scope="session")
def data_dir() -> Path:
    return DATA


@pytest.fixture(scope="session")
def others_dir() -> Path:
    return OTHERS


# ---------------------------------------------------------------- references in closed form
#
# The reference tests (tests/engine/test_closed_forms.py, test_sign_conventions.py,
# test_reduction_closed_forms.py, test_netlists_by_others.py) judge a probe by the spec's
# accuracy measure: its largest error over the run relative to the reference's peak.

TOL = 1e-7      # of the reference's peak: the netlists ask rtol 1e-9, the spec promises ~rtol × peak

def simulate(netlist, **kw):
    """Load a netlist (a Path, or YAML text) and run its transient analysis."""
    import netsim

    if isinstance(netlist, Path):
        return netsim.simulate(netsim.load(str(netlist), **kw))
    return netsim.simulate(netsim.loads(netlist, file="inline.yaml", **kw))


def rel_err(got, ref) -> float:
    """max |got − ref| / max |ref| (the spec's accuracy measure)."""
    import numpy as np

    got, ref = np.asarray(got, float), np.asarray(ref, float)
    assert got.shape == ref.shape
    peak = np.abs(ref).max()
    assert peak > 0
    return float(np.abs(got - ref).max() / peak)


def check_probe(res, probe, ref, tol=TOL) -> float:
    """Assert that probe `probe` of the result `res` is within `tol` of the reference's peak."""
    err = rel_err(res[probe], ref)
    assert err < tol, f"{probe}: error {err:.3g} of peak (tolerance {tol:g})"
    return err


def damped_free(t, m, k, b, x0, v0) -> tuple:
    """Closed form of m x'' + b x' + k x = 0 (underdamped) from x(0) = x0, x'(0) = v0:
    (x, v, a) at the times t."""
    import math

    import numpy as np

    wn = math.sqrt(k / m)
    z = b / (2 * math.sqrt(k * m))
    s = z * wn
    wd = wn * math.sqrt(1 - z * z)
    A, B = x0, (v0 + s * x0) / wd
    env = np.exp(-s * t)
    x = env * (A * np.cos(wd * t) + B * np.sin(wd * t))
    v = env * ((B * wd - s * A) * np.cos(wd * t) - (A * wd + s * B) * np.sin(wd * t))
    a = -(k * x + b * v) / m
    return x, v, a
