"""The playground's endpoints, each against a reference computed without the server.

References: the command line in a subprocess (`netsim run --json` and its CSV, `netsim check`
and its FILE:LINE:COL line, `netsim check --json`, `netsim schema`, `netsim dual` then
`netsim compare`, `netsim tf --json`), the file system (the example list, the saved file),
and for the transfer function the 2-DOF closed form G(s) = c1·c2 / ((m1 s² + c1)(m2 s² + c1 +
c2) − c1²), c_i = b_i s + k_i, written here with numpy's polynomials. Tolerances: 1e-12
relative for numbers the server and the command line compute by the same functions (they
must agree to rounding), 1e-9 for the closed form (polynomial roots and evaluation).
"""
from __future__ import annotations

import csv
import json
import os
import re

import numpy as np
import pytest

from conftest import RAIL, ROOT, run_netsim  # tests/serve/conftest.py (run_netsim: tests/conftest.py's)

REL = 1e-12


def body(text=None, **kw):
    """A request body for the rail model (its text unless given)."""
    return {"text": RAIL.read_text() if text is None else text, "path": "netlists/rail2dof_mech.yaml"
            if text is None or kw.pop("rail_path", True) else None, "client": None, **kw}


def close(a, b, rel=REL):
    return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)


# ------------------------------------------------------------------ session, schema, examples

def test_session_lists_every_netlist_and_the_served_one(server):
    r = server.get("/api/session")
    assert r.status == 200
    s = r.json
    import netsim

    assert s["version"] == netsim.__version__
    assert s["netlist"]["text"] == RAIL.read_text()
    assert os.path.samefile(os.path.join(os.getcwd(), s["netlist"]["path"])
                            if not os.path.isabs(s["netlist"]["path"]) else s["netlist"]["path"], RAIL)
    listed = {os.path.realpath(e["path"]) for e in s["examples"]}
    on_disk = {os.path.realpath(p) for p in (ROOT / "netlists").glob("*.yaml")}
    on_disk |= {os.path.realpath(p) for p in (ROOT / "netlists" / "examples").glob("*.yaml")}
    assert listed == on_disk
    rail = [e for e in s["examples"] if os.path.realpath(e["path"]) == str(RAIL)][0]
    assert rail["title"] == "2-DOF rail vehicle, mechanical network (Table II)"
    assert s["limits"]["body_bytes"] == 1 << 20 and s["limits"]["seconds"] == 10


def test_schema_is_netsim_schema(server):
    r = server.get("/api/schema")
    assert r.status == 200
    cli = run_netsim(["schema"])
    assert cli.returncode == 0
    assert r.json == json.loads(cli.stdout)


def test_example_gives_the_file_and_refuses_others(server):
    ex = server.get("/api/session").json["examples"]
    duff = [e for e in ex if e["path"].endswith("duffing.yaml")][0]
    r = server.get("/api/example?path=" + duff["path"])
    assert r.status == 200 and r.json["text"] == (ROOT / "netlists/examples/duffing.yaml").read_text()
    r = server.get("/api/example?path=/etc/passwd")
    assert r.status == 404 and "no example" in r.json["error"]


# ------------------------------------------------------------------ check

def test_check_typo_in_a_type_name_is_where_netsim_check_says(server, tmp_path):
    text = RAIL.read_text().replace("type: damper, nodes: [bogie, body]", "type: dampr, nodes: [bogie, body]")
    assert text != RAIL.read_text()
    f = tmp_path / "typo.yaml"
    f.write_text(text)
    cli = run_netsim(["check", f])
    assert cli.returncode == 2
    m = re.match(rf"{re.escape(str(f))}:(\d+):(\d+): error: (.*) \((.*)\)$", cli.stderr.strip())
    assert m, cli.stderr
    r = server.post("/api/check", {"text": text, "path": None})
    assert r.status == 200 and r.json["ok"] is False
    (d,) = r.json["diagnostics"]
    assert (d["line"], d["col"]) == (int(m.group(1)), int(m.group(2)))
    assert d["line"] == 22 and d["severity"] == "error"          # the B1 line, at 'dampr'
    assert d["message"] == m.group(3) and d["hint"] == m.group(4) == "did you mean 'damper'?"
    # the sliders survive an error below the parameters
    assert [p["name"] for p in r.json["parameters"]][:3] == ["m1", "m2", "b1"]


def test_check_object_is_netsim_check_json(server):
    r = server.post("/api/check", body())
    assert r.status == 200 and r.json["ok"] is True, r.json
    cli = run_netsim(["check", "--json", "netlists/rail2dof_mech.yaml"], cwd=ROOT)
    ref = json.loads(cli.stdout)
    got = dict(r.json["check"])
    ref.pop("file"), got.pop("file")
    assert got == ref


