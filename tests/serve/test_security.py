"""The hostile request set: each refused with a clear status and message, the server serving after.

The requests: a wrong or missing token, a foreign Host (DNS rebinding) or Origin, a body over
the limit (announced, and sent), a body that is not JSON or not announced, a YAML alias bomb, a
10⁹-point run (the contract's limit) and a 10⁷-point one (the server's), a table file outside
the netlist's folder (by `..` and by a symbolic link), a request path outside the served
folders, a path out of static/, Python in a value or a YAML tag, an overlong run (the wall-time
limit), a stale run (superseded), an unexpected failure (500, no traceback). After each the
server must still answer /api/session: `alive`.
"""
from __future__ import annotations

import http.client
import json
import os
import socket
import threading
import time

import pytest

from conftest import RAIL, ROOT

DUFFING = (ROOT / "netlists" / "examples" / "duffing.yaml").read_text()


def alive(s) -> None:
    """The server still answers."""
    r = s.get("/api/session")
    assert r.status == 200 and r.json["netlist"] is not None


def raw_http(s, data: bytes) -> tuple:
    """Send raw bytes on a socket; (status, JSON body) of the answer."""
    with socket.create_connection(("127.0.0.1", s.port), timeout=30) as sock:
        sock.sendall(data)
        chunks = []
        while True:
            try:
                c = sock.recv(65536)
            except ConnectionResetError:
                break
            if not c:
                break
            chunks.append(c)
            buf = b"".join(chunks)
            head, sep, rest = buf.partition(b"\r\n\r\n")
            if sep:
                n = [int(ln.split(b":")[1]) for ln in head.split(b"\r\n")
                     if ln.lower().startswith(b"content-length:")]
                if n and len(rest) >= n[0]:
                    break
    head, _, rest = b"".join(chunks).partition(b"\r\n\r\n")
    return int(head.split()[1]), json.loads(rest.decode())


def test_token_wrong_missing_and_in_the_query(server):
    for token in (False, "wrong", server.token + "x", server.token[:-1]):
        r = server.get("/api/session", token=token)
        assert r.status == 403 and "token" in r.json["error"]
        r = server.post("/api/run", {"text": RAIL.read_text(), "path": None}, token=token)
        assert r.status == 403
    assert server.get(f"/api/session?token={server.token}", token=False).status == 200
    r = server.get("/", token=False)
    assert r.status == 403 and "token" in r.json["error"]
    alive(server)


def test_foreign_host_and_origin(server):
    for host in ("evil.example:%d" % server.port, "127.0.0.1:1", "localhost", "evil.example"):
        r = server.get("/api/session", headers={"Host": host})
        assert r.status == 403 and "DNS rebinding" in r.json["error"], host
    r = server.get("/static/app.js", headers={"Host": "evil.example"}, token=False)
    assert r.status == 403
    for origin in ("http://evil.example", f"http://evil.example:{server.port}", "null",
                   f"https://127.0.0.1:{server.port}"):
        r = server.post("/api/check", {"text": "netsim: 1\n", "path": None}, headers={"Origin": origin})
        assert r.status == 403 and "Origin" in r.json["error"], origin
    for host in (f"127.0.0.1:{server.port}", f"localhost:{server.port}", f"[::1]:{server.port}"):
        r = server.get("/api/session", headers={"Host": host, "Origin": f"http://{host}"})
        assert r.status == 200, host
    alive(server)


def test_body_over_the_limit(server):
    limit = server.srv.limits["body_bytes"]
    status, obj = raw_http(server, (f"POST /api/run HTTP/1.1\r\nHost: 127.0.0.1:{server.port}\r\n"
                                    f"X-Netsim-Token: {server.token}\r\nContent-Length: {10 * limit}"
                                    "\r\n\r\n").encode())
    assert status == 413 and "limit" in obj["error"]
    big = json.dumps({"text": "#" * (limit + 10), "path": None}).encode()
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=30)
    try:
        conn.request("POST", "/api/check", body=big, headers={"X-Netsim-Token": server.token,
                                                              "Content-Type": "application/json"})
        resp = conn.getresponse()
        assert resp.status == 413 and "1 MiB" in json.loads(resp.read())["error"]
    except (BrokenPipeError, ConnectionResetError):
        pass    # the server may close before the client has sent it all: refused either way
    finally:
        conn.close()
    alive(server)


