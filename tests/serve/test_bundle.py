"""The committed playground bundle is what its sources and lockfile build.

`netsim serve` ships netsim/serve/static/app.js and app.css, built by esbuild from web/src
(`npm ci && npm run build` in web/). Reference: a fresh build, in a temporary copy of web/,
from the committed package-lock.json; tolerance: none (byte for byte), so an edit of
web/src without a rebuild, or a bundle edited by hand, fails here.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
WEB = ROOT / "web"
STATIC = ROOT / "netsim" / "serve" / "static"
BUILT = ("app.js", "app.css")

pytestmark = pytest.mark.skipif(shutil.which("npm") is None,
                                reason="npm is not installed (CI installs it: .ci/run)")


def _npm(args, cwd, env):
    """Run npm; fail the test with npm's own output when it fails."""
    proc = subprocess.run(["npm", *args], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, f"npm {' '.join(args)} failed:\n{proc.stdout}\n{proc.stderr}"


def test_bundle_rebuilds_byte_for_byte(tmp_path):
    src = tmp_path / "web"
    shutil.copytree(WEB, src, ignore=shutil.ignore_patterns("node_modules"))
    out = tmp_path / "static"
    out.mkdir()
    env = {**os.environ, "NETSIM_STATIC": str(out), "npm_config_audit": "false",
           "npm_config_fund": "false", "npm_config_update_notifier": "false"}
    _npm(["ci"], src, env)
    _npm(["run", "build"], src, env)
    for name in BUILT:
        built, committed = (out / name).read_bytes(), (STATIC / name).read_bytes()
        assert built == committed, (
            f"netsim/serve/static/{name} is not what web/ builds ({len(committed)} bytes "
            f"committed, {len(built)} built): run `npm ci && npm run build` in web/ and commit")


def test_bundle_is_self_contained():
    """Offline: the page loads nothing from elsewhere (no CDN, no remote font or script)."""
    html = (STATIC / "index.html").read_text(encoding="utf-8")
    assert "/static/app.js" in html and "/static/app.css" in html
    for name in ("index.html", *BUILT):
        text = (STATIC / name).read_text(encoding="utf-8")
        for bad in ('src="http', "src='http", 'href="http', "@import url(", "//cdn."):
            assert bad not in text, f"{name} loads a remote asset ({bad!r})"


# ---- the completion walker (web/src/schema.js), run by node on the schema the server sends ----

SCHEMA = ROOT / "netsim" / "model" / "netlist.schema.json"
RAIL = ROOT / "netlists" / "rail2dof_mech.yaml"
CURSOR = "@@"

_RUNNER = """
import { yamlContext, suggest } from %s;
import fs from "node:fs";
const schema = JSON.parse(fs.readFileSync(%s, "utf8"));
const cases = JSON.parse(fs.readFileSync(0, "utf8"));
const out = cases.map((text) => {
  const pos = text.indexOf(%s);
  const ctx = yamlContext(text.replace(%s, ""), pos);
  return suggest(schema, ctx).map((o) => o.label);
});
process.stdout.write(JSON.stringify(out));
"""


def _complete(texts, tmp_path):
    """The completion labels schema.js offers at the cursor mark of each text."""
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed (CI installs npm, which brings it)")
    script = tmp_path / "complete.mjs"
    js = json.dumps
    script.write_text(_RUNNER % (js((WEB / "src" / "schema.js").as_uri()), js(str(SCHEMA)),
                                 js(CURSOR), js(CURSOR)))
    proc = subprocess.run([node, str(script)], input=json.dumps(texts), capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def _branch(schemas, key, value):
    """The `then` of the if/then among `schemas` chosen by key = value (read in Python)."""
    for s in schemas:
        cond = s.get("if", {}).get("properties", {}).get(key, {})
        if cond.get("const") == value:
            return s["then"]
    raise KeyError(value)


def test_completion_follows_the_schema(tmp_path):
    """Reference: the schema itself, walked here by hand for each place (tolerance: the same
    sets of names)."""
    schema = json.loads(SCHEMA.read_text())
    element = schema["$defs"]["element"]
    wave = schema["$defs"]["waveform"]["anyOf"][1]["allOf"]
    rail = RAIL.read_text()
    at = lambda old, new: rail.replace(old, new, 1)   # noqa: E731
    texts = [
        at("{type: damper, nodes: [bogie, body], b", "{type: dam@@, nodes: [bogie, body], b"),
        at("{type: damper, nodes: [bogie, body], b: b1}", "{type: damper, @@nodes: [bogie, body]}"),
        at("  M1: {type: mass", "  X1:\n    type: spring\n    @@\n  M1: {type: mass"),
        at("shape: crank_slider", "shape: cr@@"),
        at("  transient: {stop", "  @@\n  transient: {stop"),
        at("domain: translational", "domain: translational\n@@"),
        at("domain: translational", "domain: @@"),
    ]
    got = [set(x) for x in _complete(texts, tmp_path)]
    damper = _branch(element["allOf"], "type", "damper")["properties"]
    spring = _branch(element["allOf"], "type", "spring")["properties"]
    top = set(schema["properties"]) - {"netsim", "name", "title", "domain", "parameters",
                                       "elements", "analyses", "probes"}
    assert got[0] == set(element["properties"]["type"]["enum"])          # every element type
    assert got[1] == set(damper) - {"type", "nodes"}                     # a damper's other keys
    assert got[2] == set(spring) - {"type"}
    assert got[3] == {s["if"]["properties"]["shape"]["const"] for s in wave}
    assert got[4] == set(schema["properties"]["analyses"]["properties"]) - {"transient"}
    assert got[5] == top
    assert got[6] == set(schema["properties"]["domain"]["enum"])
