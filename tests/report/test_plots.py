"""What a student hits in the first hour, in pictures: the file format follows the file's
suffix (item 13), axes carry SI prefixes, nothing is clipped, labels of a drawing do not
overlap, and `compare` warns when paired probes' units do not correspond (item 20).

Visual properties are measured on the figures as they are saved: every saved figure is
recorded (with the renderer that drew it) by wrapping Figure.savefig.
"""
from __future__ import annotations

import glob
import itertools
import os
from pathlib import Path

import pytest

import netsim
from netsim.cli.main import main
from netsim.errors import InputError

REPO = Path(__file__).resolve().parents[2]
RC = REPO / "netlists" / "examples" / "rc_step.yaml"
MECH = REPO / "netlists" / "rail2dof_mech.yaml"
ELEC = REPO / "netlists" / "rail2dof_elec.yaml"
MAGIC = {"png": b"\x89PNG\r\n\x1a\n", "pdf": b"%PDF-"}

ABSORBER = """\
netsim: 1
name: absorber
title: Den Hartog absorber on a damped primary mass
domain: translational
elements:
  M1: {type: mass, nodes: [main], m: 10 kg}
  K1: {type: spring, nodes: [main, ground], k: 40 kN/m}
  B1: {type: damper, nodes: [main, ground], b: 20 N*s/m}
  F:  {type: force_source, nodes: [ground, main],
       waveform: {shape: sine, amplitude: 10 N, frequency: 10 Hz}}
  Y:  {type: displacement_source, nodes: [ground, base], waveform: 1 mm}
  K3: {type: spring, nodes: [base, main], k: 1 kN/m}
  K2: {type: spring, nodes: [main, abs], k: 2 kN/m}
  B2: {type: damper, nodes: [main, abs], b: 5 N*s/m}
  M2: {type: mass, nodes: [abs], m: 0.5 kg}
analyses:
  transient: {stop: 50 ms, step: 1 ms}
probes: [x(main), x(abs), f(K2), a(main)]
"""

DEN_HARTOG = """\
netsim: 1
name: den_hartog
title: Den Hartog absorber
domain: translational
elements:
  M1: {type: mass, nodes: [main], m: 10 kg}
  K1: {type: spring, nodes: [main, ground], k: 40 kN/m}
  B1: {type: damper, nodes: [main, ground], b: 20 N*s/m}
  F:  {type: force_source, nodes: [ground, main],
       waveform: {shape: sine, amplitude: 10 N, frequency: 10 Hz}}
  K2: {type: spring, nodes: [main, abs], k: 2 kN/m}
  B2: {type: damper, nodes: [main, abs], b: 5 N*s/m}
  M2: {type: mass, nodes: [abs], m: 0.5 kg}
"""


def run(capsys, *argv):
    status = main([str(a) for a in argv])
    out = capsys.readouterr()
    return status, out.out, out.err


