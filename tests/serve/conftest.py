"""The playground server for tests: the real `netsim.serve.app.Server` in a thread.

Fixtures
--------
server
    A server on a free port (port 0) with the known token `TOKEN`, serving
    netlists/rail2dof_mech.yaml (another netlist: ``@pytest.mark.parametrize("server",
    ["netlists/examples/sdof_free.yaml"], indirect=True)``, a path relative to the repository
    or absolute). It yields a `Served`: ``.url`` (the page's address with the token),
    ``.base`` (``http://127.0.0.1:PORT``), ``.token``, ``.port``, ``.srv`` (the Server) and
    ``.get(path)``, ``.post(path, body)``, ``.request(...)`` (urllib), each giving a `Reply`
    (``.status``, ``.json``, ``.headers``, ``.body``). One server per test module.
make_server
    A factory for a server of other limits or folders: ``make_server(netlist, limits={...})``;
    every server it makes is stopped after the test.

The browser tests use `server` too: keep these names stable.

pytest keeps one module named ``conftest`` in sys.modules: once this file is loaded, a
``from conftest import run`` anywhere (tests/engine, tests/model do so inside tests) finds
this module, not tests/conftest.py. So this module also carries tests/conftest.py's plain
names (its helpers and constants; not its fixtures or hooks, which pytest already has).
"""
from __future__ import annotations

import json
import os
import urllib.error
import urllib.request
from dataclasses import dataclass, field
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # as netsim's main() sets before numpy
os.environ.setdefault("OMP_NUM_THREADS", "1")

import pytest  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
RAIL = ROOT / "netlists" / "rail2dof_mech.yaml"
TOKEN = "test-token-5Nq2yZ0vYkq1w8xR3LmA"


def _is_fixture(obj) -> bool:
    return hasattr(obj, "_fixture_function_marker") or hasattr(obj, "_pytestfixturefunction")


def _root_names() -> dict:
    """The plain names of tests/conftest.py (a private copy of it, loaded by path)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("_netsim_tests_root_conftest",
                                                  ROOT / "tests" / "conftest.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return {k: v for k, v in vars(mod).items()
            if not k.startswith(("_", "pytest_")) and not _is_fixture(v)
            and getattr(v, "__module__", mod.__name__) != "builtins"}


@dataclass
class Reply:
    """An HTTP answer: status, headers, raw body and (when it is JSON) the decoded object."""

    status: int
    headers: dict
    body: bytes
    json: object = None


@dataclass
class Served:
    """A running server and a small urllib client for it."""

    srv: object
    token: str
    port: int
    base: str = field(init=False)
    url: str = field(init=False)

    def __post_init__(self):
        self.base = f"http://127.0.0.1:{self.port}"
        self.url = f"{self.base}/?token={self.token}"

    def request(self, method: str, path: str, body=None, headers=None, token=True,
                raw: bytes | None = None, timeout: float = 60) -> Reply:
        """One request; `body` is sent as JSON (or `raw` bytes as they are); the token is
        sent as X-Netsim-Token unless `token` is False (or a text: that token)."""
        h = {"Content-Type": "application/json"}
        if token:
            h["X-Netsim-Token"] = self.token if token is True else token
        h.update(headers or {})
        data = raw if raw is not None else (None if body is None else json.dumps(body).encode())
        req = urllib.request.Request(self.base + path, data=data, headers=h, method=method)
        try:
            with urllib.request.urlopen(req, timeout=timeout) as resp:
                status, hdrs, payload = resp.status, dict(resp.headers), resp.read()
        except urllib.error.HTTPError as exc:
            status, hdrs, payload = exc.code, dict(exc.headers), exc.read()
        try:
            obj = json.loads(payload.decode("utf-8"))
        except (UnicodeDecodeError, ValueError):
            obj = None
        return Reply(status, hdrs, payload, obj)

    def get(self, path: str, **kw) -> Reply:
        return self.request("GET", path, **kw)

    def post(self, path: str, body, **kw) -> Reply:
        return self.request("POST", path, body, **kw)


def _start(netlist=RAIL, limits=None, examples=None, token=TOKEN, **kw) -> Served:
    from netsim.serve.app import Server

    if netlist is not None:
        path = Path(netlist)
        netlist = str(path if path.is_absolute() else ROOT / path)
    srv = Server(netlist, host="127.0.0.1", port=0,
                 token=token, examples=str(examples or ROOT / "netlists"), limits=limits, **kw)
    srv.start()
    return Served(srv, token, srv.port)


@pytest.fixture(scope="module")
def server(request):
    """The rail model's server (or the netlist given by indirect parametrisation)."""
    s = _start(getattr(request, "param", RAIL))
    yield s
    s.srv.stop()


@pytest.fixture
def make_server():
    """make_server(netlist=RAIL, limits=None, examples=None, **Server options) -> Served,
    stopped afterwards."""
    made = []

    def make(netlist=RAIL, limits=None, examples=None, **kw):
        s = _start(netlist, limits, examples, **kw)
        made.append(s)
        return s

    yield make
    for s in made:
        s.srv.stop()


for _name, _value in _root_names().items():     # tests/conftest.py's helpers, where not our own
    globals().setdefault(_name, _value)
