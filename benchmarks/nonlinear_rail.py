"""The rail model with stops and a hardening spring (netlists/examples/rail2dof_nonlinear.yaml,
6 s) against issue 15's target of one second for the whole `netsim run` (issue 15).

    python benchmarks/nonlinear_rail.py                    # this checkout, 7 rounds
    python benchmarks/nonlinear_rail.py --tree /tmp/old    # and another checkout (a git
                                                           # worktree), interleaved
    python benchmarks/nonlinear_rail.py --runs 11

Each round runs, for each tree in turn (the order alternating from round to round):

- the whole process: `netsim run NETLIST --out DIR` as `python -c "...main()"` with the tree
  first on sys.path, timed from launch to exit (wall clock), bytecode caching on
  (PYTHONDONTWRITEBYTECODE unset: an installed netsim has its .pyc files), with its CPU
  time (user + system) beside;
- in process: a fresh process that loads the netlist and times `netsim.simulate` with
  time.process_time(), twice: the first call (the engine's own lazy imports counted, as in a
  run) and a second one (the march alone), with the law steppers' counters (accepted steps,
  Newton iterations, rejected steps, Jacobians) of the second.

OPENBLAS_NUM_THREADS=1 throughout (the command line sets it too: BLAS threads on matrices of
ten unknowns only cost). The machine may be shared: quote medians, and compare trees in the
same session (`--tree`).
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NETLIST = "netlists/examples/rail2dof_nonlinear.yaml"

_CHILD = r"""
import json, sys, time
sys.path.insert(0, TREE)
import netsim
from netsim.engine.integrators import newton

made = []
_init = newton.LawStepper.__init__
def _count(self, *a, **k):
    _init(self, *a, **k)
    made.append(self)
newton.LawStepper.__init__ = _count
net = netsim.load(TREE + "/" + NETLIST)
t0 = time.process_time()
netsim.simulate(net)
cold = time.process_time() - t0
made.clear()
t0 = time.process_time()
res = netsim.simulate(net)
warm = time.process_time() - t0
tot = lambda a: sum(getattr(m, a) for m in made)
print(json.dumps({"cold": cold, "warm": warm, "events": len(res.events), "steps": tot("steps"),
                  "iters": tot("newton_iters"), "rejected": tot("rejected"),
                  "jacobians": tot("jac_evals")}))
"""


def _env() -> dict:
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def whole(tree: Path, out: str) -> tuple:
    """(wall seconds from launch to exit, its CPU seconds: user + system) of `netsim run
    NETLIST --out out` from `tree`. On a shared machine the CPU time is the steadier figure:
    the wall clock also counts the time other processes hold the cores."""
    code = (f"import sys; sys.path.insert(0, {str(tree)!r}); "
            "from netsim.cli.main import main; sys.exit(main(sys.argv[1:]))")
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code, "run", str(tree / NETLIST), "--out", out],
                   env=_env(), check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def in_process(tree: Path) -> dict:
    """The child's figures: cold and warm simulate times (s) and the counters."""
    code = f"TREE = {str(tree)!r}; NETLIST = {NETLIST!r}\n" + _CHILD
    done = subprocess.run([sys.executable, "-c", code], env=_env(), check=True,
                          capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=7, help="rounds (default 7)")
    ap.add_argument("--tree", type=Path, help="another checkout to compare, interleaved")
    args = ap.parse_args(argv)
    trees = [ROOT] + ([args.tree.resolve()] if args.tree else [])
    rows: dict = {str(t): [] for t in trees}
    with tempfile.TemporaryDirectory() as out:
        for t in trees:                                   # warm-up: the .pyc files, the caches
            whole(t, out)
        for i in range(args.runs):
            for t in (trees if i % 2 == 0 else trees[::-1]):
                fig = in_process(t)
                fig["whole"], fig["whole_cpu"] = whole(t, out)
                rows[str(t)].append(fig)
    for t in trees:
        figs = rows[str(t)]
        med = {k: statistics.median(f[k] for f in figs)
               for k in ("whole", "whole_cpu", "cold", "warm")}
        last = figs[-1]
        print(f"{t}:")
        print(f"  whole process  median {med['whole']:.3f} s wall, {med['whole_cpu']:.3f} s CPU"
              f"  (of {len(figs)}; min {min(f['whole'] for f in figs):.3f} s wall)")
        print(f"  simulate       median {med['cold']:.3f} s first call, {med['warm']:.3f} s "
              f"second (process time)")
        print(f"  steps {last['steps']}, Newton iterations {last['iters']}, rejected "
              f"{last['rejected']}, Jacobians {last['jacobians']}, events {last['events']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