@pytest.fixture
def saved(monkeypatch):
    """Every figure saved during the test: a list of (figure, renderer)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    got = []
    orig = Figure.savefig

    def savefig(self, *args, **kwargs):
        orig(self, *args, **kwargs)
        self.canvas.draw()   # the Agg layout, whatever format was written
        got.append((self, self.canvas.get_renderer()))

    monkeypatch.setattr(Figure, "savefig", savefig)
    return got


def magic_ok(path: Path, fmt: str) -> bool:
    data = path.read_bytes()
    if fmt == "svg":
        return data.lstrip().startswith(b"<?xml") and b"<svg" in data[:2000]
    return data.startswith(MAGIC[fmt])


# ------------------------------------------------------------------ item 13: the suffix decides


@pytest.mark.parametrize("fmt", ["png", "pdf", "svg"])
def test_run_plot_format_follows_suffix(tmp_path, capsys, fmt):
    out = tmp_path / f"x.{fmt}"
    status, _, err = run(capsys, "run", RC, "--out", tmp_path, "--plot", out)
    assert status == 0, err
    assert magic_ok(out, fmt)


@pytest.mark.parametrize("fmt", ["pdf", "svg", "PNG"])
def test_draw_format_follows_suffix(tmp_path, capsys, fmt):
    out = tmp_path / f"h.{fmt}"
    status, _, err = run(capsys, "draw", ELEC, "-o", out)
    assert status == 0, err
    assert magic_ok(out, fmt.lower())


def test_compare_plot_format_follows_suffix(tmp_path):
    from netsim.analogies.compare import compare
    from netsim.report.compare_plot import plot_comparison

    net = netsim.load(str(RC))
    cmp = compare(net, net)
    path = plot_comparison(cmp, tmp_path / "c.svg")
    assert magic_ok(Path(path), "svg")


@pytest.mark.parametrize("argv", [("run", RC, "--plot", "{d}/x.jpg"), ("draw", RC, "-o", "{d}/h.gif"),
                                  ("run", RC, "--plot", "{d}/x.pdf.bak")])
def test_unknown_suffix_is_an_input_error(tmp_path, capsys, argv):
    argv = [str(a).format(d=tmp_path) for a in argv] + ["--out", str(tmp_path)]
    status, _, err = run(capsys, *argv)
    suffix = os.path.splitext(argv[3])[1]
    assert status == 2, err
    assert f"'{suffix}'" in err and ".png" in err and ".pdf" in err and ".svg" in err
    assert "Traceback" not in err and "internal error" not in err
    assert not os.path.exists(argv[3])
    assert not [p for p in os.listdir(tmp_path) if p.startswith(".netsim-")]   # no temporary left


def test_save_refuses_before_writing(tmp_path):
    from netsim.report.plotting import image_format, pyplot as _pyplot, save

    fig = _pyplot().figure()
    with pytest.raises(InputError) as exc:
        save(fig, tmp_path / "a.tiff")
    assert "'.tiff'" in exc.value.message
    assert not list(tmp_path.iterdir())
    assert image_format("a.Svg") == "svg" and image_format("noext") == "png"


# ------------------------------------------------------------------ item 20: time plots


def _inside(bbox, fig, tol=0.5) -> bool:
    f = fig.bbox
    return bbox.x0 >= f.x0 - tol and bbox.y0 >= f.y0 - tol and bbox.x1 <= f.x1 + tol and bbox.y1 <= f.y1 + tol


def _visible_ticklabels(ax, axis):
    lo, hi = sorted(ax.get_xlim() if axis == "x" else ax.get_ylim())
    ticks = ax.xaxis.get_major_ticks() if axis == "x" else ax.yaxis.get_major_ticks()
    return [t.label1 for t in ticks
            if t.label1.get_visible() and t.label1.get_text() and lo <= t.get_loc() <= hi]


def _check_layout(fig, r):
    """Every axes (labels, ticks, title) and the suptitle inside the figure; no two texts
    of one axes or of two axes overlapping."""
    texts = []
    for ax in fig.axes:
        assert _inside(ax.get_tightbbox(r), fig), (ax.get_ylabel(), ax.get_tightbbox(r), fig.bbox)
        for t in _visible_ticklabels(ax, "x") + _visible_ticklabels(ax, "y") + [ax.yaxis.label, ax.xaxis.label]:
            if t.get_text():
                texts.append((t.get_text(), t.get_window_extent(r)))
        texts += [(t.get_text(), t.get_window_extent(r)) for t in ax.texts if t.get_visible()]
    if fig._suptitle is not None:
        bb = fig._suptitle.get_window_extent(r)
        assert _inside(bb, fig)
        texts.append((fig._suptitle.get_text(), bb))
    bad = [(a[0], b[0]) for a, b in itertools.combinations(texts, 2) if a[1].overlaps(b[1])]
    assert not bad


def _transient_plot(path, tmp_path, saved):
    net = netsim.load(str(path))
    res = netsim.simulate(net)
    netsim.plot(res, tmp_path / "p.png")
    assert len(saved) == 1
    return net, res, saved[0]


def test_time_plot_has_si_prefixes(tmp_path, saved):
    from matplotlib.ticker import EngFormatter

    from netsim.report.plotting import pretty_unit

    assert pretty_unit("m/s^2") == "m/s²" and pretty_unit("N*s/m") == "N·s/m"
    _, res, (fig, r) = _transient_plot(RC, tmp_path, saved)
    axes = fig.axes
    assert len(axes) == len(res.probes)
    for ax, unit in zip(axes, res.units):
        fmt = ax.yaxis.get_major_formatter()
        assert isinstance(fmt, EngFormatter) and fmt.unit == pretty_unit(unit)   # V, A, V/s
    i_r1 = axes[res.probes.index("i(R1)")]
    labels = [t.get_text() for t in _visible_ticklabels(i_r1, "y")]
    assert any("mA" in s for s in labels), labels                  # 0 .. 5 mA, not 0.004 A
    assert "i(R1)" in i_r1.get_ylabel()
    xl = [t.get_text() for t in _visible_ticklabels(axes[-1], "x")]
    assert isinstance(axes[-1].xaxis.get_major_formatter(), EngFormatter)
    assert any("ms" in s for s in xl), xl                          # 0 .. 8 ms, not 0.008 s


TRANSIENT = [p for p in sorted(glob.glob(str(REPO / "netlists" / "**" / "*.yaml"), recursive=True))
             if "transient" in netsim.load(p).analyses]


@pytest.mark.parametrize("path", TRANSIENT, ids=[os.path.relpath(p, REPO) for p in TRANSIENT])
def test_time_plot_texts_inside_and_apart(tmp_path, saved, path):
    net = netsim.load(path)
    tr = net.analyses["transient"]
    tr.stop = min(tr.stop, 200 * tr.step)        # the layout, not the run, is tested
    res = netsim.simulate(net, tr)
    netsim.plot(res, tmp_path / "p.png")
    fig, r = saved[0]
    _check_layout(fig, r)


def test_long_probe_names_and_units_not_clipped(tmp_path, saved):
    """A y label much longer than the ticks (the RC example's `i(R1) [A]` was the first
    to be cut at the left edge) and a long title."""
    net = netsim.load(str(RC))
    res = netsim.simulate(net)
    res.title = "RC charging from a 5 V step at 1 ms, " * 4
    res.probes = [p.replace("(", "(long_long_name_") for p in res.probes]
    netsim.plot(res, tmp_path / "p.png")
    fig, r = saved[0]
    _check_layout(fig, r)


def test_compare_plot_prefixes_and_layout(tmp_path, saved):
    from matplotlib.ticker import EngFormatter

    from netsim.analogies.compare import compare
    from netsim.report.compare_plot import plot_comparison

    net = netsim.load(str(RC))
    cmp = compare(net, net)
    plot_comparison(cmp, tmp_path / "c.png", f"{net.title}\nvs {net.title}")
    fig, r = saved[0]
    _check_layout(fig, r)
    for ax in fig.axes:
        assert isinstance(ax.yaxis.get_major_formatter(), EngFormatter)
    assert isinstance(fig.axes[-1].xaxis.get_major_formatter(), EngFormatter)


# ------------------------------------------------------------------ item 20: drawings


def _drawing_boxes(net, saved, tmp_path, single=True):
    """Element labels, node names and symbol parts (lines, circles, signs) as display boxes."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle

    from netsim.report.draw import draw_file
    from netsim.report.draw_labels import label_of

    draw_file(net, str(tmp_path / "d.png"), with_source=not single)
    fig, r = saved[-1]
    labels = {label_of(el) for el in net.elements.values()}
    out = {"label": [], "node": [], "symbol": [], "all": []}
    for ax in fig.axes:
        for t in ax.texts:
            bb = t.get_window_extent(r)
            out["all"].append((t.get_text(), bb))
            if t.get_text() in labels:
                out["label"].append((t.get_text(), bb))
            elif t.get_text() in net.nodes:
                out["node"].append((t.get_text(), bb))
            else:
                out["symbol"].append((t.get_text(), bb))
        for ln in ax.lines:
            if isinstance(ln, Line2D) and ln.get_solid_joinstyle() == "miter":   # symbol strokes
                out["symbol"].append(("line", ln.get_window_extent(r)))
        for p in ax.patches:
            if isinstance(p, Circle):
                out["symbol"].append(("circle", p.get_window_extent(r)))
        if ax.title.get_text():
            out["all"].append((ax.title.get_text(), ax.title.get_window_extent(r)))
    return fig, out


