"""Whole-process start-up of the command line: `netsim run` and `netsim check` of the rail model
and `netsim --help`, each the median and 95th percentile of N fresh processes (issue 16).

    python benchmarks/startup.py                    # this checkout, 21 runs of each
    python benchmarks/startup.py --tree /tmp/old    # another checkout (a git worktree), to
                                                    # compare before/after in the same session
    python benchmarks/startup.py --importtime       # and the costliest imports of a run

Each command runs as `python -c "...main()"` with the tree first on sys.path, bytecode
caching on (PYTHONDONTWRITEBYTECODE unset: an installed netsim has its .pyc files) and one
warm-up run first. The machine is shared (2 cores): quote medians, and compare trees in the
same session, alternating (`--tree` runs are interleaved with this tree's).
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RAIL = ROOT / "netlists" / "rail2dof_mech.yaml"


def commands(out: str) -> dict:
    """The three command lines measured (argv after `netsim`)."""
    return {"run": ["run", str(RAIL), "--out", out],
            "check": ["check", str(RAIL)],
            "--help": ["--help"]}


def launcher(tree: Path) -> list:
    """`python -c` running netsim's console entry point from `tree`."""
    code = (f"import sys; sys.path.insert(0, {str(tree)!r}); "
            "from netsim.cli.main import main; sys.exit(main(sys.argv[1:]))")
    return [sys.executable, "-c", code]


def once(argv: list) -> float:
    """Wall time of one process, seconds."""
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    t0 = time.perf_counter()
    subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
                   check=False)
    return time.perf_counter() - t0


def percentile(values: list, q: float) -> float:
    """The q-th percentile (0-100) by linear interpolation of the sorted values."""
    v = sorted(values)
    k = (len(v) - 1) * q / 100.0
    lo = int(k)
    hi = min(lo + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


def measure(trees: list, n: int) -> dict:
    """{(tree, command): [seconds...]}, the trees' runs interleaved."""
    out = tempfile.mkdtemp(prefix="netsim-startup-")
    times: dict = {}
    for tree in trees:                       # warm-up: writes the .pyc files
        for name, args in commands(out).items():
            once(launcher(tree) + args)
    for _ in range(n):
        for name, args in commands(out).items():
            for tree in trees:
                times.setdefault((tree, name), []).append(once(launcher(tree) + args))
    return times


def importtime(tree: Path, top: int = 12) -> str:
    """The costliest top-level imports of one `netsim run` (python -X importtime)."""
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    with tempfile.TemporaryDirectory() as out:
        argv = [sys.executable, "-X", "importtime"] + launcher(tree)[1:] + commands(out)["run"]
        err = subprocess.run(argv, capture_output=True, text=True, env=env).stderr
    rows = []
    for line in err.splitlines():
        if not line.startswith("import time:") or "cumulative" in line:
            continue
        _, cum, name = line.split("|")
        if not name.startswith("  "):        # top level: a package the run imported itself
            rows.append((int(cum), name.strip()))
    rows.sort(reverse=True)
    return "\n".join(f"{c / 1000:8.1f} ms  {name}" for c, name in rows[:top])


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("-n", type=int, default=21, help="processes per command (default 21)")
    p.add_argument("--tree", type=Path, default=None,
                   help="another checkout to measure beside this one (e.g. a git worktree)")
    p.add_argument("--importtime", action="store_true", help="print a run's costliest imports")
    args = p.parse_args(argv)
    trees = [ROOT] + ([args.tree.resolve()] if args.tree else [])
    times = measure(trees, args.n)
    print(f"whole-process wall time, {args.n} runs each (median / 95th percentile, ms)")
    print(f"{'command':10} " + "  ".join(f"{str(t)[-28:]:>28}" for t in trees))
    for name in commands("x"):
        cells = []
        for tree in trees:
            v = times[(tree, name)]
            cells.append(f"{statistics.median(v) * 1e3:13.0f} / {percentile(v, 95) * 1e3:5.0f}")
        print(f"{name:10} " + "  ".join(f"{c:>28}" for c in cells))
    if args.importtime:
        print("\nthe costliest imports of one run (cumulative):")
        print(importtime(ROOT))
    return 0


if __name__ == "__main__":
    sys.exit(main())
