"""`netsim draw` of laws (B1) and switched elements (B2): their symbols and labels in the SVG.

The reference for each symbol is its drawing as a textbook draws it, written here as the
strokes the SVG must hold for that element (each `symbol:NAME` group of the SVG is one
stroke; a stroke is its number of vertices, or "circle"), independently of
`netsim.report.draw_symbols`: a diode is two leads, a closed triangle (4 vertices, the
first again) and its bar; a switch two leads, the lever and two contact circles; a stop two
leads, a plate and a closed bump; a friction a block (closed, 5 vertices) on a surface with
five hatch strokes; a law element its linear element's strokes plus an arrow through it (a
shaft and a head of 3 vertices). A symbol that is missing (a plain rectangle in its place)
or that loses its mark fails the test. The labels are read from the SVG's text comments
(matplotlib writes each text there).
"""
from __future__ import annotations

import re

import pytest

from conftest import run

NET = """\
netsim: 1
name: drawnl
parameters: {m: 1 kg, k1: 400 N/m, k3: 2e6 N/m^3, c2: 30 N*s^2/m^2}
elements:
  M1: {type: mass, nodes: [m], m: m, domain: translational}
  K1: {type: spring, nodes: [m, ground], force: k1*x + k3*x^3}
  K2: {type: spring, nodes: [m, ground], force: k1*x}
  K3: {type: spring, nodes: [m, ground], k: k1}
  B1: {type: damper, nodes: [m, ground], force: c2*v*abs(v)}
  B2: {type: damper, nodes: [m, ground], b: 3 N*s/m}
  S1: {type: stop, nodes: [m, ground], k: 1e5 N/m, upper: 5 mm}
  F1: {type: friction, nodes: [m, belt], coulomb: 2 N, static: 3 N}
  V: {type: velocity_source, nodes: [belt, ground], waveform: 0.1}
  Vs: {type: voltage_source, nodes: [a, ground], waveform: {shape: sine, amplitude: 10 V, frequency: 50 Hz}}
  D1: {type: diode, nodes: [a, o], vf: 0.7 V}
  SW: {type: switch, nodes: [o, c], closed: {shape: step, at: 5 ms, value: 1}}
  R: {type: resistor, nodes: [c, ground], R: 1 kohm}
  C: {type: capacitor, nodes: [c, ground], charge: 1 uF*v + 1e-7 uF/V*v^2}
  C2: {type: capacitor, nodes: [c, ground], C: 1 uF}
  D2: {type: diode, nodes: [c, ground], model: shockley, is: 1e-14 A}
"""

ARROW = [2, 3]          # a law's mark: the shaft, the head


def _strokes(svg: str) -> dict:
    """{element: [stroke, ...]} of the SVG's `symbol:NAME` groups, in drawing order; a
    stroke is its vertex count (M and L commands) or "circle" (a path of curves)."""
    out = {}
    for name, body in re.findall(r'<g id="symbol:([^"]+)">(.*?)</g>', svg, re.S):
        d = re.search(r'\sd="([^"]*)"', body).group(1)
        stroke = "circle" if "C" in d else len(re.findall(r"[ML]\s", d))
        out.setdefault(name, []).append(stroke)
    return out


def _closed(svg: str, name: str, vertices: int) -> bool:
    """Has element `name` a closed stroke of `vertices` vertices (first = last)?"""
    for n, body in re.findall(r'<g id="symbol:([^"]+)">(.*?)</g>', svg, re.S):
        if n != name:
            continue
        pts = re.findall(r"[ML]\s+([-\d.]+)\s+([-\d.]+)", body)
        if len(pts) == vertices and pts[0] == pts[-1]:
            return True
    return False


@pytest.fixture(scope="module")
def svg(tmp_path_factory):
    folder = tmp_path_factory.mktemp("draw")
    (folder / "net.yaml").write_text(NET)
    status, out, err = run(["draw", folder / "net.yaml", "-o", folder / "net.svg"])
    assert status == 0, err
    return (folder / "net.svg").read_text()


def test_switched_symbols(svg):
    s = _strokes(svg)
    assert s["D1"] == [2, 4, 2, 2] and _closed(svg, "D1", 4)             # triangle and bar
    assert sorted(s["SW"], key=str) == [2, 2, 2, "circle", "circle"]     # the lever, contacts
    assert s["S1"] == [2, 2, 7, 2] and _closed(svg, "S1", 7)             # plate, gap, bump
    assert s["F1"][1:3] == [5, 2] and s["F1"][3:8] == [2] * 5           # block, surface, hatch
    assert len(s["F1"]) == 9 and _closed(svg, "F1", 5)


def test_a_shockley_diode_is_drawn_as_a_diode(svg):
    s = _strokes(svg)
    assert s["D2"] == s["D1"] and _closed(svg, "D2", 4)


@pytest.mark.parametrize("law, linear", [("K1", "K3"), ("B1", "B2"), ("C", "C2")])
def test_a_law_is_its_linear_symbol_with_an_arrow(svg, law, linear):
    s = _strokes(svg)
    assert s[law] == s[linear] + ARROW


def test_a_linear_law_is_the_linear_element(svg):
    """force: k1*x is the spring k1: the same symbol, no mark."""
    s = _strokes(svg)
    assert s["K2"] == s["K3"]


def test_labels(svg):
    labels = set(re.findall(r"<!-- (.*?) -->", svg))
    for text in ("K1  force = k1*x + k3*x^3", "B1  force = c2*v*abs(v)", "K2  400 N/m",
                 "C  charge = 1 uF*v + 1e-7 uF/V*v^2", "S1  k 1e5 N/m, upper 5 mm",
                 "F1  coulomb 2 N, static 3 N", "D1  vf 700 mV", "SW  closed: step waveform",
                 "D2  shockley: is*(exp(v/(n*vt)) - 1), is 0.01 pA"):
        assert text in labels, text
    assert not any(t.endswith("  ?") for t in labels)
