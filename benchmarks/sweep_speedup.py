"""Speed-up of `netsim sweep` on the local process pool: the 200-point b1 x k1 sweep of the
rail model (issue 7), run serially (--jobs 1) and on --jobs N workers, --repeat times each,
alternating, as whole processes. Prints the medians, the ratio, and checks that both runs
give the same numbers.

    python benchmarks/sweep_speedup.py [--jobs N] [--repeat 3]

Two times are reported: the sweep's own `seconds` (from `--json`: planning, the pool's
start-up and the points) and the whole process (Python start-up and imports included).
The machine must be otherwise idle for the ratio to mean anything: check `uptime`.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SWEEP = ["sweep", str(ROOT / "netlists" / "rail2dof_mech.yaml"), "--vary", "b1=20:100:20",
         "--vary", "k1=300:700:10", "--metric", "rms a(body)", "--metric", "max v(body)", "--json"]


def run(jobs: int, out: Path) -> tuple[float, float, dict]:
    """One sweep as a process: (whole-process s, the sweep's own s, its JSON summary)."""
    shutil.rmtree(out, ignore_errors=True)
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "netsim", *SWEEP, "--jobs", str(jobs), "--out", str(out)],
                       capture_output=True, text=True, cwd=ROOT)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(f"sweep --jobs {jobs} failed ({p.returncode}):\n{p.stderr[-2000:]}")
    summary = json.loads(p.stdout)
    return wall, float(summary["seconds"]), summary


def metrics(csv_path: str) -> list:
    """The metric columns of a sweep's CSV, row by row (timing columns left out)."""
    with open(csv_path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    keep = [k for k in rows[0] if k.startswith(("rms", "max", "b1", "k1"))]
    return [[r[k] for k in keep] for r in rows]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--jobs", type=int, default=len(os.sched_getaffinity(0)))
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    tmp = Path(tempfile.mkdtemp(prefix="netsim_speedup_"))
    res = {1: [], args.jobs: []}
    load = []
    try:
        for r in range(args.repeat):
            for jobs in (1, args.jobs):
                wall, own, summary = run(jobs, tmp / f"j{jobs}")
                res[jobs].append((wall, own, summary))
                load.append(os.getloadavg()[0])
                print(f"  run {r + 1}, --jobs {jobs}: {own:.2f} s sweep, {wall:.2f} s process "
                      f"({summary['backend']}, {summary['workers']} workers, {summary['ran']} points)",
                      file=sys.stderr)
        same = metrics(res[1][-1][2]["csv"]) == metrics(res[args.jobs][-1][2]["csv"])
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    med = {j: (statistics.median(w for w, _, _ in v), statistics.median(o for _, o, _ in v)) for j, v in res.items()}
    print(f"| | --jobs 1 | --jobs {args.jobs} | speed-up |")
    print("|---|---|---|---|")
    print(f"| sweep seconds (median of {args.repeat}) | {med[1][1]:.2f} | {med[args.jobs][1]:.2f} | "
          f"{med[1][1] / med[args.jobs][1]:.2f}× |")
    print(f"| whole process | {med[1][0]:.2f} | {med[args.jobs][0]:.2f} | {med[1][0] / med[args.jobs][0]:.2f}× |")
    print(f"\nsame numbers: {'yes' if same else 'NO'}; load average during the runs "
          f"{min(load):.2f}-{max(load):.2f} on {os.cpu_count()} cores")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
