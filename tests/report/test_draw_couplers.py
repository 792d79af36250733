"""`netsim draw` with couplers, couplings and controlled sources (contract extension A2):
each coupler one two-port box joining its domains' sub-drawings, a mutual inductance a
dashed link between its two coils, a controlled source a diamond with its control beside
it; and nothing drawn over a box."""
from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

import netsim
from netsim.model import kinds
from netsim.report.draw import draw_file, draw_network
from netsim.report.draw_labels import label_of
from netsim.report.draw_layout import layout, links
from netsim.report.draw_symbols import symbol

DCM = """
netsim: 1
name: dcm
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: {shape: step, value: 12 V}}
  R1: {type: resistor, nodes: [in, m1], R: 1 ohm}
  L1: {type: inductor, nodes: [m1, m2], L: 0.5 mH}
  M:  {type: dc_motor, nodes: [m2, ground, rotor, ground], K: 0.05 V*s/rad}
  J1: {type: inertia, nodes: [rotor], J: 1e-4 kg*m^2}
  G:  {type: gear, nodes: [rotor, ground, load, ground], n: 5}
  J2: {type: inertia, nodes: [load], J: 4e-3 kg*m^2}
  B:  {type: rotary_damper, nodes: [load, ground], b: 1e-3 N*m*s/rad}
"""

SPEAKER = """
netsim: 1
name: speaker
elements:
  V1: {type: voltage_source, nodes: [in, ground], waveform: 1 V}
  Re: {type: resistor, nodes: [in, c1], R: 6 ohm}
  Le: {type: inductor, nodes: [c1, c2], L: 0.5 mH}
  VC: {type: voice_coil, nodes: [c2, ground, cone, ground], Bl: 7 T*m}
  Mm: {type: mass, nodes: [cone], m: 20 g}
  Ks: {type: spring, nodes: [cone, ground], k: 2000 N/m}
  Cd: {type: damper, nodes: [cone, ground], b: 1.5 N*s/m}
"""

PISTON = """
netsim: 1
name: cylinder
elements:
  Q1: {type: flow_source, nodes: [ground, ch], waveform: 1e-4 m^3/s}
  R1: {type: fluid_resistance, nodes: [ch, acc], R: 1e9 Pa*s/m^3}
  C1: {type: fluid_capacitance, nodes: [acc], C: 1e-10 m^3/Pa}
  P:  {type: piston, nodes: [ch, ground, rod, ground], A: 1e-3 m^2}
  M:  {type: mass, nodes: [rod], m: 50 kg}
  K:  {type: spring, nodes: [rod, ground], k: 1e4 N/m}
"""

# a rigid arm: port a floats between two points of the bar, port b is the bar's pitch
ARM = """
netsim: 1
name: arm
elements:
  X:  {type: velocity_source, nodes: [road, ground], waveform: 0.1 m/s}
  K:  {type: spring, nodes: [road, front], k: 1e4 N/m}
  A1: {type: rack_pinion, nodes: [front, cg, pitch, ground], r: 0.5 m}
  M:  {type: mass, nodes: [cg], m: 100 kg}
  J:  {type: inertia, nodes: [pitch], J: 10 kg*m^2}
"""

MUTUAL = """
netsim: 1
name: coupled
domain: electrical
elements:
  V:  {type: voltage_source, nodes: [in, ground], waveform: 1}
  R1: {type: resistor, nodes: [in, a], R: 10}
  L1: {type: inductor, nodes: [a, ground], L: 1 mH}
  L2: {type: inductor, nodes: [b, ground], L: 4 mH}
  K1: {type: mutual_inductance, inductors: [L1, L2], k: 0.9}
  R2: {type: resistor, nodes: [b, ground], R: 100}
"""

SKYHOOK = """
netsim: 1
name: skyhook
domain: translational
elements:
  Xr: {type: velocity_source, nodes: [road, ground], waveform: 0.1 m/s}
  K:  {type: spring, nodes: [road, body], k: 1e4 N/m}
  M:  {type: mass, nodes: [body], m: 100 kg}
  F:  {type: force_source, nodes: [body, ground], control: v(body), gain: 2000 N*s/m}
  E:  {type: velocity_source, nodes: [ref, ground], control: v(body), gain: 0.5}
  D:  {type: damper, nodes: [ref, ground], b: 1 N*s/m}
"""


def load(src):
    return netsim.loads(textwrap.dedent(src).lstrip("\n"))


def svg_of(src, tmp_path) -> str:
    path, _ = draw_file(load(src), str(tmp_path / "net.svg"))
    return Path(path).read_text()


