"""`netsim serve`'s HTTP server: the standard library's `ThreadingHTTPServer`, in process.

Why the standard library is honestly enough here: the server has one user at a time on
their own machine, answers a handful of JSON endpoints and a few static files, and spends
its time simulating, not serving; a thread per request (`ThreadingHTTPServer`) with one
heavy computation per core (`netsim.serve.jobs`) is all the concurrency Python's GIL gives
a CPU-bound simulation anyway. An ASGI stack (Starlette and uvicorn) would add two
dependencies and an event loop that the simulations would have to leave for threads all
the same; no streaming, websockets or middleware are needed.

Safety on a shared lab machine (the request checks, in this order): the Host header must be
this server's own (127.0.0.1, localhost or [::1] with its port, or the --host given),
against DNS rebinding; an Origin header, when sent, must be one of those; every `/api/`
request and the page itself carry the random token (`X-Netsim-Token` or ``?token=``),
compared in constant time; a body is at most `limits["body_bytes"]` (413, unread); each
request has a wall-time limit (503) and the netlist the contract's and the server's point
limits (diagnostics). Table files are confined to the netlist's folder, and that folder to
the server's roots (`netsim.serve.files`). Nothing in a netlist is executed: the reader
evaluates values with netsim's own expression parser. A failure the server did not foresee
is a 500 with its one-line description, never a traceback, and the server keeps serving.
The page's files ship inside the package (`static/`, read with importlib.resources, so they
work from a wheel) and are served without a token (nothing in them is private).
"""
from __future__ import annotations

import hmac
import json
import secrets
import socket
import sys
import threading
import traceback
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from urllib.parse import parse_qs, urlsplit

from . import compute
from .files import Files, Refused
from .jobs import Jobs, Superseded, TooLong

LOOPBACK = ("127.0.0.1", "localhost", "[::1]", "::1")
POSTS = {"/api/check": compute.check, "/api/run": compute.run, "/api/analog": compute.analog,
         "/api/tf": compute.tf, "/api/draw": compute.draw}
TYPES = {".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8",
         ".mjs": "text/javascript; charset=utf-8", ".css": "text/css; charset=utf-8",
         ".json": "application/json", ".map": "application/json", ".svg": "image/svg+xml",
         ".png": "image/png", ".woff2": "font/woff2", ".woff": "font/woff", ".ico": "image/x-icon",
         ".txt": "text/plain; charset=utf-8"}
CSP = ("default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self'"
       " data: blob:; font-src 'self' data:; connect-src 'self'; worker-src 'self' blob:;"
       " object-src 'none'; base-uri 'none'; frame-ancestors 'none'; form-action 'none'")


def is_loopback(host: str) -> bool:
    """True for the addresses of this machine only (127.x.y.z, ::1, localhost)."""
    return host in LOOPBACK or host.startswith("127.")