def test_check_parameters_as_written_with_a_decade_each_side(server):
    params = {p["name"]: p for p in server.post("/api/check", body()).json["parameters"]}
    b1 = params["b1"]
    assert (b1["value"], b1["unit"], b1["text"]) == (57.53, "N*s/m", "57.53 N*s/m")
    assert close(b1["min"], 5.753) and close(b1["max"], 575.3)
    assert params["speed"]["unit"] == "rpm" and params["speed"]["line"] == 17
    assert not any(p["expression"] for p in params.values())


def test_check_set_of_an_unknown_parameter_is_a_diagnostic(server):
    r = server.post("/api/check", body(set={"b9": "1 N*s/m"}))
    assert r.json["ok"] is False
    assert "no parameter 'b9'" in r.json["diagnostics"][0]["message"]
    assert "b1" in r.json["diagnostics"][0]["hint"]


SINGULAR = """netsim: 1
name: sing
domain: electrical
elements:
  V1: {type: voltage_source, nodes: [a, ground], waveform: {shape: step, value: 1 V}}
  V2: {type: voltage_source, nodes: [a, ground], waveform: {shape: step, value: 2 V}}
  R1: {type: resistor, nodes: [a, ground], R: 1 ohm}
analyses:
  transient: {stop: 1 s, step: 10 ms}
probes: [v(a)]
"""


@pytest.mark.parametrize("endpoint, command", [("/api/check", "check"), ("/api/run", "run")])
def test_a_singular_network_is_a_diagnostic_where_netsim_says(server, tmp_path, endpoint, command):
    f = tmp_path / "sing.yaml"
    f.write_text(SINGULAR)
    cli = run_netsim([command, f, *(["--out", tmp_path] if command == "run" else [])])
    assert cli.returncode == 3                      # a simulation error, not an input error
    m = re.match(rf"{re.escape(str(f))}:(\d+):(\d+): error: (.*) \((.*)\)$", cli.stderr.strip())
    assert m, cli.stderr
    r = server.post(endpoint, {"text": SINGULAR, "path": None})
    assert r.status == 200 and r.json["ok"] is False
    (d,) = r.json["diagnostics"]
    assert (d["line"], d["col"], d["message"], d["hint"]) == (int(m.group(1)), int(m.group(2)),
                                                               m.group(3), m.group(4))
    if endpoint == "/api/check":
        assert r.json["check"]["topology"] is not None and r.json["parameters"] == []


# ------------------------------------------------------------------ run

def test_run_with_set_equals_netsim_run_set(server, tmp_path):
    r = server.post("/api/run", body(set={"b1": "45 N*s/m"}, svg=False))
    assert r.status == 200 and r.json["ok"] is True, r.json
    assert r.json["svg"] is None
    tr = r.json["transient"]
    cli = run_netsim(["run", "--json", "--set", "b1=45 N*s/m", "--out", tmp_path, RAIL])
    assert cli.returncode == 0, cli.stderr
    ref = json.loads(cli.stdout)["analyses"]["transient"]
    assert tr["points"] == ref["points"] == 6001
    for p in tr["probes"]:
        for k in ("rms", "min", "max", "mean"):
            assert close(p[k], ref["probes"][p["name"]][k]), (p["name"], k)
        assert p["unit"] == ref["probes"][p["name"]]["unit"]
    body_rms = [p for p in tr["probes"] if p["name"] == "v(body)"][0]["rms"]
    default = server.post("/api/run", body(svg=False)).json["transient"]["probes"][0]["rms"]
    assert not close(body_rms, default, 1e-3)          # b1 did change the answer
    with open(ref["csv"]) as fh:                         # every sample, as the CSV has it
        rows = list(csv.reader(fh))
    cols = np.array(rows[1:], float).T
    assert np.allclose(tr["t"], cols[0], rtol=REL, atol=0)
    for k, p in enumerate(tr["probes"]):
        assert rows[0][k + 1] == f"{p['name']} [{p['unit']}]"
        a, b = np.array(p["values"]), cols[k + 1]
        assert np.max(np.abs(a - b)) <= REL * np.max(np.abs(b))


