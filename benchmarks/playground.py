"""Edit-to-plots latency of `netsim serve` (issue 16: < 150 ms for the rail model, warm).

    python benchmarks/playground.py              # 100 edits, each phase
    python benchmarks/playground.py --edits 300

A warm server runs in this process (the real `netsim.serve.app.Server` in a thread, on a
free loopback port, warmed by `Server.warm` and 5 untimed edits); each edit types a new
value of b1 into the rail model's text (netlists/rail2dof_mech.yaml, unchanged otherwise:
6 s, 6001 points, nine probes, rtol 1e-9) and sends it as the page does. Timed per edit,
on the client's clock, from the request to its JSON decoded:

- ``plots``: POST /api/run with ``"svg": false`` (what the page needs for new plots and
  the RMS table: load, simulate, the JSON of 6001 × 9 samples);
- ``plots(f64)``: the same with ``"binary": true`` (the samples as base64 float64 bytes:
  formatting 54 000 floats as JSON text is the largest cost after the simulation);
- ``check``: POST /api/check (the editor's markers and sliders);
- ``check+plots``: the two in sequence (what the page sends after a pause in typing);
- ``drawing``: POST /api/draw of the same edit (a new label, so never the cache);
- ``run+svg``: POST /api/run with the drawing in the answer.

Prints the median, 95th percentile and maximum of each (ms) and the server's own
``elapsed_ms`` median for the run. The machine is shared (2 cores): quote medians.

Measured 2026-12-24 03:49 on the shared 2-core machine (load average 4.6-5.4, other
sessions running), 100 edits each, ms:

    plots        median 231.0  p95 307.6  max  353.8
    plots(f64)   median 125.3  p95 200.1  max  227.8
    check        median   9.9  p95  21.3  max   27.3
    check+plots  median 240.4  p95 326.8  max  380.6
    drawing      median 161.3  p95 343.8  max  392.5
    run+svg      median 334.9  p95 646.0  max 1087.2
    server's own elapsed_ms of the run (load + simulate): median 121.6

So with ``binary`` the median edit is within the 150 ms target even on the loaded machine,
its 95th percentile not; what is left is the simulation itself (the exponential integrator
at rtol 1e-9 over 6001 points: ~85 ms on an idle core).
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
import urllib.request
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # as `netsim` itself sets
os.environ.setdefault("OMP_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
RAIL = ROOT / "netlists" / "rail2dof_mech.yaml"
TOKEN = "benchmark-token"


def edit(text: str, k: int) -> str:
    """The rail text with b1 typed anew (a distinct value per edit)."""
    old = "  b1: 57.53 N*s/m"
    assert old in text
    return text.replace(old, f"  b1: {40 + 0.25 * k:g} N*s/m")


def post(base: str, path: str, body: dict) -> tuple:
    """(seconds, decoded answer) of one POST."""
    req = urllib.request.Request(base + path, data=json.dumps(body).encode(), method="POST",
                                 headers={"X-Netsim-Token": TOKEN, "Content-Type": "application/json"})
    t0 = time.perf_counter()
    with urllib.request.urlopen(req, timeout=60) as resp:
        out = json.loads(resp.read())
    return time.perf_counter() - t0, out


def stats(xs) -> str:
    ms = sorted(1e3 * x for x in xs)
    p95 = ms[min(len(ms) - 1, int(round(0.95 * (len(ms) - 1))))]
    return f"median {statistics.median(ms):6.1f}  p95 {p95:6.1f}  max {ms[-1]:6.1f}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--edits", type=int, default=100)
    args = ap.parse_args(argv)
    from netsim.serve.app import Server

    srv = Server(str(RAIL), port=0, token=TOKEN, examples=str(ROOT / "netlists"))
    srv.start()
    srv.warm()
    base = f"http://127.0.0.1:{srv.port}"
    text = RAIL.read_text()
    path = os.path.relpath(RAIL)
    try:
        for k in range(5):                                   # warm: untimed
            post(base, "/api/run", {"text": edit(text, 1000 + k), "path": path, "svg": True})
        times = {name: [] for name in ("plots", "plots(f64)", "check", "check+plots", "drawing", "run+svg")}
        server_ms = []
        seq = 0
        for k in range(args.edits):
            body = {"text": edit(text, k), "path": path, "client": "bench"}
            seq += 1
            dt, out = post(base, "/api/run", {**body, "seq": seq, "svg": False})
            assert out["ok"] and out["transient"]["points"] == 6001, out.get("diagnostics")
            times["plots"].append(dt)
            server_ms.append(out["elapsed_ms"])
            seq += 1
            db, out = post(base, "/api/run", {**body, "seq": seq, "svg": False, "binary": True})
            assert out["ok"] and "f64" in out["transient"]["t"]
            times["plots(f64)"].append(db)
            seq += 1
            dc, out = post(base, "/api/check", {**body, "seq": seq})
            assert out["ok"]
            times["check"].append(dc)
            times["check+plots"].append(dc + dt)
        for k in range(args.edits):                          # the drawing, a new label each
            body = {"text": edit(text, 2000 + k), "path": path}
            dt, out = post(base, "/api/draw", body)
            assert out["ok"] and out["svg"].startswith("<svg")
            times["drawing"].append(dt)
        for k in range(args.edits):
            body = {"text": edit(text, 4000 + k), "path": path}
            dt, out = post(base, "/api/run", body)
            assert out["ok"] and out["svg"]
            times["run+svg"].append(dt)
    finally:
        srv.stop()
    print(f"netsim serve, rail model (6001 points x 9 probes), {args.edits} edits of b1 each,"
          f" warm server in process, {os.cpu_count()} cores (load average"
          f" {os.getloadavg()[0]:.1f})")
    for name, xs in times.items():
        print(f"  {name:<12} {stats(xs)} ms")
    print(f"  server's own elapsed_ms of the run: median {statistics.median(server_ms):.1f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
