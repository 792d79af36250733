"""netsim.read.yamlpos: the fast and the full reader against the reader they replace.

Reference: tests/data/yamlpos_reference.py, netsim's earlier reader (PyYAML's C composer, then
a tree walk keeping every mark). For every document, the new readers must give the same
values, the same position of every mapping, key, value and item, or the same error at the
same FILE:LINE:COL. The documents: every YAML file of the project, a list of tricky
cases (each YAML feature the fast reader declines, and each it takes), and hypothesis'
random mutations of those (derandomized: the same examples every run).

Intended differences: a character YAML does not allow is reported at its own line and
column on one line (the reference: 1:1 and a character position); and a recursive alias (`a: &x [*x]`) made the old reader recurse
until Python gave up (a traceback); now it is an input error at the alias.
"""
from __future__ import annotations

import copy
import glob
import importlib.util
import math
import pickle
import re
from pathlib import Path

import pytest

from netsim.read import yamlpos as yp
from netsim.errors import InputError

REPO = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("yamlpos_reference",
                                               REPO / "tests" / "data" / "yamlpos_reference.py")
ref = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ref)

FILES = sorted(glob.glob(str(REPO / "netlists" / "**" / "*.yaml"), recursive=True)
               + glob.glob(str(REPO / "tests" / "others" / "*.yaml"))
               + glob.glob(str(REPO / "components" / "**" / "*.yaml"), recursive=True))


def canon(o):
    """A value with every position in it, as nested tuples (NaN made comparable)."""
    if isinstance(o, dict):
        return ("M", tuple(o.pos), tuple((scalar(k), tuple(o.where_key(k)), tuple(o.where(k)),
                                          canon(v)) for k, v in o.items()))
    if isinstance(o, list):
        return ("L", tuple(o.pos), tuple((tuple(o.where(i)), canon(v)) for i, v in enumerate(o)))
    return scalar(o)


def scalar(o):
    if isinstance(o, float) and math.isnan(o):
        return ("nan",)
    return (type(o).__name__, o)


def outcome(load, text):
    try:
        return ("ok", canon(load(text, "f.yaml")))
    except InputError as exc:
        return ("error", exc.lines())
    except RecursionError:
        return ("recursion",)


_READER_ERROR = re.compile(r'^f\.yaml:1:1: error: (YAML syntax: unacceptable character #x[0-9a-f]+: .*)'
                           r'\\n  in "<unicode string>", position (\d+)$')


def reference(text):
    """The reference's outcome, but for the second intended difference: a character YAML does
    not allow is reported at its line and column, on one line (the reference said 1:1 and
    added a second line with a character position)."""
    want = outcome(ref.load_text, text)
    m = want[0] == "error" and _READER_ERROR.match(want[1][0])
    if not m:
        return want
    index = len(text.encode("utf-8")[:int(m.group(2))].decode("utf-8"))
    line, col = yp.line_col(text, index)
    return ("error", [f"f.yaml:{line}:{col}: error: {m.group(1)}"
                      " (write it as an escape in a double-quoted string, or delete it)"])


def same(text):
    """The reference's outcome, the full reader's and the fast reader's (if it takes it)."""
    want = reference(text)
    got = outcome(yp.load_text, text)
    assert got == want, text
    if text.strip():
        assert outcome(yp._stream, text) == want, text
    doc = yp._fast(text, "f.yaml")
    if doc is not yp._GIVE_UP:
        assert want[0] == "ok" and ("ok", canon(doc)) == want, text
    return doc is not yp._GIVE_UP