def test_run_binary_samples_are_the_same_numbers(server):
    import base64

    as_list = server.post("/api/run", body(set={"b1": "50 N*s/m"}, svg=False)).json["transient"]
    as_bin = server.post("/api/run", body(set={"b1": "50 N*s/m"}, svg=False, binary=True)).json["transient"]
    dec = lambda v: np.frombuffer(base64.b64decode(v["f64"]), "<f8")  # noqa: E731
    assert np.array_equal(dec(as_bin["t"]), as_list["t"])
    for a, b in zip(as_list["probes"], as_bin["probes"]):
        assert np.array_equal(dec(b["values"]), a["values"]) and a["rms"] == b["rms"]


def test_run_gives_the_drawing(server):
    r = server.post("/api/run", body())
    svg = r.json["svg"]
    assert svg.startswith("<svg") and svg.rstrip().endswith("</svg>")
    for name in ("M1", "M2", "K1", "B1", "K2", "B2", "Y"):
        assert f'id="label:{name}"' in svg
    d = server.post("/api/draw", body())
    assert d.json["ok"] and d.json["svg"] == svg


# ------------------------------------------------------------------ analog

def test_analog_impedance_at_100_every_row_ok_as_netsim_compare(server, tmp_path):
    r = server.post("/api/analog", body(analogy="impedance", scale=100, svg=False))
    assert r.status == 200 and r.json["ok"] is True, r.json
    cmp = r.json["compare"]
    assert cmp["ok"] and cmp["rows"] and all(row["ok"] for row in cmp["rows"])
    out = tmp_path / "rail_imp.yaml"
    d = run_netsim(["dual", "--analogy", "impedance", "--scale", "100", "-o", out, RAIL])
    assert d.returncode == 0, d.stderr
    c = run_netsim(["compare", "--json", RAIL, out])
    assert c.returncode == 0, c.stderr
    ref = {(p["a"], p["b"]): p for p in json.loads(c.stdout)["pairs"]}
    assert {(row["a"], row["b"]) for row in cmp["rows"]} == set(ref)
    for row in cmp["rows"]:
        p = ref[(row["a"], row["b"])]
        assert close(row["rms_a"], p["rms_a"]) and close(row["rms_b"], p["rms_b"])
        assert row["error"] <= 1e-6
    # the generated netlist is the one netsim dual writes (but for the path to its source,
    # relative to where each is written: in analog_of and the first comment)
    strip = lambda s: [ln for ln in s.splitlines() if not ln.startswith(("analog_of:", "# "))]  # noqa: E731
    assert strip(r.json["netlist"]) == strip(out.read_text())
    a = np.array(cmp["rows"][0]["values_a"]); b = np.array(cmp["rows"][0]["values_b"])
    assert a.shape == b.shape == (6001,) and np.max(np.abs(a - b)) <= 1e-6 * np.sqrt(np.mean(a * a))


# ------------------------------------------------------------------ tf

def _closed_form():
    m1, m2, b1, b2, k1, k2 = 0.794, 0.748, 57.53, 57.53, 400.0, 400.0
    P = np.polynomial.Polynomial
    c1, c2 = P([k1, b1]), P([k2, b2])
    num = c1 * c2
    den = (P([0, 0, m1]) + c1) * (P([0, 0, m2]) + c1 + c2) - c1 * c1
    return num, den


def test_tf_matches_the_closed_form_and_netsim_tf(server):
    r = server.post("/api/tf", body())
    assert r.status == 200 and r.json["ok"] is True, r.json
    t = r.json
    assert (t["input"], t["output"], t["unit"]) == ("Y", "v(body)", "1")
    num, den = _closed_form()
    f = np.array(t["bode"]["f"])
    s = 2j * np.pi * f
    H = num(s) / den(s)
    assert np.allclose(t["bode"]["mag_db"], 20 * np.log10(np.abs(H)), rtol=0, atol=1e-9)
    poles = np.array([complex(*p) for p in t["poles"]])
    ref = den.roots()
    assert np.max(np.abs(np.sort_complex(poles) - np.sort_complex(ref))) <= 1e-9 * np.max(np.abs(ref))
    assert close(t["dc_gain"], 1.0, 1e-9)
    cli = json.loads(run_netsim(["tf", "--json", RAIL]).stdout)
    assert t["poles"] == cli["poles"] and t["zeros"] == cli["zeros"]
    assert t["latex"].startswith("G(s) = \\frac{") and "s^{4}" in t["latex"]
    fn = sorted(m["f_n"] for m in t["modes"])          # every pole real here: one mode each
    w = sorted(abs(p) / (2 * np.pi) for p in ref if p.imag >= 0)
    assert len(fn) == len(w) == 4 and all(close(a, b, 1e-9) for a, b in zip(fn, w))


# ------------------------------------------------------------------ save

