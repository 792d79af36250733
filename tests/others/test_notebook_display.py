"""The rich display of netsim's objects in Jupyter (`netsim.notebook`), form by form.

Each form is read back by an independent reader, not by netsim: the SVG by the standard
library's XML parser, the HTML tables by `html.parser`, G(s) in LaTeX by a small parser of
``\\frac{..}{..}`` and its polynomial terms written here (the symbolic one by sympy's
`parse_expr`). References: the result's own samples (RMS = sqrt(mean(v²)) by numpy, to the
6 significant digits the table prints: half a unit of the 6th digit, 5e-6 relative at most), the transfer function's coefficients
(to the 10 significant digits the LaTeX prints: 5e-10 relative), the comparison's pairs.
The registration is tested on IPython's own `DisplayFormatter` and, for `import netsim`
under a running shell, on an `InteractiveShell` in a subprocess.
"""
from __future__ import annotations

import base64
import json
import re
import subprocess
import sys
import textwrap
import types
import xml.etree.ElementTree as ET
from html.parser import HTMLParser

import numpy as np
import pytest

import netsim
from netsim import notebook
from netsim.analysis.transfer import TransferFunction, transfer_function
from netsim.compare import compare
from conftest import NETLISTS, netsim_env

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def mech():
    return netsim.load(NETLISTS / "rail2dof_mech.yaml")


@pytest.fixture(scope="module")
def res(mech):
    return netsim.simulate(mech)


@pytest.fixture(scope="module")
def tf(mech):
    return transfer_function(mech, output="v(body)")


class Tables(HTMLParser):
    """Every <table> of an HTML text as a list of rows (lists of cell texts), and the
    data URLs of its <img> tags."""

    def __init__(self, text):
        super().__init__()
        self.tables, self.images, self._row, self._cell = [], [], None, None
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.tables.append([])
        elif tag == "tr":
            self._row = []
        elif tag in ("td", "th"):
            self._cell = ""
        elif tag == "img":
            self.images.append(dict(attrs)["src"])

    def handle_endtag(self, tag):
        if tag in ("td", "th"):
            self._row.append(self._cell)
            self._cell = None
        elif tag == "tr":
            self.tables[-1].append(self._row)

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


def _png_of(data_url: str) -> bytes:
    head, data = data_url.split(",", 1)
    assert head == "data:image/png;base64"
    return base64.b64decode(data)


# ------------------------------------------------------------------ Network: SVG

@pytest.mark.parametrize("name", ["rail2dof_mech.yaml", "rail2dof_elec.yaml"])
def test_a_network_is_drawn_as_svg_with_its_element_and_node_names(name):
    net = netsim.load(NETLISTS / name)
    svg = notebook.network_svg(net)
    root = ET.fromstring(svg)                       # well-formed XML, the <svg> element first
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    ids = {e.get("id") for e in root.iter() if e.get("id")}
    assert {f"label:{n}" for n in net.elements} <= ids
    assert {f"node:{n}" for n in net.nodes} <= ids
    assert "Network" in notebook.network_text(net) and str(len(net.elements)) in notebook.network_text(net)


def test_a_network_too_large_to_read_is_not_drawn(mech, monkeypatch):
    monkeypatch.setattr(notebook, "MAX_DRAWN", len(mech.elements) - 1)
    assert notebook.network_svg(mech) is None


# ------------------------------------------------------------------ TransientResult: HTML, PNG

def test_a_result_shows_the_run_table_with_its_rms_and_the_plot(res):
    page = Tables(notebook.result_html(res))
    (table,) = page.tables
    assert table[0] == ["probe", "unit", "RMS", "min", "max", "mean"]
    assert [r[0] for r in table[1:]] == res.probes
    for row, probe, unit in zip(table[1:], res.probes, res.units):
        v = res[probe]
        ref = [np.sqrt(np.mean(v ** 2)), v.min(), v.max(), v.mean()]   # numpy, not stats()
        assert row[1] == unit
        for text, r in zip(row[2:], ref):
            assert float(text) == pytest.approx(r, rel=5e-6, abs=1e-300), (probe, text, r)
    (img,) = page.images
    assert _png_of(img).startswith(PNG_MAGIC)
    assert notebook.result_png(res).startswith(PNG_MAGIC)
    plain = notebook.result_text(res)
    assert res.table() in plain and "array(" not in plain