class Server(ThreadingHTTPServer):
    """The playground's server: bound, not yet serving (`serve_forever`, or `start` in a thread).

    Parameters
    ----------
    netlist : str, optional
        The netlist file to open (its folder is a root files may be read from and saved to).
    host, port : str, int
        Where to listen (port 0: a free one; `port` then says which).
    token : str, optional
        The access token (default: a new ``secrets.token_urlsafe(24)``).
    examples : str, optional
        The folder of example netlists (default ``netlists`` in the working directory).
    limits : dict, optional
        Overrides of `netsim.serve.compute.LIMITS` (body bytes, seconds, points).
    workers : int
        Heavy computations at once.
    max_connections : int
        Open connections at once (each has a thread); beyond, a connection is answered 503
        and closed at once, so a flood of idle sockets cannot pile up threads.
    """

    daemon_threads = True
    allow_reuse_address = True
    request_queue_size = 64

    def __init__(self, netlist=None, host: str = "127.0.0.1", port: int = 8765, token=None,
                 examples="netlists", limits=None, workers: int = 2, max_connections: int = 64):
        self._connections = threading.BoundedSemaphore(max_connections)
        self.limits = {**compute.LIMITS, **(limits or {})}
        self.token = token or secrets.token_urlsafe(24)
        self.files = Files(netlist, examples)
        self.jobs = Jobs(self.limits["seconds"], workers)
        self.host_arg = host
        if ":" in host and not host.startswith("["):
            self.address_family = socket.AF_INET6
        super().__init__((host.strip("[]"), port), Handler)
        self.port = self.server_address[1]
        self.allowed_hosts = self._hosts(host)
        self._thread = None
        self._schema = None

    def _hosts(self, host: str) -> set:
        """The Host header values this server answers (and the origins it accepts)."""
        names = {"127.0.0.1", "localhost", "[::1]"}
        h = host.strip("[]")
        names.add(f"[{h}]" if ":" in h else h)
        if h in ("0.0.0.0", "::", ""):       # every interface: the machine's names and addresses
            for name in (socket.gethostname(), socket.getfqdn()):
                names.add(name.lower())
                try:
                    for info in socket.getaddrinfo(name, None):
                        a = info[4][0]
                        names.add(f"[{a}]" if ":" in a else a)
                except OSError:
                    pass
        return {f"{n.lower()}:{self.port}" for n in names}

    def process_request(self, request, client_address):
        """A thread for the connection, if fewer than `max_connections` are open; else 503."""
        if not self._connections.acquire(blocking=False):
            body = b'{"error": "too many open connections: try again"}'
            try:
                request.sendall(b"HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json"
                                b"\r\nConnection: close\r\nContent-Length: "
                                + str(len(body)).encode() + b"\r\n\r\n" + body)
            except OSError:
                pass
            self.shutdown_request(request)
            return
        try:
            super().process_request(request, client_address)
        except BaseException:
            self._connections.release()
            raise

    def process_request_thread(self, request, client_address):
        try:
            super().process_request_thread(request, client_address)
        finally:
            self._connections.release()

    @property
    def url(self) -> str:
        """The page's address with its token (what `netsim serve` prints)."""
        h = self.host_arg
        shown = "127.0.0.1" if h in ("0.0.0.0", "::", "") else (f"[{h}]" if ":" in h and not h.startswith("[") else h)
        return f"http://{shown}:{self.port}/?token={self.token}"

    def schema_text(self) -> str:
        """netsim's JSON Schema of a netlist (made once)."""
        if self._schema is None:
            from ..model.schema import schema_text

            self._schema = schema_text()
        return self._schema

    def start(self) -> threading.Thread:
        """Serve in a daemon thread (for tests and the benchmark); `stop` ends it."""
        self._thread = threading.Thread(target=self.serve_forever, name="netsim-serve", daemon=True)
        self._thread.start()
        return self._thread

    def stop(self) -> None:
        """Stop serving and close the socket."""
        self.shutdown()
        self.server_close()

    def warm(self) -> None:
        """Import and exercise the simulation path once (the first edit is then fast too)."""
        text = ("netsim: 1\nname: warm\ndomain: translational\nelements:\n"
                "  M: {type: mass, nodes: [a], m: 1 kg}\n  K: {type: spring, nodes: [a, ground], k: 1 N/m}\n"
                "  F: {type: force_source, nodes: [a, ground], waveform: {shape: step, value: 1 N}}\n"
                "analyses:\n  transient: {stop: 0.1 s, step: 10 ms}\nprobes: [v(a)]\n")
        job = self.jobs.start(None, "warm", 0)
        for fn in (compute.check, compute.run, compute.tf):
            try:
                fn({"text": text, "path": None}, self.files, job, self.limits)
            except Exception:           # noqa: BLE001 - warming is best effort
                pass