def _check_drawing(net, saved, tmp_path, single=True):
    fig, b = _drawing_boxes(net, saved, tmp_path, single)
    texts = b["label"] + b["node"]
    bad = [(x[0], y[0]) for x, y in itertools.combinations(texts, 2) if x[1].overlaps(y[1])]
    assert not bad, "overlapping labels"
    bad = [(x[0], y[0]) for x in b["label"] for y in b["symbol"] if x[1].overlaps(y[1])]
    assert not bad, "labels over symbols"
    out = [t for t, bb in b["all"] if not _inside(bb, fig)]
    assert not out, "texts outside the figure"


@pytest.mark.parametrize("text", [DEN_HARTOG, ABSORBER], ids=["den_hartog", "absorber_on_a_base"])
def test_absorber_drawing_labels_apart(tmp_path, saved, text):
    """Four elements hang from one node to ground (a mass, a spring, a damper, a force
    source) and the absorber's spring-damper pair and mass from it too: no label over
    another, over a node name or over a symbol (K1's label ran into B1's dashpot, Y's
    into the x of its own displacement source)."""
    p = tmp_path / "absorber.yaml"
    p.write_text(text)
    _check_drawing(netsim.load(str(p)), saved, tmp_path)


DRAWN = sorted(glob.glob(str(REPO / "netlists" / "**" / "*.yaml"), recursive=True)
               + glob.glob(str(REPO / "tests" / "others" / "*.yaml")))