def test_a_result_of_many_probes_lists_them_all_and_plots_the_first(res, monkeypatch):
    monkeypatch.setattr(notebook, "MAX_PLOTTED", 3)
    assert notebook._plotted(res).probes == res.probes[:3]
    page = Tables(notebook.result_html(res))
    assert len(page.tables[0]) == len(res.probes) + 1 and len(page.images) == 1


# ------------------------------------------------------------------ TransferFunction: LaTeX

def _braced(text: str, i: int) -> tuple:
    """The content of the {...} group starting at text[i] and the index after it."""
    assert text[i] == "{", text[i:]
    depth = 0
    for j in range(i, len(text)):
        depth += {"{": 1, "}": -1}.get(text[j], 0)
        if depth == 0:
            return text[i + 1:j], j + 1
    raise AssertionError(f"unbalanced braces: {text}")


def _frac(text: str, start: int) -> tuple:
    """(numerator, denominator, end) of the \\frac at text[start]."""
    assert text.startswith("\\frac", start), text[start:]
    num, i = _braced(text, start + 5)
    den, i = _braced(text, i)
    return num, den, i


def _poly(text: str) -> np.ndarray:
    """Coefficients (highest power first) of a LaTeX polynomial ``5.5\\,s^{2} - 3\\,s + 1``."""
    terms = re.findall(r"(^-?|[+-] )(?:([0-9.]+(?: \\times 10\^\{-?\d+\})?)(?:\\,)?)?(s(?:\^\{(\d+)\})?)?(?= [+-] |$)", text)
    coef = {}
    for sign, number, power, exp in terms:
        if not number and not power:
            continue
        m = re.fullmatch(r"([0-9.]+)(?: \\times 10\^\{(-?\d+)\})?", number) if number else None
        value = (float(m.group(1)) * 10.0 ** int(m.group(2) or 0)) if m else 1.0
        k = int(exp) if exp else (1 if power else 0)
        coef[k] = -value if sign.strip() == "-" else value
    assert coef, f"no terms in {text!r}"
    out = np.zeros(max(coef) + 1)
    for k, v in coef.items():
        out[-1 - k] = v
    return out


def _g_of_s(latex: str) -> tuple:
    """(output, input, num, den) of ``$$G(s) = \\frac{OUT}{IN} = \\frac{num}{den}$$``."""
    m = re.fullmatch(r"\$\$G\(s\) = (.*)\$\$", latex)
    assert m, latex
    body = m.group(1)
    out, inp, i = _frac(body, 0)
    assert body[i:i + 3] == " = ", body
    num, den, j = _frac(body, i + 3)
    assert j == len(body), body[j:]
    return out, inp, num, den


def test_a_transfer_function_shows_g_of_s_in_latex(tf):
    out, inp, num, den = _g_of_s(notebook.tf_latex(tf))
    assert (out, inp) == ("\\mathrm{v(body)}", "\\mathrm{v(rail)}")
    assert _poly(num) == pytest.approx(tf.num, rel=5e-10)
    assert _poly(den) == pytest.approx(tf.den, rel=5e-10)


def test_the_latex_of_signs_powers_of_ten_and_unit_coefficients():
    g = TransferFunction(num=[-2, 0, 2.5e-7], den=[4, 1, 0])     # made monic: /4
    out, inp, num, den = _g_of_s(notebook.tf_latex(g))
    assert (out, inp) == ("\\mathrm{y}", "\\mathrm{u}")
    assert "\\times 10^{-8}" in num
    assert _poly(num) == pytest.approx([-0.5, 0, 6.25e-8], rel=1e-12)
    assert _poly(den) == pytest.approx([1, 0.25, 0], rel=1e-12)


