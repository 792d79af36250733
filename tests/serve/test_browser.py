"""The playground in a real headless browser (Debian's chromium, driven by Playwright).

One page on the `server` fixture (the rail model, netlists/rail2dof_mech.yaml), through the
issue's steps in order (the tests share the page and run in file order): the drawing and
plots appear; hover values carry units, a drag zooms and the CSV holds the zoomed span
(reference: the server's own points, exactly); a typo in a type name is marked on its line
with the did-you-mean hint, and the schema's completion mends it; the b1 slider changes the
RMS of v(body) to what `netsim run --json --set b1=...` gives (reference: that separate
process; tolerance: the 4 significant digits the page shows); the impedance analog's compare
rows are all "ok" (reference: `netsim compare`'s own verdict, tolerance 1e-6, as the server
sends it); the tf tab; the examples menu; save (on a copy in a tmp folder).
Screenshots go to a temporary folder (or $NETSIM_SHOTS) and are checked to be real images.
No browser is downloaded: the system's /usr/bin/chromium is used or the module is skipped.
The server's Content-Security-Policy stays on (no `eval`: waits are locators).
"""
from __future__ import annotations

import itertools
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
RAIL = ROOT / "netlists" / "rail2dof_mech.yaml"
CHROMIUM = "/usr/bin/chromium"

sync_api = pytest.importorskip("playwright.sync_api",
                               reason="playwright is not installed (pip install -e '.[test]')")
pytestmark = pytest.mark.skipif(not os.path.exists(CHROMIUM),
                                reason=f"{CHROMIUM} is absent (CI installs Debian's chromium)")
WAIT = 20_000   # ms: the longest wait for one step (a cold first run included)


@pytest.fixture(scope="module")
def shots(tmp_path_factory):
    """Where screenshots go: $NETSIM_SHOTS (to keep them, e.g. for docs/img), else a tmp dir."""
    folder = Path(os.environ.get("NETSIM_SHOTS") or tmp_path_factory.mktemp("shots"))
    folder.mkdir(parents=True, exist_ok=True)
    return folder


@pytest.fixture(scope="module")
def browser():
    """Headless chromium: the system's, never a downloaded one."""
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True)
        yield b
        b.close()


def open_page(browser, served):
    """A new page at a server's URL (with its token), every first answer shown; page
    errors (uncaught exceptions) collected in `.errors`."""
    pg = browser.new_page(viewport={"width": 1400, "height": 1000})
    errors = []
    pg.on("pageerror", lambda e: errors.append(str(e)))
    pg.goto(served.url)
    idle(pg)
    pg.errors = errors
    return pg


@pytest.fixture(scope="module")
def page(browser, server):
    """The rail model's page, shared by the steps below in their order.

    The server is warmed first, as `netsim serve` does when it starts (its first requests,
    three at once from the page, then find the libraries loaded)."""
    server.srv.warm()
    pg = open_page(browser, server)
    yield pg
    pg.close()


def idle(pg):
    """Wait until the page has shown the answers to its latest state (body[data-idle=1]).

    Waits use locators, never wait_for_function: the server's Content-Security-Policy
    forbids evaluating strings in the page, and the test keeps it on."""
    pg.locator("body[data-idle='1']").wait_for(state="attached", timeout=WAIT)


def shoot(pg, shots, name):
    path = shots / name
    pg.screenshot(path=str(path), full_page=True)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 20_000
    return path


_SEQ = itertools.count(1)


def rail_run(server):
    """The rail model's transient as the server's /api/run gives it (the test's own client)."""
    reply = server.post("/api/run", {"text": RAIL.read_text(), "path": str(RAIL), "set": {},
                                     "client": "browser-test", "seq": next(_SEQ)})
    assert reply.status == 200 and reply.json["ok"], reply.json
    return reply.json["transient"]


def probes_of(server):
    """The rail model's probes and their units, as the server's run reports them."""
    return [(p["name"], p["unit"]) for p in rail_run(server)["probes"]]