@pytest.mark.parametrize("src, boxes", [(DCM, ["M", "G"]), (SPEAKER, ["VC"]), (PISTON, ["P"]),
                                        (ARM, ["A1"])])
def test_one_box_per_coupler(src, boxes, tmp_path):
    svg = svg_of(src, tmp_path)
    assert svg.count('id="coupler:') == len(boxes)
    for name in boxes:
        assert svg.count(f'id="coupler:{name}"') == 1 and svg.count(f'id="label:{name}"') == 1


def _extents(src):
    """Draw `src` on a figure; (the network, its node positions, the coupler boxes and
    every text's box but those inside a box, in pixels)."""
    from netsim.report.plotting import pyplot

    plt = pyplot()
    fig = plt.figure(figsize=(30, 6))
    ax = fig.add_axes((0, 0, 1, 1))
    net = load(src)
    pos = draw_network(ax, net, layout(net))
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    boxes = {p.get_gid(): p.get_window_extent(r) for p in ax.patches
             if (p.get_gid() or "").startswith("coupler:")}
    texts = [(t.get_text(), t.get_window_extent(r)) for t in ax.texts
             if not (t.get_gid() or "").startswith("coupler_text:") and t.get_text().strip()]
    plt.close(fig)
    return net, pos, boxes, texts


@pytest.mark.parametrize("src", [DCM, SPEAKER, PISTON, ARM])
def test_no_text_over_a_box(src):
    """No label, node name or net label covers a coupler's box (its own texts aside)."""
    _, _, boxes, texts = _extents(src)
    for gid, b in boxes.items():
        for s, t in texts:
            assert not b.overlaps(t), (gid, s)


def test_box_sits_between_its_ports_nodes():
    """The motor's box between m2 (port a, left) and rotor (port b, right); the gear's
    between rotor and load; all on one line, the electrical side first."""
    net = load(DCM)
    pos = layout(net)
    assert len({y for _, y in pos.values()}) == 1
    xs = [pos[n][0] for n in ("in", "m1", "m2", "rotor", "load")]
    assert xs == sorted(xs)
    from netsim.report.plotting import pyplot

    fig = pyplot().figure()
    ax = fig.add_axes((0, 0, 1, 1))
    draw_network(ax, net, pos)
    rect = {p.get_gid(): p for p in ax.patches if (p.get_gid() or "").startswith("coupler:")}
    m, g = rect["coupler:M"], rect["coupler:G"]
    assert pos["m2"][0] < m.get_x() and m.get_x() + m.get_width() < pos["rotor"][0]
    assert pos["rotor"][0] < g.get_x() and g.get_x() + g.get_width() < pos["load"][0]
    pyplot().close(fig)


def test_floating_port_in_line_with_a_net_label(tmp_path):
    """A rigid arm's port a lies in line between its two points; its port b leaves the
    box's bottom to a net label naming the pitch node (and a ground)."""
    (ln,) = links(load(ARM))
    assert ln.line == 0 and ln.edges() == [("front", "cg")]
    svg = svg_of(ARM, tmp_path)
    assert svg.count("pitch") >= 2            # the node's own name and the net label
    net, pos, _, texts = _extents(ARM)
    assert pos["front"][1] == pos["cg"][1]
    assert [s for s, _ in texts].count("pitch") == 2


def test_mutual_inductance_is_a_dashed_link(tmp_path):
    svg = svg_of(MUTUAL, tmp_path)
    assert svg.count('id="coupling:K1"') == 1 and 'id="label:K1"' in svg
    net = load(MUTUAL)
    assert label_of(net.elements["K1"]) == "K1  k = 0.9"


def test_controlled_sources_are_diamonds_with_their_control(tmp_path):
    net = load(SKYHOOK)
    f, e = net.elements["F"], net.elements["E"]
    assert label_of(f) == "F  2000 N*s/m \u00d7 v(body)"
    assert label_of(e) == "E  0.5 \u00d7 v(body)"
    for el, plain in ((f, kinds.THROUGH_SOURCE), (e, kinds.ACROSS_SOURCE)):
        lines, circles, _ = symbol(el, True)
        assert not circles and any(len(ln) == 5 and ln[0] == ln[-1] for ln in lines)  # a diamond
        assert symbol(el, True) != symbol(net.elements["Xr"], True)
    svg = svg_of(SKYHOOK, tmp_path)
    assert 'id="symbol:F"' in svg and 'id="label:F"' in svg