CASES = [
    # an empty flow mapping in a run of key lines (the fast reader once lost y)
    "b:\n  x: {}\n  y: {}\n  z: {s: 6}\n", "b:\n  x: {a: 1}\n  y: {}\n  z: {s: 6}\n",
    # block structure
    "a: 1\nb:\n  c: 2\n  d: [1, 2]\ne:\n- x\n- y\nf: 3\n",
    "a:\n  - 1\n  - {b: 2}\n  -\n  - [3]\nz: 0\n",
    "p:\n  x: 1\n  y:\n    z: {a: [1, 2,], b: {}}\n    w: []\n  v: 5\nq: 1\n",
    "a:\n  b: {c: d}\n  e: {f: g}\n  h:\n    i: {j: k}\n    l: {m: n}\n  o: {p: q}\n",
    "e:\n  a: 1\n  b:\n  c: 2\n", "e:\n  a: 1\n  b:   \n  c: 2\n", "e:\n  a: 1\n  b:\n",
    "e:\n  a: 1\n  b:\nf: 2\n", "probes:\n- v(a)\n- x(a,b)\nz: 1\n", "probes:\n  - v(a)\n  - x(a,b)\n",
    "e:\n  - [a, b]\n  - {c: d}\n  - 'q'\n  - \"r\"\n  - plain text, with comma\n",
    "a: 1\n  b: 2\n", "a:\n b: 1\n  c: 2\n", "a: {b: 1}\n  c: 2\n", "- a\n- b\n", "  a: 1\n  b: 2\n",
    "a: x\n\n\n", "a: x", "a:", "# only\n# comments\n", "", "\n\n", "---\n", "a: 1\n...\n",
    # flow collections, continued lines, comments
    "a: {b: 1, c: [x, y],\n     d: e}\nf: 1\n", "a: {b: 1, c: [x, y],  # comment\n     d: e}\nf: 1\n",
    "a: {b: 1, c: [x, y],\n\n     d: e}\n", "a: {b: 1, c: [x,\n  y], d: {e: f}}\n",
    "a: {b: 1,\n c: 2}", "a: {b: c,\nd: e}\n", "a: [\n  1, 2\n  ]\n", "a: {b: c,\n  # c\n  d: e}\n",
    "a: [ ]\nb: { }\nc: [ , ]\n", "a: [a,b,c]\nb: {a:1}\nc: {a: 1,b: 2}\n",
    "a: [a ,b]\nb: {c: d ,e: f}\n", "a:  {b: c}\nd:   [e]\n", "a: {x : 1}\nb : 2\n",
    "a: b  #c\nd: 'e'   # f\ng: [h]# i\n", "a: [h] # i\nb: [j]  #\n", "a: {b: c}   \n",
    "a: {b: c} x\n", "a: [b, c]]\n", "a: {b: [c, d}, e: f}\n", "a: {b: c, d}\n", "a: [b: c]\n",
    # elements as netlists write them, and lines that only look like them
    "e:\n  K1: {type: spring, nodes: [a, b], k: 1}\n  M1: {type: mass, nodes: [a], m: 1}\n\n"
    "  K2: {type: spring, nodes: [a, ], k: 1}\n  K3: {type: spring, nodes: [], k: 1}\n"
    "  K4: {type: spring, nodes: [ a , b ], k:  1 }\n",
    "e:\n  K1: {type: spring, nodes: [a, b], k: 1}\n  # comment\n  K2: {type: spring, nodes: [a, b],"
    " k: 400 N/m}\n  K3: {type: spring, nodes: [a, b], k: 8 µF}\n  K4: {type: spring, nodes: [\"a\","
    " 'b'], k: 1}\n",
    "e:\n  K1: {type: spring, nodes: [a-, b], k: 1}\n  K2: {type: spring, nodes: [a, b], k: -1}\n"
    "  K3: {type: spring, nodes: [a, b], k: 2*x}\n  K4: {type: spring, nodes: [a, b], k: *x}\n",
    "e:\n  K1: {type: spring, nodes: [a, b], k: 1}\n   K2: {type: spring, nodes: [a, b], k: 1}\n",
    "e:\n  K1: {type: spring, nodes: [a, b], k: 1}\n K2: {type: spring, nodes: [a, b], k: 1}\n",
    "e:\n  K 1: {type: spring, nodes: [a, b], k: 1}\n  K2 : {type: spring, nodes: [a, b], k: 1}\n",
    "e:\n  K1: {type: spring, nodes: [a, b], k: 1}\n  K2: {type: spring, nodes: [a, b] k: 1}\n",
    "e:\n  K1: {type: spring, nodes: [a, b], k: 1}\n  K2: {type: spring, nodes: [a b], k: 1}\n"
    "  K3: {type: spring, nodes: [a, b], k}\n",
    "e:\n  K1: {type: spring, nodes: [a, b], k: 1}\n  K2: {type: spring, nodes: [a, b], k: 1, }\n"
    "  K3: {type: spring, nodes: [a, b], k: ~}\n"
    "  K4: {type: null, nodes: [.5, 0x1f], k: .inf, x: .nan, y: 0o17, z: +1}\n",
    "e:\n  K1: {type: spring, nodes: [a, b], k: {x: [1, 2], y: 3}}\n"
    "  K2: {type: spring, nodes: [[a], {b: c}], k: 1}\n",
    "e:\n  K1: {a: 1, b: 2, a: 3}\n  K2: {a: 1, b: 2, c: 3}\n",
    "e:\n  K1: {type: spring, nodes: [a, b], k: 1}\n  K2: {type: spring, nodes: [a, b], k: 1}\n"
    "  K1: {type: spring, nodes: [a, b], k: 1}\n",
    "e:\n  K1: {type: spring, nodes: [a, b], k: 1}\n  1: {type: spring, nodes: [a, b], k: 1}\n"
    "  true: {type: spring, nodes: [a, b], k: 1}\n",
    "e:\n  K1: {type: spring, nodes: [a, b], k: 1}\n  K2: {type: spring, nodes: [a, b], k: 1}\n  - x\n",
    "e:\n- K1: {type: spring}\n",
    "e:\n  " + "x" * 1100 + ": 1\n", "e:\n  a: {" + "x" * 1100 + ": 1}\n",
    "e:\n  a: {b: " + "x" * 1100 + "}\n",
    # scalars
    "title: mass-spring-damper chain, 100 sections\n", "title: it's a [test] {x}\n",
    "a: [v(a), \"v(a,b)\"]\n", "a: \"x # y\"\nb: 'p: q'\n", "a: 'x''y'\n", "a: \"x\\ty\"\n",
    "~: 1\nnull: 2\n", "a: 1\n~: 2\n", "1: 1\n1.0: 2\n", ".nan: 1\n.nan: 2\n", "-1: x\n-a: y\n",
    "a: -\n", "a: - b\n", "a: [-]\n", "a: [- b]\n", "a: [-b, --c]\n", "a: {-: b}\n", "a: b:\n",
    "a: :b\n", "a: b:c\n", "a: [b:c]\n", "a: {b:c}\n", "a: {b: c:d}\n", "a:b\n", "a: ? b\n",
    "a: b?c\n", "a: [b?, c]\n", "a: 1e-9\nb: 1E3\nc: .5\nd: 1_000\ne: 0b11\nf: TRUE\ng: yes\n",
    "a: {b: 1.0, c: -0.0, d: 1e400, e: -.INF, f: 0o8, g: 0x, h: +.5e-3}\n",
    # what only the full reader reads, or rejects
    "a: {b: c}\n---\nd: 1\n", "%YAML 1.2\n---\na: 1\n", "a: !!int 3\nb: ! 4\nc: !x 5\n",
    "a: &x 3\nb: *x\n", "a: &x [1, {b: 2}]\nc: *x\nd: [*x, *x]\n", "a: |\n  text\n", "? a\n: b\n",
    "a: {? b : c}\n", "a:\tb\n", "a: b\r\nc: d\r\n", "\ufeffa: b\n", "a: b\u2028c: d\n",
    "a: b\x85c\n", "a: b\x00\n", "a: *y\n", "a: &x [1]\nb: &x 2\n", "? [a]\n: 1\n", "a: 1\na: 2\n",
    "{a: 1, a: 2}", "a: 1\n--- [\n", "a: &x [1, 2]\nb: &y [*x, *x, *x]\nc: [*y, *y]\n", "]",
    "a: [1, 2\n", "a: {b: 1, b: 2, c: *z}\n", "a: {b: 1, b: 2}\nc: [\n", "[1, 2]\n",
    "a: &a [x,x,x,x,x,x,x,x,x,x]\nb: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a]\n"
    "c: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b]\nd: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c]\n"
    "e: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d]\nf: &f [*e,*e,*e,*e,*e,*e,*e,*e,*e,*e]\n",
]