def test_drawing_and_plots_appear(page, server, shots):
    probes = probes_of(server)
    assert page.locator("#drawing svg").count() == 1
    # the drawing (netsim's own, its text drawn as paths) is the server's, shown whole
    assert page.locator("#drawing svg path, #drawing svg use").count() > 50
    # one plot per unit, every probe in the statistics table
    assert page.locator("#plots .uplot").count() == len({u for _, u in probes})
    cells = page.locator("#stats td.rms")
    shown = [cells.nth(i).get_attribute("data-probe") for i in range(cells.count())]
    assert shown == [n for n, _ in probes]
    # a slider per parameter the student wrote (the rail model's 9)
    assert page.locator("#sliders .slider").count() == 9
    assert page.errors == []
    shoot(page, shots, "playground.png")


def test_plot_hover_zoom_and_csv(page, server):
    """Hover shows values with units; CSV has the shown points; a drag zooms, and the CSV
    then holds only the zoomed span. Reference: the run's own points (the server's)."""
    run = rail_run(server)
    first = page.locator("#plots .plot").first
    over = first.locator(".u-over")
    box = over.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    values = first.locator(".u-legend .u-value").all_text_contents()
    assert values[0].endswith(" s") and all(v.endswith(" m/s") for v in values[1:]), values

    def csv():
        with page.expect_download() as dl:
            first.locator("button.csv").click()
        return Path(dl.value.path()).read_text().splitlines()

    whole = csv()
    assert whole[0] == "t [s],v(body) [m/s],v(bogie) [m/s],v(rail) [m/s]"
    assert len(whole) - 1 == len(run["t"])
    assert float(whole[-1].split(",")[1]) == run["probes"][0]["values"][-1]
    y = box["y"] + box["height"] / 2            # drag over the middle fifth: zoom in x
    page.mouse.move(box["x"] + 0.4 * box["width"], y)
    page.mouse.down()
    page.mouse.move(box["x"] + 0.6 * box["width"], y, steps=5)
    page.mouse.up()
    zoomed = csv()
    t = [float(r.split(",")[0]) for r in zoomed[1:]]
    assert 0.1 * len(run["t"]) < len(t) < 0.3 * len(run["t"])
    assert 2.0 < t[0] < t[-1] < 4.0           # the middle of the 6 s run
    over.dblclick()                          # zoom out again


def test_typo_marked_with_hint(page, shots):
    lines = RAIL.read_text().splitlines()
    row = next(i for i, l in enumerate(lines, 1) if l.lstrip().startswith("B1:"))
    text = lines[row - 1]
    page.locator(".cm-line", has_text="B1: {type: damper").click()
    page.keyboard.press("End")             # then left to just after "damp", as a student would
    for _ in range(len(text) - (text.index("damper") + len("damp"))):
        page.keyboard.press("ArrowLeft")
    page.keyboard.press("Delete")          # damper -> dampr
    page.keyboard.press("Escape")          # the completion list, if open
    item = page.locator("#diagnostics li.error")
    item.wait_for(timeout=WAIT)
    assert item.get_attribute("data-line") == str(row)
    assert "did you mean 'damper'" in item.text_content()
    marked = page.locator(".cm-line .cm-lintRange-error")
    marked.wait_for(timeout=WAIT)
    assert marked.text_content() == "dampr"
    # the marker sits on the typo's line: the row-th line of the editor
    assert page.locator(".cm-line").nth(row - 1).locator(".cm-lintRange-error").count() == 1
    shoot(page, shots, "playground_lint.png")
    # completion from the schema: at the end of the typo, Ctrl-Space offers the type
    # names (with the schema's description of each); accepting "damper" mends the line
    page.keyboard.press("ArrowRight")
    page.keyboard.press("Control+Space")
    option = page.locator(".cm-tooltip-autocomplete li", has_text="damper")
    option.first.wait_for(timeout=WAIT)
    assert "kind D" in option.first.text_content()
    shoot(page, shots, "playground_complete.png")
    option.first.click()       # (Enter is ignored for 75 ms after the list opens: a click)
    sync_api.expect(page.locator(".cm-line").nth(row - 1)).to_have_text(text, timeout=WAIT)
    sync_api.expect(page.locator("#diagnostics li")).to_have_count(0, timeout=WAIT)
    idle(page)