def test_a_transfer_function_html_has_mathjax_roots_and_the_bode_plot(tf):
    text = notebook.tf_html(tf)
    assert notebook.tf_latex(tf) in text
    page = Tables(text)
    rows = dict((r[0], r[1]) for r in page.tables[0][1:])
    poles = [float(x) for x in rows["poles [1/s]"].split(", ")]
    assert poles == pytest.approx(tf.poles.real, rel=5e-5)     # 5 significant digits
    assert rows["zeros [1/s]"] == f"{tf.zeros[0].real:.5g} (×2)"
    (img,) = page.images
    assert _png_of(img).startswith(PNG_MAGIC) and notebook.tf_png(tf).startswith(PNG_MAGIC)


def test_the_symbolic_g_of_s_is_the_papers_eq_22(mech):
    """The LaTeX read back into sympy equals eq. (22) typed in from the paper."""
    sp = pytest.importorskip("sympy")
    from sympy.parsing.sympy_parser import implicit_multiplication, parse_expr, standard_transformations

    from netsim.analysis.symbolic import symbolic_transfer_function

    st = symbolic_transfer_function(mech, output="v(body)")
    _out, _inp, num, den = _g_of_s(notebook.symbolic_latex(st))

    m1, m2, b1, b2, k1, k2, s = sp.symbols("m1 m2 b1 b2 k1 k2 s")
    names = {str(x): x for x in (m1, m2, b1, b2, k1, k2, s)}

    def read(tex):
        tex = tex.replace("\\left(", "(").replace("\\right)", ")").replace("\\,", " ")
        tex = re.sub(r"_\{(\d+)\}", r"\1", tex)
        tex = re.sub(r"\^\{(\d+)\}", r"**\1", tex)
        return parse_expr(tex, local_dict=names,
                          transformations=standard_transformations + (implicit_multiplication,))

    A, B, C = m2 * b1 + m1 * b1 + m1 * b2, m2 * k1 + b1 * b2 + m1 * k1 + m1 * k2, b2 * k1 + b1 * k2
    assert sp.expand(read(num) - (b1 * b2 * s**2 + C * s + k1 * k2)) == 0
    assert sp.expand(read(den) - (m1 * m2 * s**4 + A * s**3 + B * s**2 + C * s + k1 * k2)) == 0


# ------------------------------------------------------------------ Comparison: HTML

@pytest.mark.parametrize("other, all_ok", [("rail2dof_elec.yaml", True), ("rail2dof_elec_built.yaml", False)])
def test_a_comparison_has_a_row_per_pair_with_its_verdict(mech, other, all_ok, monkeypatch):
    monkeypatch.setattr(notebook, "MAX_PLOTTED", 2)        # the table lists every pair
    cmp = compare(mech, netsim.load(NETLISTS / other))
    page = Tables(notebook.comparison_html(cmp))
    (table,) = page.tables
    assert table[0] == ["pair", "RMS A", "RMS B scaled", "max |A−B|", "rel diff", "ok"]
    assert len(table) == len(cmp.pairs) + 1
    for row, p in zip(table[1:], cmp.pairs):
        assert row[0] == f"{p.a} ↔ {p.b}"
        assert float(row[1]) == pytest.approx(p.rms_a, rel=5e-6)
        assert float(row[2]) == pytest.approx(p.rms_b, rel=5e-6)
        assert row[5] == ("ok" if p.ok else "NO")
    assert all(r[5] == "ok" for r in table[1:]) is all_ok
    (img,) = page.images
    assert _png_of(img).startswith(PNG_MAGIC)
    assert cmp.table() in notebook.comparison_text(cmp)


# ------------------------------------------------------------------ registration

