"""A bounded load test on loopback: 20 concurrent clients × 50 edits each against the real
`netsim serve` (a subprocess, so that its memory is its own).

Each client is a tab typing: per edit it changes b1 in the rail model's text (shortened to a
0.3 s run of two probes at rtol 1e-6, so the test stays modest on two cores) and sends
/api/run, with its own client id and increasing seq; every fifth edit /api/check before it,
every tenth /api/draw after it.
Passes when: every answer is 200 and ok (no error, nothing superseded: a client waits for its
answer before its next edit), no request took longer than the server's wall-time limit (its
own `elapsed_ms` and the client's clock), every RMS of v(body) equals the one this process
computes for the same b1 with `netsim.simulate` (1e-12 relative: concurrency mixes nothing
up), and the server's resident memory (VmRSS in /proc/PID/status) after the second half grew
by at most 10 % or 40 MB, whichever is more, over its level after the first half (the first
half warms the caches and Python's allocator arenas). The loop is bounded: 1000 edits, and a
client gives up after 120 s.
"""
from __future__ import annotations

import json
import re
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request

import numpy as np
import pytest

from conftest import RAIL, ROOT, netsim_env

CLIENTS, EDITS = 20, 50
B1 = [f"{40 + 2.5 * k:g} N*s/m" for k in range(10)]     # the values a client types in turn
OLD = "transient: {stop: 6 s, step: 1 ms, rtol: 1e-9}"
TEXT = (RAIL.read_text().replace(OLD, "transient: {stop: 0.3 s, step: 1 ms, rtol: 1e-6}")
        .replace("probes: [v(body), a(body), x(body), v(bogie), x(bogie), x(rail), v(rail), f(K2), f(Y)]",
                 "probes: [v(body), x(body)]"))


assert TEXT.count("rtol: 1e-6") == 1 and "probes: [v(body), x(body)]" in TEXT


def _edit(b1: str) -> str:
    """The rail text with b1 typed as `b1` (an edit of the text, not a `set`)."""
    out, n = re.subn(r"(?m)^  b1: [^#\n]*", f"  b1: {b1}   ", TEXT)
    assert n == 1
    return out


def _cpu_s(pid: int) -> float:
    """The CPU seconds (user + system) process `pid` has used."""
    import os

    with open(f"/proc/{pid}/stat") as fh:
        fields = fh.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _rss_kb(pid: int) -> int:
    with open(f"/proc/{pid}/status") as fh:
        return int(re.search(r"VmRSS:\s+(\d+) kB", fh.read()).group(1))


@pytest.fixture(scope="module")
def served():
    """`netsim serve --port 0 --no-browser` in a subprocess: (process, base URL, token)."""
    proc = subprocess.Popen([sys.executable, "-m", "netsim", "serve", str(RAIL), "--port", "0",
                             "--no-browser"], cwd=ROOT, env=netsim_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        line = proc.stdout.readline()
        m = re.match(r"netsim serve: (http://127\.0\.0\.1:\d+)/\?token=(\S+)$", line.strip())
        assert m, f"unexpected first line {line!r}"
        yield proc, m.group(1), m.group(2)
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()


def _post(base, token, path, body, timeout=60):
    req = urllib.request.Request(base + path, data=json.dumps(body).encode(), method="POST",
                                 headers={"X-Netsim-Token": token, "Content-Type": "application/json"})
    t0 = time.monotonic()
    try:
        with urllib.request.urlopen(req, timeout=timeout) as resp:
            return resp.status, json.loads(resp.read()), time.monotonic() - t0
    except urllib.error.HTTPError as exc:
        return exc.code, json.loads(exc.read() or b"null"), time.monotonic() - t0


def _reference() -> dict:
    """RMS of v(body) for each b1, in this process (the library, no server)."""
    import netsim

    out = {}
    for b1 in B1:
        res = netsim.simulate(netsim.loads(_edit(b1), file=str(RAIL)))
        out[b1] = float(np.sqrt(np.mean(res["v(body)"] ** 2)))
    return out


def _client(k, base, token, edits, start, record, deadline):
    for e in range(start, start + edits):
        if time.monotonic() > deadline:
            record.append(("gave up", k, e))
            return
        b1 = B1[(k + e) % len(B1)]
        body = {"text": _edit(b1), "path": str(RAIL), "client": f"c{k}", "seq": e}
        paths = (("/api/check",) if e % 5 == 0 else ()) + ("/api/run",) + (("/api/draw",) if e % 10 == 0 else ())
        for path in paths:
            status, obj, took = _post(base, token, path, {**body, "svg": False})
            record.append((path, k, e, b1, status, obj, took))


def _round(base, token, start, edits, deadline):
    record = []
    threads = [threading.Thread(target=_client, args=(k, base, token, edits, start, record, deadline))
               for k in range(CLIENTS)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return record


def test_twenty_clients_fifty_edits_each(served):
    proc, base, token = served
    ref = _reference()
    limit = 10.0                                           # the server's default wall time
    deadline = time.monotonic() + 120
    t0, cpu0 = time.monotonic(), _cpu_s(proc.pid)
    first = _round(base, token, 0, EDITS // 2, deadline)
    rss_mid = _rss_kb(proc.pid)
    second = _round(base, token, EDITS // 2, EDITS - EDITS // 2, deadline)
    rss_end = _rss_kb(proc.pid)
    wall, cpu = time.monotonic() - t0, _cpu_s(proc.pid) - cpu0
    record = first + second
    assert not [r for r in record if r[0] == "gave up"], "a client ran out of time"
    runs = [r for r in record if r[0] == "/api/run"]
    assert len(runs) == CLIENTS * EDITS
    assert len(record) == CLIENTS * EDITS + CLIENTS * EDITS // 5 + CLIENTS * EDITS // 10
    bad = [(r[0], r[4], r[5]) for r in record if r[4] != 200 or not r[5].get("ok")]
    assert not bad, bad[:3]
    slowest = max(r[6] for r in record)
    assert slowest < limit and max(r[5]["elapsed_ms"] for r in runs) < 1e3 * limit
    for _, k, e, b1, _, obj, _ in runs:
        v = [p for p in obj["transient"]["probes"] if p["name"] == "v(body)"][0]
        assert abs(v["rms"] - ref[b1]) <= 1e-12 * ref[b1], (k, e, b1)
    growth = rss_end - rss_mid
    lat = np.array([r[6] for r in runs]) * 1e3
    print(f"\nload: {len(record)} requests in {wall:.1f} s (server CPU {cpu:.1f} s); run latency median {np.median(lat):.0f} ms,"
          f" p95 {np.percentile(lat, 95):.0f} ms, max {lat.max():.0f} ms; server RSS"
          f" {rss_mid / 1024:.1f} MB after the first half, {rss_end / 1024:.1f} MB at the end"
          f" ({growth / 1024:+.1f} MB)")
    assert growth <= max(0.10 * rss_mid, 40 * 1024), (rss_mid, rss_end)
    assert proc.poll() is None                     # still serving
    status, obj, _ = _post(base, token, "/api/check", {"text": TEXT, "path": str(RAIL)})
    assert status == 200 and obj["ok"]