def test_b1_slider_gives_the_cli_rms(page, shots, tmp_path):
    before = page.locator('#stats td.rms[data-probe="v(body)"]').text_content()
    slider = page.locator('.slider[data-param="b1"] input')
    slider.focus()
    for key in ["PageDown"] * 3 + ["ArrowLeft"] * 5:   # a drag: input events in a burst,
        page.keyboard.press(key)                       # their runs coalesced by the page
    idle(page)
    text = page.locator('.slider[data-param="b1"]').get_attribute("data-set")
    assert re.fullmatch(r"[-+0-9.e]+ N\*s/m", text), text
    shown = page.locator('#stats td.rms[data-probe="v(body)"]').text_content()
    assert shown != before
    cli = subprocess.run([sys.executable, "-m", "netsim", "run", "--json", "--set", f"b1={text}",
                          "--out", str(tmp_path), str(RAIL)],
                         capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert cli.returncode == 0, cli.stderr
    rms = json.loads(cli.stdout)["analyses"]["transient"]["probes"]["v(body)"]["rms"]
    assert float(shown) == float(f"{rms:.4g}"), (text, shown, rms)
    shoot(page, shots, "playground_slider.png")


def test_impedance_analog_every_row_ok(page, server, shots):
    page.select_option("#analogy", "impedance")
    sync_api.expect(page.locator("#analog-netlist")).to_contain_text("impedance analog", timeout=WAIT)
    idle(page)
    rows = page.locator("#compare tbody tr")
    n = rows.count()
    assert n == len(probes_of(server))
    verdicts = page.locator("#compare tbody td:last-child").all_text_contents()
    assert verdicts == ["ok"] * n
    assert page.locator("#overlay .uplot").count() == n
    assert page.locator("#analog-drawing svg").count() == 1
    shoot(page, shots, "playground_impedance.png")


def test_transfer_function_tab(page, shots):
    page.click("#tabs button[data-tab=tf]")
    page.locator("#tf-out .uplot").first.wait_for(timeout=WAIT)
    idle(page)
    assert page.locator("#tf-out .uplot").count() == 2       # |G| and phase
    assert page.locator("#tf-out svg.pz .pole").count() >= 1
    assert page.locator("#tf-out table.modes tbody tr").count() >= 1
    shoot(page, shots, "playground_tf.png")
    assert page.errors == []


def test_examples_menu_opens_one(page):
    path = "netlists/examples/sdof_free.yaml"
    first = (ROOT / path).read_text().splitlines()[0]
    page.select_option("#examples", path)
    sync_api.expect(page.locator("#path")).to_have_text(path, timeout=WAIT)
    sync_api.expect(page.locator(".cm-line").first).to_have_text(first, timeout=WAIT)
    idle(page)
    assert page.locator("#plots .uplot").count() >= 1
    # its own parameters' sliders, at its own values (the rail's moved b1 forgotten)
    rows = page.locator("#sliders .slider")
    assert [rows.nth(i).get_attribute("data-param") for i in range(rows.count())] == ["m1", "k1", "b1", "v0"]
    assert page.locator('.slider[data-param="b1"]').get_attribute("data-set") == "2 N*s/m"
    assert page.errors == []


def test_save_writes_the_edited_text(browser, make_server, tmp_path):
    """Save: the editor's text, written over the served file (a copy in a tmp folder)."""
    folder = tmp_path / "lab"
    folder.mkdir()
    target = folder / "rail.yaml"
    target.write_text(RAIL.read_text())
    served = make_server(target, examples=folder)
    pg = open_page(browser, served)
    try:
        pg.locator(".cm-content").click()
        pg.keyboard.press("Control+End")
        pg.keyboard.type("# saved from the playground\n")
        pg.click("#save")
        sync_api.expect(pg.locator("#status")).to_contain_text("saved", timeout=WAIT)
        assert target.read_text() == RAIL.read_text() + "# saved from the playground\n"
        pg.locator(".cm-content").click()       # Ctrl-S in the editor saves too
        pg.keyboard.press("Control+End")
        pg.keyboard.type("# and with Ctrl-S\n")
        pg.keyboard.press("Control+s")
        deadline = time.monotonic() + WAIT / 1000
        while not target.read_text().endswith("# and with Ctrl-S\n") and time.monotonic() < deadline:
            time.sleep(0.05)
        assert target.read_text() == RAIL.read_text() + "# saved from the playground\n# and with Ctrl-S\n"
        assert sorted(p.name for p in folder.iterdir()) == ["rail.yaml"]   # no temporary left
        assert pg.errors == []
    finally:
        pg.close()