def test_bodies_that_are_not_json_or_not_announced(server):
    r = server.request("POST", "/api/check", raw=b"{not json")
    assert r.status == 400 and "not JSON" in r.json["error"]
    r = server.request("POST", "/api/check", raw=b"[1, 2]")
    assert r.status == 400 and "object" in r.json["error"]
    status, obj = raw_http(server, (f"POST /api/check HTTP/1.1\r\nHost: 127.0.0.1:{server.port}\r\n"
                                    f"X-Netsim-Token: {server.token}\r\nTransfer-Encoding: chunked"
                                    "\r\n\r\n0\r\n\r\n").encode())
    assert status == 411 and "Content-Length" in obj["error"]
    alive(server)


def test_alias_bomb_is_refused_at_once(server):
    lines = ["netsim: 1", "a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 10)]
    lines.append("elements: {M: {type: mass, nodes: [a], m: 1 kg}}")
    t0 = time.monotonic()
    r = server.post("/api/run", {"text": "\n".join(lines) + "\n", "path": None})
    assert time.monotonic() - t0 < 5
    assert r.status == 200 and r.json["ok"] is False
    (d,) = r.json["diagnostics"]
    assert "alias bomb" in d["message"] and (d["line"], d["col"]) == (2, 5)
    alive(server)


def _rail(stop: str, step: str) -> str:
    text = RAIL.read_text()
    old = "transient: {stop: 6 s, step: 1 ms, rtol: 1e-9}"
    assert old in text
    return text.replace(old, f"transient: {{stop: {stop}, step: {step}, rtol: 1e-9}}")


def test_a_billion_points_is_the_contract_s_limit(server):
    text = _rail("1000 s", "1 us")
    t0 = time.monotonic()
    r = server.post("/api/run", {"text": text, "path": None})
    assert time.monotonic() - t0 < 5
    assert r.status == 200 and r.json["ok"] is False
    (d,) = r.json["diagnostics"]
    line = [i for i, ln in enumerate(text.splitlines(), 1) if "transient:" in ln][0]
    assert d["line"] == line and d["col"] == text.splitlines()[line - 1].index("1 us") + 1
    assert "output points" in d["message"] and ("too many" in d["message"] or "memory" in d["message"])
    alive(server)


def test_ten_million_points_is_the_server_s_limit(server):
    text = _rail("10000 s", "1 ms")
    r = server.post("/api/run", {"text": text, "path": None})
    assert r.status == 200 and r.json["ok"] is False
    (d,) = r.json["diagnostics"]
    assert "more than the playground runs (100,000)" in d["message"]
    assert d["hint"].startswith("use a step of at least")
    alive(server)


def _table_netlist(name: str) -> str:
    return ("netsim: 1\nname: tab\ndomain: translational\nelements:\n"
            "  M: {type: mass, nodes: [a], m: 1 kg}\n"
            "  K: {type: spring, nodes: [a, ground], k: 100 N/m}\n"
            f"  F: {{type: force_source, nodes: [a, ground], waveform: {{shape: table, file: {name}}}}}\n"
            "analyses:\n  transient: {stop: 1 s, step: 10 ms}\nprobes: [v(a)]\n")


def test_table_files_only_under_the_netlist_s_folder(make_server, tmp_path):
    (tmp_path / "in").mkdir()
    src = tmp_path / "in" / "net.yaml"
    src.write_text(_table_netlist("force.csv"))
    (tmp_path / "in" / "force.csv").write_text("t [s],f [N]\n0,0\n1,1\n")
    secret = tmp_path / "secret.csv"
    secret.write_text("t [s],f [N]\n0,0\n1,1\n")
    os.symlink(secret, tmp_path / "in" / "link.csv")
    s = make_server(src, examples=tmp_path / "none")
    ok = s.post("/api/run", {"text": src.read_text(), "path": str(src), "svg": False})
    assert ok.json["ok"] is True, ok.json
    for name in ("../secret.csv", str(secret), "link.csv"):
        text = _table_netlist(name)
        r = s.post("/api/run", {"text": text, "path": str(src)})
        assert r.status == 200 and r.json["ok"] is False, name
        (d,) = r.json["diagnostics"]
        assert "outside the folder" in d["message"] and d["line"] == 7, (name, d)
    switch = ("netsim: 1\nname: sw\ndomain: electrical\nelements:\n"
              "  V: {type: voltage_source, nodes: [a, ground], waveform: 1 V}\n"
              "  S: {type: switch, nodes: [a, b], r_on: 1 ohm, closed: {shape: table, file: ../secret.csv}}\n"
              "  R: {type: resistor, nodes: [b, ground], R: 1 ohm}\n"
              "analyses:\n  transient: {stop: 1 s, step: 10 ms}\nprobes: [v(b)]\n")
    r = s.post("/api/run", {"text": switch, "path": str(src)})     # a switch's `closed` table too
    assert r.json["ok"] is False and "outside the folder" in r.json["diagnostics"][0]["message"]
    assert r.json["diagnostics"][0]["line"] == 6
    # the request's path is the folder's key: one outside the served folders is refused
    r = s.post("/api/run", {"text": _table_netlist("secret.csv"), "path": str(tmp_path / "x.yaml")})
    assert r.status == 403 and "outside the folders" in r.json["error"]
    r = s.post("/api/check", {"text": "netsim: 1\n", "path": "/etc/x.yaml"})
    assert r.status == 403
    for folder in (str(tmp_path / "in"), str(tmp_path / "in") + "/", str(tmp_path / "in" / ".")):
        r = s.post("/api/run", {"text": _table_netlist("../secret.csv"), "path": folder})
        assert r.status == 403, folder      # a folder as the path would confine to its parent
    alive(s)


def test_nothing_out_of_static(server):
    for path in ("/static/../app.py", "/static/%2e%2e/app.py", "/static/.hidden", "/static/",
                 "/static/a/../../app.py", "/static/..%2fapp.py"):
        r = server.get(path, token=False)
        assert r.status == 404 and r.body.find(b"import") < 0, path
    alive(server)


def test_nothing_in_a_netlist_is_executed(server, tmp_path):
    mark = tmp_path / "pwned"
    for value in (f"\"__import__('os').system('touch {mark}')\"",
                  f"!!python/object/apply:os.system ['touch {mark}']"):
        text = f"netsim: 1\nelements:\n  M: {{type: mass, nodes: [a], m: {value}}}\n"
        r = server.post("/api/check", {"text": text, "path": None})
        assert r.status == 200 and r.json["ok"] is False
        assert r.json["diagnostics"][0]["line"] == 3
    assert not mark.exists()
    alive(server)


def test_an_overlong_run_is_stopped_at_the_wall_time(make_server):
    s = make_server(limits={"seconds": 0.5})
    text = DUFFING.replace("stop: 3 s", "stop: 60 s")
    t0 = time.monotonic()
    r = s.post("/api/run", {"text": text, "path": None, "svg": False})
    took = time.monotonic() - t0
    assert r.status == 503 and "took longer than 0.5 s" in r.json["error"]
    assert took < 4       # the integrator reports after its first second; 60 s would take ~50 s
    alive(s)


def test_a_stale_run_is_superseded(server):
    slow = DUFFING.replace("stop: 3 s", "stop: 60 s")
    out = {}

    def first():
        out["first"] = server.post("/api/run", {"text": slow, "path": None, "client": "tab1",
                                                "seq": 1, "svg": False})

    th = threading.Thread(target=first)
    t0 = time.monotonic()
    th.start()
    time.sleep(0.3)
    second = server.post("/api/run", {"text": RAIL.read_text(), "path": None, "client": "tab1",
                                      "seq": 2, "svg": False})
    th.join(60)
    assert out["first"].status == 409 and out["first"].json == {"error": "superseded", "stale": True}
    assert time.monotonic() - t0 < 10
    assert second.status == 200 and second.json["ok"] is True
    late = server.post("/api/run", {"text": RAIL.read_text(), "path": None, "client": "tab1",
                                    "seq": 1, "svg": False})
    assert late.status == 409 and late.json["stale"] is True
    other = server.post("/api/check", {"text": RAIL.read_text(), "path": None, "client": "tab1",
                                       "seq": 1})
    assert other.status == 200          # another endpoint of the same tab is not superseded
    alive(server)


def test_an_unexpected_failure_is_a_500_without_traceback(server, monkeypatch):
    from netsim.serve import app

    def broken(*_a):
        raise RuntimeError("a bug of the server")

    monkeypatch.setitem(app.POSTS, "/api/tf", broken)
    r = server.post("/api/tf", {"text": RAIL.read_text(), "path": None})
    assert r.status == 500
    assert r.json == {"error": "internal error: RuntimeError: a bug of the server"}
    assert b"Traceback" not in r.body
    monkeypatch.undo()
    assert server.post("/api/tf", {"text": RAIL.read_text(), "path": None}).json["ok"] is True
    alive(server)


@pytest.mark.parametrize("method", ["PUT", "DELETE"])
def test_other_methods(server, method):
    r = server.request(method, "/api/run", {"text": ""})
    assert r.status == 405
    alive(server)


def test_serve_warns_when_it_listens_beyond_this_machine(monkeypatch, capsys):
    """`netsim serve --host 0.0.0.0` says it is reachable from other machines (the server is a
    stand-in here: nothing is bound to the network by the test)."""
    from netsim.cli.main import main
    from netsim.serve import app

    made = []

    class Fake:
        def __init__(self, netlist, host, port, examples):
            made.append(host)
            self.url = f"http://{host}:{port}/?token=t"

        def warm(self):
            pass

        def serve_forever(self):
            raise KeyboardInterrupt

        def server_close(self):
            pass

    monkeypatch.setattr(app, "Server", Fake)
    assert main(["serve", str(RAIL), "--host", "0.0.0.0", "--port", "0", "--no-browser"]) == 0
    err = capsys.readouterr().err
    assert made == ["0.0.0.0"] and "warning: listening on 0.0.0.0" in err
    assert main(["serve", "--host", "127.0.0.1", "--port", "0", "--no-browser"]) == 0
    assert "warning" not in capsys.readouterr().err
    assert main(["serve", "/nonexistent/x.yaml", "--no-browser"]) == 2
    assert app.is_loopback("127.0.0.1") and app.is_loopback("::1") and not app.is_loopback("0.0.0.0")


def test_the_page_needs_the_token_and_carries_its_policy(server):
    r = server.get(f"/?token={server.token}", token=False)
    assert r.status in (200, 404)            # 404: the page's bundle is not built (the API works)
    if r.status == 200:
        assert r.headers["Content-Type"].startswith("text/html")
        assert "script-src 'self'" in r.headers["Content-Security-Policy"]
        assert "frame-ancestors 'none'" in r.headers["Content-Security-Policy"]
    else:
        assert "not built" in r.json["error"]
    assert r.headers["Referrer-Policy"] == "no-referrer"     # the token is in the page's URL
    assert server.get("/?token=nope", token=False).status == 403
    alive(server)


def test_a_flood_of_idle_connections_is_turned_away(make_server):
    s = make_server(max_connections=4)
    idle = [socket.create_connection(("127.0.0.1", s.port), timeout=10) for _ in range(4)]
    try:
        time.sleep(0.2)
        r = s.get("/api/session")
        assert r.status == 503 and "too many open connections" in r.json["error"]
    finally:
        for sock in idle:
            sock.close()
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and s.get("/api/session").status != 200:
        time.sleep(0.05)
    alive(s)