class Handler(BaseHTTPRequestHandler):
    """One connection's requests (see the module docstring for the checks)."""

    server: Server
    server_version = "netsim-serve"
    sys_version = ""
    protocol_version = "HTTP/1.1"
    timeout = 30                 # a connection silent this long is closed (slow clients)

    # ------------------------------------------------------------ plumbing
    def log_message(self, fmt, *args):   # quiet: the request line would show the token
        pass

    def _send(self, status: int, body: bytes, ctype: str, extra=None) -> None:
        self.send_response(status)
        self.send_header("Content-Type", ctype)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("X-Content-Type-Options", "nosniff")
        self.send_header("Referrer-Policy", "no-referrer")
        self.send_header("Cache-Control", "no-store")
        for k, v in (extra or {}).items():
            self.send_header(k, v)
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def _json(self, status: int, obj) -> None:
        body = json.dumps(obj, ensure_ascii=False, allow_nan=False, separators=(",", ":"))
        self._send(status, body.encode("utf-8"), "application/json; charset=utf-8")

    def _error(self, status: int, message: str, **more) -> None:
        self._json(status, {"error": message, **more})

    def _query(self) -> dict:
        return {k: v[-1] for k, v in parse_qs(urlsplit(self.path).query).items()}

    # ------------------------------------------------------------ checks
    def _host_ok(self) -> bool:
        host = (self.headers.get("Host") or "").strip().lower()
        if host not in self.server.allowed_hosts:
            self._error(403, f"Host {host or '(none)'!r} is not this server's (it answers"
                             f" 127.0.0.1:{self.server.port}, localhost:{self.server.port}):"
                             " refused against DNS rebinding")
            return False
        origin = self.headers.get("Origin")
        if origin is not None:
            o = origin.strip().lower()
            if not (o.startswith("http://") and o[7:] in self.server.allowed_hosts):
                self._error(403, f"Origin {origin[:100]!r} is not this server's page: refused")
                return False
        return True

    def _token_ok(self) -> bool:
        given = self.headers.get("X-Netsim-Token") or self._query().get("token") or ""
        if not hmac.compare_digest(given.encode("utf-8", "replace"), self.server.token.encode()):
            self._error(403, "wrong or missing token: open the address netsim serve printed"
                             " (it ends ?token=...)")
            return False
        return True

    def _body(self):
        """The JSON object of a POST body, or None after answering the error."""
        if self.headers.get("Transfer-Encoding"):
            self._error(411, "send the body with a Content-Length (no chunked encoding)")
            self.close_connection = True
            return None
        try:
            n = int(self.headers.get("Content-Length", ""))
        except ValueError:
            self._error(411, "a POST needs a Content-Length")
            self.close_connection = True
            return None
        limit = self.server.limits["body_bytes"]
        if n < 0 or n > limit:
            self._error(413, f"the body is {n:,} bytes; the limit is {limit:,} bytes (1 MiB)")
            self.close_connection = True      # the body is left unread
            return None
        raw = self.rfile.read(n)
        try:
            obj = json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            self._error(400, f"the body is not JSON: {exc}")
            return None
        if not isinstance(obj, dict):
            self._error(400, "the body must be a JSON object")
            return None
        return obj

    # ------------------------------------------------------------ methods
    def do_GET(self):
        self._guarded(self._get)

    def do_HEAD(self):
        self._guarded(self._get)

    def do_POST(self):
        self._guarded(self._post)

    def do_PUT(self):
        self._guarded(lambda: self._error(405, "method not allowed"))

    do_DELETE = do_PATCH = do_PUT

    def _guarded(self, fn) -> None:
        """Run a method's handler; whatever it raises becomes an answer, never a traceback."""
        try:
            if not self._host_ok():
                return
            fn()
        except Refused as exc:
            self._error(exc.status, exc.message)
        except Superseded:
            self._error(409, "superseded", stale=True)
        except TooLong as exc:
            self._error(503, f"{exc} (the playground's limit per request)", limit_s=exc.seconds)
        except (BrokenPipeError, ConnectionResetError):
            self.close_connection = True
        except Exception as exc:      # noqa: BLE001 - the server keeps serving
            print(f"netsim serve: internal error on {self.command} {urlsplit(self.path).path}:",
                  file=sys.stderr)
            traceback.print_exc(file=sys.stderr)
            try:
                self._error(500, f"internal error: {type(exc).__name__}: {str(exc)[:300]}")
            except OSError:
                self.close_connection = True

    def _get(self) -> None:
        path = urlsplit(self.path).path
        if path.startswith("/static/"):
            return self._static(path[len("/static/"):])
        if path in ("/", "/index.html"):
            if not self._token_ok():
                return
            return self._static("index.html", page=True)
        if path == "/favicon.ico":
            return self._static("favicon.ico")
        if not path.startswith("/api/"):
            return self._error(404, f"no such page: {path[:200]}")
        if not self._token_ok():
            return
        srv = self.server
        if path == "/api/session":
            import netsim

            return self._json(200, {"version": netsim.__version__,
                                    "netlist": srv.files.session_netlist(),
                                    "examples": srv.files.examples_list(),
                                    "limits": dict(srv.limits),
                                    "analogies": list(compute.ANALOGIES)})
        if path == "/api/schema":
            return self._send(200, srv.schema_text().encode("utf-8"),
                              "application/schema+json; charset=utf-8")
        if path == "/api/example":
            return self._json(200, srv.files.example(self._query().get("path")))
        if path in POSTS or path == "/api/save":
            return self._error(405, f"{path} takes POST")
        return self._error(404, f"no such endpoint: {path[:200]}")

    def _post(self) -> None:
        path = urlsplit(self.path).path
        if not path.startswith("/api/"):
            return self._error(404, f"no such endpoint: {path[:200]}")
        if not self._token_ok():
            return
        body = self._body()
        if body is None:
            return
        srv = self.server
        if path == "/api/save":
            return self._json(200, {"ok": True, "path": srv.files.save(body.get("path"), body.get("text"))})
        fn = POSTS.get(path)
        if fn is None:
            return self._error(404, f"no such endpoint: {path[:200]}")
        job = srv.jobs.start(body.get("client"), path, body.get("seq"))
        try:
            job.check()
            if path == "/api/check":           # light: no slot
                out = fn(body, srv.files, job, srv.limits)
            else:
                with srv.jobs.slot(job):
                    out = fn(body, srv.files, job, srv.limits)
            if job.cancelled.is_set():          # a newer edit arrived meanwhile: stale
                raise Superseded()
        finally:
            srv.jobs.finish(job)
        self._json(200, out)

    def _static(self, name: str, page: bool = False) -> None:
        """A file of the package's static/ folder (one of its files, no way out of it)."""
        from importlib.resources import files

        parts = name.split("/")
        if not name or any(p in ("", ".", "..") or p.startswith(".") or "\\" in p or "\x00" in p
                           for p in parts):
            return self._error(404, "no such file")
        res = files("netsim.serve").joinpath("static")
        for p in parts:
            res = res.joinpath(p)
        if not res.is_file():
            if page:
                return self._error(404, "the page is not built (netsim/serve/static/index.html"
                                        " is missing); the API under /api/ works")
            return self._error(404, f"no such file: {name[:200]}")
        data = res.read_bytes()
        ext = "." + name.rsplit(".", 1)[-1].lower() if "." in name else ""
        extra = {"Content-Security-Policy": CSP} if ext == ".html" else {}
        self._send(200, data, TYPES.get(ext, "application/octet-stream"), extra)