@pytest.mark.parametrize("path", DRAWN, ids=[os.path.relpath(p, REPO) for p in DRAWN])
def test_every_drawing_labels_apart(tmp_path, saved, path):
    _check_drawing(netsim.load(path), saved, tmp_path)


def test_drawing_beside_its_source_labels_apart(tmp_path, saved):
    _check_drawing(netsim.load(str(ELEC)), saved, tmp_path, single=False)


def test_impedance_dual_drawing_labels_apart(tmp_path, saved):
    from netsim.analogies.dual import build, write

    d = build(netsim.load(str(MECH)), "impedance", 100.0)
    p = tmp_path / "imp.yaml"
    p.write_text(write(d, str(p)))
    _check_drawing(netsim.load(str(p)), saved, tmp_path)


def test_general_layout_drawing_labels_apart(tmp_path, saved):
    """A network that is no chain (planar layout), with drops at several nodes."""
    net = netsim.loads("netsim: 1\nname: loop\ndomain: electrical\nelements:\n"
                       "  V: {type: voltage_source, nodes: [a, 0], waveform: 1 V}\n"
                       "  R1: {type: resistor, nodes: [a, b], R: 1 kohm}\n"
                       "  R2: {type: resistor, nodes: [b, c], R: 2.2 kohm}\n"
                       "  R3: {type: resistor, nodes: [c, a], R: 3.3 kohm}\n"
                       "  R4: {type: resistor, nodes: [c, d], R: 4.7 kohm}\n"
                       "  R5: {type: resistor, nodes: [d, b], R: 10 kohm}\n"
                       "  C1: {type: capacitor, nodes: [d, 0], C: 1 uF}\n"
                       "  C2: {type: capacitor, nodes: [b, 0], C: 10 nF}\n"
                       "  R6: {type: resistor, nodes: [b, 0], R: 100 kohm}\n")
    _check_drawing(net, saved, tmp_path)