@pytest.mark.parametrize("path", FILES, ids=[str(Path(p).relative_to(REPO)) for p in FILES])
def test_project_files(path):
    text = Path(path).read_text(encoding="utf-8")
    same(text)
    same(text.replace("\n", "\r\n"))         # CR LF line breaks


@pytest.mark.parametrize("i", range(len(CASES)))
def test_cases(i):
    same(CASES[i])


def test_netlists_take_the_fast_reader():
    """The example netlists (and most of the project's YAML) are in the fast subset."""
    fast = [p for p in FILES if yp._fast(Path(p).read_text(encoding="utf-8"), p) is not yp._GIVE_UP]
    assert len(fast) >= len(FILES) - 3
    assert str(REPO / "netlists" / "rail2dof_mech.yaml") in fast


def _chain(n, extra=""):
    lines = ["netsim: 1", "name: chain", "domain: translational", "elements:",
             "  V1: {type: velocity_source, nodes: [base, ground], waveform: {shape: sine,"
             " amplitude: 1.0, frequency: 5.0}}"]
    prev = "base"
    for k in range(1, n + 1):
        lines += [f"  K{k}: {{type: spring, nodes: [{prev}, m{k}], k: 100000000.0}}",
                  f"  B{k}: {{type: damper, nodes: [{prev}, m{k}], b: 5000.0}}",
                  f"  M{k}: {{type: mass, nodes: [m{k}], m: 1.0}}"]
        prev = f"m{k}"
    return "\n".join(lines) + "\n" + extra + "analyses:\n  transient: {stop: 1.0, step: 0.0001}\n" \
        "probes: [v(m1)]\n"