def test_save_writes_atomically_and_refuses_outside(make_server, tmp_path):
    src = tmp_path / "mine.yaml"
    src.write_text(RAIL.read_text())
    s = make_server(src)
    before = os.stat(src).st_ino
    new = RAIL.read_text().replace("57.53", "60")
    r = s.post("/api/save", {"path": str(src), "text": new})
    assert r.status == 200 and r.json["ok"] is True
    assert src.read_text() == new
    assert os.stat(src).st_ino != before            # replaced by a rename, not rewritten in place
    assert [p.name for p in tmp_path.iterdir()] == ["mine.yaml"]    # no temporary left
    fresh = tmp_path / "sub.yaml"
    assert s.post("/api/save", {"path": str(fresh), "text": "netsim: 1\n"}).status == 200
    assert fresh.read_text() == "netsim: 1\n"
    outside = tmp_path.parent / f"{tmp_path.name}-outside.yaml"
    for path in (str(outside), str(tmp_path / ".." / outside.name), "/etc/netsim.yaml",
                 str(tmp_path / "mine.txt")):
        r = s.post("/api/save", {"path": path, "text": "x"})
        assert r.status == 403, path
        assert "outside" in r.json["error"] or ".yaml" in r.json["error"]
    assert not outside.exists()
    link = tmp_path / "link.yaml"
    os.symlink(outside, link)
    r = s.post("/api/save", {"path": str(link), "text": "x"})
    assert r.status == 403 and not outside.exists()


# ------------------------------------------------------------------ ac, operating point, every netlist

def test_run_ac_and_operating_point_are_netsim_run_s(server, tmp_path):
    tf_net = ROOT / "netlists" / "examples" / "rail2dof_tf.yaml"
    r = server.post("/api/run", {"text": tf_net.read_text(), "path": str(tf_net), "svg": False})
    assert r.status == 200 and r.json["ok"] is True, r.json
    ac = r.json["ac"]
    cli = run_netsim(["run", "--json", "--out", tmp_path, tf_net])
    ref = json.loads(cli.stdout)["analyses"]["ac"]
    with open(ref["csv"]) as fh:
        rows = list(csv.reader(fh))
    cols = np.array(rows[1:], float).T
    assert np.allclose(ac["f"], cols[0], rtol=REL, atol=0) and ac["input"] == ref["input"]
    for p in ac["probes"]:
        k = rows[0].index(f"{p['name']} [dB]")
        assert rows[0][k - 1] == f"|{p['name']}| [{p['unit']}]"
        assert np.max(np.abs(np.array(p["mag_db"]) - cols[k])) <= 1e-9
        ph = np.array(p["phase_deg"])
        assert np.max(np.abs(ph - cols[k + 1])) <= 1e-9
    grav = ROOT / "netlists" / "examples" / "rail2dof_gravity.yaml"
    r = server.post("/api/run", {"text": grav.read_text(), "path": str(grav), "svg": False})
    assert r.json["ok"] is True, r.json
    ref = json.loads(run_netsim(["run", "--json", "--out", tmp_path, grav]).stdout)["analyses"]
    assert r.json["operating_point"] == ref["operating_point"]
    for p in r.json["transient"]["probes"]:
        assert close(p["rms"], ref["transient"]["probes"][p["name"]]["rms"])


SHIPPED = sorted((ROOT / "netlists").glob("*.yaml")) + sorted((ROOT / "netlists" / "examples").glob("*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=[p.name for p in SHIPPED])
def test_every_shipped_netlist_checks_runs_and_has_a_tf_answer(server, path):
    """The playground serves whatever elements netsim has: every shipped netlist is checked,
    run (its probes, each sample finite, where it has a transient) and given a tf answer (a diagnostic where netsim tf
    refuses, e.g. no source), never an internal error."""
    import netsim

    net = netsim.load(str(path))
    text, probes = path.read_text(), [p.text for p in net.probes]
    c = server.post("/api/check", {"text": text, "path": str(path)})
    assert c.status == 200 and c.json["ok"] is True, c.json["diagnostics"]
    r = server.post("/api/run", {"text": text, "path": str(path), "svg": False})
    assert r.status == 200 and r.json["ok"] is True, r.json["diagnostics"]
    t = server.post("/api/tf", {"text": text, "path": str(path)})
    assert t.status == 200 and (t.json["ok"] or t.json["diagnostics"][0]["severity"] == "error")
    got = r.json["transient"]
    if "transient" not in net.analyses:
        assert got is None
        return
    assert [p["name"] for p in got["probes"]] == probes
    assert all(v is not None for p in got["probes"] for v in p["values"])