# ------------------------------------------------------------------ item 20: compare's units


MECH_C1 = """\
netsim: 1
name: springs
domain: translational
elements:
  F:  {type: force_source, nodes: [ground, a], waveform: {shape: step, value: 1 N, at: 1 ms}}
  M:  {type: mass, nodes: [a], m: 1 kg}
  C1: {type: spring, nodes: [a, ground], k: 1 kN/m}
analyses:
  transient: {stop: 20 ms, step: 1 ms}
probes: [f(C1)]
"""

ELEC_C1 = """\
netsim: 1
name: circuit
domain: electrical
elements:
  V:  {type: voltage_source, nodes: [a, ground], waveform: 1 V}
  R:  {type: resistor, nodes: [a, b], R: 1 kohm}
  C1: {type: capacitor, nodes: [b, ground], C: 1 uF}
analyses:
  transient: {stop: 20 ms, step: 1 ms}
probes: [i(C1)]
"""


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return netsim.load(str(p))


def test_compare_warns_when_units_differ_by_name(tmp_path):
    from netsim.analogies.compare import compare

    a, b = _write(tmp_path, "springs.yaml", MECH_C1), _write(tmp_path, "circuit.yaml", ELEC_C1)
    cmp = compare(a, b)
    assert [p.a for p in cmp.pairs] == ["f(C1)"]          # paired by name with i(C1) of B
    assert len(cmp.unit_warnings) == 1
    w = cmp.unit_warnings[0]
    assert "f(C1) [N] of springs" in w and "[A] of circuit" in w and "analog_of" in w
    same = compare(a, a)
    assert same.unit_warnings == []


def test_compare_analogs_pair_without_unit_warnings(tmp_path):
    """The paper's mobility analog (scale with units: m/s per V, N per A) and both
    generated duals correspond: no warning, in either order."""
    from netsim.analogies.pair_units import plan_units
    from netsim.analogies.dual import build, write

    mech, elec = netsim.load(str(MECH)), netsim.load(str(ELEC))
    assert plan_units(mech, elec) == [] and plan_units(elec, mech) == []
    for analogy in ("mobility", "impedance"):
        d = build(mech, analogy, 100.0)
        p = tmp_path / f"{analogy}.yaml"
        p.write_text(write(d, str(p)))
        assert plan_units(mech, netsim.load(str(p))) == [], analogy


def test_compare_unit_warnings_with_analog_of(tmp_path):
    """With analog_of, a map entry that pairs a displacement with a voltage (the scale
    says m/s per V) or a force with a voltage does not correspond; a bare-number scale
    stands for the analogy's units (mobility: m/s <-> V, N <-> A)."""
    from netsim.analogies.pair_units import plan_units

    mech = netsim.load(str(MECH))
    text = ELEC.read_text().replace("analog_of: rail2dof_mech.yaml", f"analog_of: {MECH}")
    bad = text.replace("map:                         # this netlist's names -> rail2dof_mech's",
                       "map:\n  x(n_body): v(body)\n  v(n_bogie): f(K1)")
    ws = plan_units(mech, _write(tmp_path, "bad.yaml", bad))
    assert len(ws) == 2, ws
    assert any("v(body)" in w and "x(n_body)" in w and "[m/s]" in w and "[V*s]" in w for w in ws), ws
    assert any("f(K1)" in w and "v(n_bogie)" in w for w in ws), ws
    bare = text.replace("scale: {across: 1 m/V/s, through: 100 N/A}", "scale: {across: 1, through: 100}")
    assert plan_units(mech, _write(tmp_path, "bare.yaml", bare)) == []
    none = text.replace("scale: {across: 1 m/V/s, through: 100 N/A}", "")
    assert plan_units(mech, _write(tmp_path, "none.yaml", none)) == []
    wrong = text.replace("through: 100 N/A", "through: 100 N/V")
    ws = plan_units(mech, _write(tmp_path, "wrong.yaml", wrong))
    assert ws and all("scale" in w and "through" in w for w in ws), ws
