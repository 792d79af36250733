"""The committed playground bundle is what its sources and lockfile build.

`netsim serve` ships netsim/serve/static/app.js and app.css, built by esbuild from web/src
(`npm ci && npm run build` in web/). Reference: a fresh build, in a temporary copy of web/,
from the committed package-lock.json; tolerance: none (byte for byte), so an edit of
web/src without a rebuild, or a bundle edited by hand, fails here.
"""
from __future__ import annotations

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