def _shell():
    pytest.importorskip("IPython", reason="IPython is not installed (pip install 'netsim[test]')")
    from IPython.core.formatters import DisplayFormatter

    return types.SimpleNamespace(display_formatter=DisplayFormatter())


def test_the_extension_registers_every_form_and_unloads_them(mech, res, tf, monkeypatch):
    monkeypatch.setattr(notebook, "MAX_PLOTTED", 2)
    ip = _shell()
    before, _ = ip.display_formatter.format(res)
    assert set(before) == {"text/plain"}
    notebook.load_ipython_extension(ip)
    shown = {name: ip.display_formatter.format(obj)[0] for name, obj in
             (("net", mech), ("res", res), ("tf", tf))}
    assert set(shown["net"]) == {"text/plain", "image/svg+xml"}
    assert set(shown["res"]) == {"text/plain", "text/html", "image/png"}
    assert set(shown["tf"]) == {"text/plain", "text/html", "image/png", "text/latex"}
    assert shown["res"]["text/plain"] == notebook.result_text(res)
    assert shown["tf"]["text/latex"] == notebook.tf_latex(tf)
    html_png = _png_of(Tables(shown["res"]["text/html"]).images[0])
    assert shown["res"]["image/png"] == html_png          # drawn once, for both forms
    notebook.unload_ipython_extension(ip)
    assert set(ip.display_formatter.format(res)[0]) == {"text/plain"}


def test_a_form_that_cannot_be_made_is_left_out_and_a_bug_is_raised():
    def bad_input(obj):
        raise netsim.InputError("cannot draw")

    def bug(obj):
        raise ValueError("a bug")

    assert notebook._guarded(bad_input, plots=False)(None) is None
    with pytest.raises(ValueError):
        notebook._guarded(bug, plots=False)(None)


def test_plotting_keeps_the_sessions_matplotlib_backend(res):
    """netsim's plots switch matplotlib to Agg; a form restores the backend it found."""
    import matplotlib

    old = matplotlib.get_backend()
    matplotlib.use("svg")
    try:
        png = notebook._guarded(notebook.result_png, plots=True)(res)
        assert png.startswith(PNG_MAGIC)
        assert matplotlib.get_backend() == "svg"
    finally:
        matplotlib.use(old)


def test_import_netsim_under_a_running_shell_registers_the_display():
    """`import netsim` with IPython loaded but no shell running registers nothing and loads
    none of the heavy libraries; ``%load_ext netsim.notebook`` registers the forms and
    ``%unload_ext`` removes them; `import netsim` under a running shell registers them."""
    pytest.importorskip("IPython", reason="IPython is not installed (pip install 'netsim[test]')")
    code = textwrap.dedent(f"""
        import json, sys
        import IPython
        import netsim
        light = [m for m in ("numpy", "matplotlib", "scipy", "sympy") if m in sys.modules]
        from IPython.core.interactiveshell import InteractiveShell
        ip = InteractiveShell.instance()
        net = netsim.load({str(NETLISTS / 'rail2dof_mech.yaml')!r})
        forms = lambda: sorted(ip.display_formatter.format(net)[0])
        seen = [forms()]
        ip.run_line_magic("load_ext", "netsim.notebook")
        seen.append(forms())
        ip.run_line_magic("unload_ext", "netsim.notebook")
        seen.append(forms())
        ip.run_cell("import importlib, netsim; importlib.reload(netsim)")
        seen.append(forms())
        print(json.dumps([light, seen, ip.display_formatter.format(net)[0]["image/svg+xml"][:4]]))
    """)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env=netsim_env(), timeout=120)
    assert p.returncode == 0, p.stderr
    light, seen, head = json.loads(p.stdout.splitlines()[-1])
    assert light == []
    plain, rich = ["text/plain"], ["image/svg+xml", "text/plain"]
    assert seen == [plain, rich, plain, rich] and head == "<svg"