def test_a_long_chain_in_columns():
    """Thousands of element lines (built a chunk of lines at a time, in columns), with a few
    that only look like the others, a comment and a blank line among them."""
    text = _chain(3000)
    lines = text.split("\n")
    row = {line.split(":")[0].strip(): i for i, line in enumerate(lines)}
    lines[row["K33"]] = "  K33: {type: spring, nodes: [m32, m33], k: 400 N/m}   # a unit, a comment"
    lines[row["K66"]] = "  K66: {type: spring, nodes: [m65 , m66], k: -1e-3}"
    lines[row["B99"]] = ""
    lines[row["K133"]] = "  K133: {type: spring, nodes: [m132, \"m133\"], k: 1}"
    lines[row["K1666"]] = "  K1666: {type: spring, nodes: [m1665, m1666], k: 1, k2: x}"
    text = "\n".join(lines)
    assert same(text)
    doc = yp.load_text(text, "c.yaml")
    els = doc["elements"]
    assert len(els) == 9000
    assert els["K33"]["k"] == "400 N/m" and els["K66"]["nodes"] == ["m65", "m66"]
    assert els["K1666"]["k2"] == "x" and "B99" not in els
    assert els.where_key("M3000") == ("c.yaml", row["M3000"] + 1, 3)
    assert els["B2999"].where("b") == ("c.yaml", row["B2999"] + 1,
                                       lines[row["B2999"]].index("5000.0") + 1)
    assert els["M7"]["nodes"].where(0) == ("c.yaml", row["M7"] + 1, lines[row["M7"]].index("m7]") + 1)


def test_repeated_key_in_a_long_run():
    text = _chain(3000).replace("  B2500: {type: damper", "  B2499: {type: damper")
    assert not same(text)
    with pytest.raises(InputError, match="duplicate key 'B2499'"):
        yp.load_text(text, "c.yaml")


def test_recursive_alias_is_an_input_error():
    with pytest.raises(InputError) as exc:
        yp.load_text("a: &x [1, *x]\n", "r.yaml")
    assert exc.value.lines() == ["r.yaml:1:11: error: YAML alias '*x' refers to a node that"
                                 " contains it (a recursive alias)"]


def test_copies_and_pickles_keep_positions():
    doc = yp.load_text(_chain(5), "c.yaml")
    for other in (copy.copy(doc), copy.deepcopy(doc), pickle.loads(pickle.dumps(doc))):
        assert canon(other) == canon(doc)
    fresh = yp.LMap(a=1)
    assert fresh.pos == ("<string>", 1, 1) and fresh.where("a") == fresh.pos
    fresh.pos = yp.Pos("x.yaml", 3, 4)
    assert fresh.where_key("a") == ("x.yaml", 3, 4) and fresh.mark == (2, 3)
    assert yp.LList([1]).where(0) == ("<string>", 1, 1)


# ---------------------------------------------------------------- random mutations

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

SEEDS = [Path(p).read_text(encoding="utf-8") for p in FILES] + [_chain(4)] + CASES[:40]
JUNK = ["&a", "*a", "{", "}", "[", "]", ":", "- ", "#", "'", '"', "!!str", "µ", "%", "|", ">",
        "<<: *a", "? ", ",", " ", "  ", "\n", "\t", "-", ": ", ", ", "x", "1", "~", "null", "..",
        "---", "...", "\\", "a: b", "{a: 1}", "[1, 2]", " #c", "'x'", '"y"', "@", "`", "0x1F",
        ".inf", "1e-9", "  - z", "\n  ", "\n- ", "\n  k: v", "\r\n", "\r"]


@settings(max_examples=300, deadline=None, database=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(data=st.data())
def test_mutated_documents(data):
    text = data.draw(st.sampled_from(SEEDS), label="seed")
    lines = text.splitlines(keepends=True) or [""]
    for _ in range(data.draw(st.integers(1, 3), label="mutations")):
        i = data.draw(st.integers(0, len(lines) - 1), label="line")
        op = data.draw(st.sampled_from(["delete", "duplicate", "indent", "dedent", "insert",
                                        "insert", "insert"]), label="op")
        if op == "delete" and len(lines) > 1:
            del lines[i]
        elif op == "duplicate":
            lines.insert(i, lines[i])
        elif op == "indent":
            lines[i] = " " * data.draw(st.integers(1, 4), label="spaces") + lines[i]
        elif op == "dedent":
            lines[i] = lines[i].lstrip(" ")
        else:
            c = data.draw(st.integers(0, len(lines[i])), label="col")
            lines[i] = lines[i][:c] + data.draw(st.sampled_from(JUNK), label="junk") + lines[i][c:]
    same("".join(lines))
