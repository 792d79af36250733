"""The fuzz harness: no input, however mangled, makes netsim crash, hang or run out of memory.

Property (issue "Hardening"): 0 tracebacks, 0 internal errors, 0 hangs over 30 s, memory under
2 GiB per case. Three kinds of case, each made by its own seeded `random.Random`, so case N of
a kind is the same on every run and on every machine:

- *netlist*: a valid netlist (every one in `netlists/` and `tests/others/`) mutated at random
  -- keys deleted, renamed, duplicated; values replaced by random strings (newlines, control
  characters, escapes), numbers, units, lists or mappings; values swapped, rescaled by decades;
  nodes rewired; tables pointed at /dev/zero, a FIFO, a directory, /etc/passwd or a name with
  a NUL; parts and analyses changed; then, often, the text itself broken (lines deleted,
  duplicated, re-indented, junk, control characters and bytes that are not UTF-8 inserted,
  the file truncated) -- and run through `netsim check`, `run` (a short transient), `tf` or
  `dual`, in-process through `netsim.cli.main` with NETSIM_DEBUG=1, so that any exception
  that is not netsim's own InputError/SimulationError escapes and fails the case. The exit
  status must be 0, 1, 2 or 3; an input error must start with `FILE:` (or `netsim: error`);
  nothing may be written outside the output directory.
- *yaml*: texts (the project's YAML files and small documents, mutated character by character)
  through both YAML readers: the same values and positions, or the same error, from the fast
  reader and the full one, and never an exception other than InputError.
- *cli*: a handful of netlist cases through the real command line (`python -m netsim`, a
  subprocess under a 2 GiB address-space limit and a 30 s timeout): exit status 0-3, no
  "Traceback" and no "internal error" on stderr.

The in-process cases run in a worker process (this file run as a script) under a 2 GiB
address-space limit (`resource.setrlimit`: a case that needs more fails with MemoryError),
with a 30 s alarm per case; the test watches it from outside, so a case stuck in C code, or
one that kills the interpreter, is reported too, and the worker restarts after it.

Options (environment variables): NETSIM_FUZZ_CASES=N cases of each kind (default 200
netlists and 1000 YAML texts, ~20 s in all; try 5000), NETSIM_FUZZ_SEED=S another set of cases,
NETSIM_FUZZ_CLI=N command-line cases (default 6). One case, with its input and the full
traceback: `python tests/cli/test_fuzz.py netlist 1234` (or `yaml 1234`).
"""
from __future__ import annotations

import contextlib
import glob
import io
import json
import math
import os
import queue
import random
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import traceback
from pathlib import Path

# not conftest's ROOT: this file also runs as a script (the worker, one case), without pytest
REPO = Path(__file__).resolve().parents[2]
SEEDS = sorted(glob.glob(str(REPO / "netlists" / "**" / "*.yaml"), recursive=True)
               + glob.glob(str(REPO / "tests" / "others" / "*.yaml")))
YAML_FILES = SEEDS + sorted(glob.glob(str(REPO / "components" / "**" / "*.yaml"), recursive=True))
COMPANIONS = sorted(glob.glob(str(REPO / "tests" / "others" / "*.csv")))

_cases = os.environ.get("NETSIM_FUZZ_CASES")
NETLIST_CASES = int(_cases) if _cases else 200
YAML_CASES = int(_cases) if _cases else 1000
CLI_CASES = int(os.environ.get("NETSIM_FUZZ_CLI", "6"))
SEED = int(os.environ.get("NETSIM_FUZZ_SEED", "0"))
TIMEOUT = 30                    # seconds per case
MEMORY = 2 << 30                # bytes of address space per worker (and per CLI case)
STATUSES = (0, 1, 2, 3)

WORDS = ["mass", "spring", "damper", "resistor", "capacitor", "inductor", "part", "suspension",
         "ground", "gnd", "0", "body", "rail", "sine", "step", "pwl", "table", "crank_slider",
         "transient", "stop", "step", "k", "m", "b", "R", "C", "L", "waveform", "nodes", "type",
         "v(body)", "f(K1)", "x(rail)", "i(V)", "a(n_body)", "v(a,b)", "k1", "m1", "speed",
         "ac", "modes", "transfer_function", "initial", "method", "radau", "bdf", "auto",
         "electrical", "translational", "domain", "shape", "file", "points", "gain", "derivative"]
UNITS = ["kg", "N/m", "N*s/m", "m/s", "rpm", "Hz", "rad/s", "s", "ms", "mm", "V", "A", "F", "uF",
         "ohm", "H", "m", "N", "deg", "furlong", "K", "degC", "%", "1/s", "m^2", "N·s/m", "µF",
         "Ω", "kN/m", "km^103", "1/0", "m**1e9"]
EXPR = ["k1/2", "2*pi*speed", "sqrt(k1/m1)", "(", ")", "**", "1e308*1e308", "0/0", "-", "log(0)",
        "max(1 kg, 2 m)", "min()", "sin(1 m)", "2^1000", "10**10**10", "e", "pi", "__import__",
        "1 N / 0 m", "3 m/s * t", "k1 + 1 kg", "exp(1000)", "((((((((((1))))))))))" * 3,
        "-" * 300 + "1", "1" * 5000, "1e-320", "9" * 400 + " kg", "sqrt(-1)", "2**-1075"]
NASTY = ["electrical\n", "a\nb", "\x1b[31mred", "x\x00y", "\t", "\r", "\x7f", "\u2028", "\ufeff",
         "\u200b", "é", "µ", "Ω", "😀", " ", "", "'", '"', "\\", "\\n", "{", "[", "#", ": ", "- ",
         "&a", "*a", "!!python/object:os.system", "x" * 2000, "a,b", "v(", "v()", "f(,)"]
TABLE_FILES = ["base_profile.csv", "/dev/zero", "/dev/null", "pipe.csv", "zero.csv", "dir.csv",
               "/etc/passwd", "missing.csv", "../base_profile.csv", "a\x00b.csv", "", ".",
               "/proc/self/status", "binary.csv", "huge_cell.csv"]
TEXT_JUNK = ["&a", "*a", "{", "}", "[", "]", ":", "- ", "#", "'", '"', "!!python/object:os.system",
             "\x00", "\x01", "\x1b", "\x7f", "\x85", "\u2028", "\ufeff", "\ud800", "µ", "%", "|",
             ">", "<<: *a", "? ", "!!binary", "\t", "\r", "\r\n", "\n", "\\", '"\\n"', '"\\x00"',
             '"\\e"', '"\\ud800"', "[" * 150, "{a: " * 120, "x" * 1200, "1" * 5000, "---\n",
             "...\n", "%YAML 1.1\n", "&a [*a]", ",", "~", "null", ".inf", "0x1F", "1e-9"]


# ---------------------------------------------------------------- netlist cases

def _scalar(rnd: random.Random):
    """A random scalar a netlist value might be replaced with."""
    r = rnd.random()
    if r < 0.05:
        return rnd.choice([None, True, False])
    if r < 0.15:
        return rnd.choice([rnd.randint(-10**20, 10**20), rnd.randint(-3, 3), 10**rnd.randint(0, 400)])
    if r < 0.25:
        return rnd.choice([math.inf, -math.inf, math.nan, 0.0, -0.0, 5e-324, 1e308,
                           rnd.uniform(-1e6, 1e6), 10.0 ** rnd.randint(-320, 308)])
    if r < 0.4:
        return rnd.choice(WORDS)
    if r < 0.55:
        return rnd.choice(EXPR)
    if r < 0.75:
        return f"{rnd.uniform(-1e12, 1e12):g} {rnd.choice(UNITS)}"
    if r < 0.88:
        return rnd.choice(NASTY)
    return "".join(chr(rnd.choice([rnd.randint(0, 0x7f), rnd.randint(0x80, 0x2fff),
                                   rnd.randint(0x10000, 0x1ffff)]))
                   for _ in range(rnd.randint(0, 12)))


def _value(rnd: random.Random):
    """A random YAML value: a scalar, or a small list or mapping of them."""
    r = rnd.random()
    if r < 0.7:
        return _scalar(rnd)
    if r < 0.85:
        return [_scalar(rnd) for _ in range(rnd.randint(0, 3))]
    return {rnd.choice(WORDS): _scalar(rnd) for _ in range(rnd.randint(0, 3))}


def _paths(doc, prefix=()):
    """Every (path, container, key) in a loaded YAML document."""
    out = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out.append((prefix + (k,), doc, k))
            out += _paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out.append((prefix + (i,), doc, i))
            out += _paths(v, prefix + (i,))
    return out


def _elements(doc) -> dict:
    els = doc.get("elements") if isinstance(doc, dict) else None
    return els if isinstance(els, dict) else {}


ROUGH = ["delete", "rename", "replace", "replace", "replace", "swap", "wrap", "renode", "renode",
         "rescale", "rescale", "table", "part", "analysis", "duplicate"]
GENTLE = ["renode", "rescale", "rescale", "rescale", "number", "number", "table", "part",
          "analysis"]      # mostly still valid netlists: they reach the solvers


def mutate_doc(rnd: random.Random, doc, gentle: bool = False) -> str:
    """One structural mutation of a plainly loaded document (in place); what it did."""
    spots = _paths(doc)
    if not spots:
        return "nothing to mutate"
    path, box, key = rnd.choice(spots)
    op = rnd.choice(GENTLE if gentle else ROUGH)
    if op == "number":
        return number(rnd, spots)
    if op == "renode":
        return renode(rnd, doc)
    if op == "rescale":
        return rescale(rnd, spots)
    if op == "table":
        return table(rnd, doc)
    if op == "part":
        return part(rnd, doc)
    if op == "analysis":
        return analysis(rnd, doc)
    if op == "delete":
        del box[key]
    elif op == "rename" and isinstance(box, dict):
        new = rnd.choice([rnd.choice(WORDS), _scalar(rnd), rnd.randint(-3, 3)])
        if isinstance(new, (list, dict)) or new in box:
            return "rename: skipped"
        box[new] = box.pop(key)
    elif op == "duplicate" and isinstance(box, dict):
        new = f"{key}_copy" if isinstance(key, str) else "copy"
        box[new] = json.loads(json.dumps(box[key], default=str)) if _jsonable(box[key]) else box[key]
    elif op == "swap":
        other_path, other_box, other_key = rnd.choice(spots)
        if other_path[:len(path)] != path and path[:len(other_path)] != other_path:
            box[key], other_box[other_key] = other_box[other_key], box[key]
    elif op == "wrap":
        box[key] = [box[key]] if rnd.random() < 0.5 else {"value": box[key]}
    else:
        box[key] = _value(rnd)
    return f"{op} at {list(path)!r}"


def _jsonable(v) -> bool:
    try:
        json.dumps(v, allow_nan=True)
        return True
    except (TypeError, ValueError):
        return False


def renode(rnd: random.Random, doc) -> str:
    """Connect one end of one element to another node (existing, ground, new or odd)."""
    lists = [(k, e["nodes"]) for k, e in _elements(doc).items()
             if isinstance(e, dict) and isinstance(e.get("nodes"), list) and e["nodes"]]
    if not lists:
        return "renode: no nodes"
    name, nodes = rnd.choice(lists)
    known = sorted({str(n) for _, ns in lists for n in ns}) + ["ground", "fresh", "GND", 0, 1,
                                                               "a\nb", "x y", 1.5]
    i = rnd.randrange(len(nodes))
    nodes[i] = rnd.choice(known)
    return f"renode {name}[{i}] -> {nodes[i]!r}"


def rescale(rnd: random.Random, spots) -> str:
    """Multiply a number (or the number of a 'number unit' string) by 10**k."""
    num = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)(.*)$")
    cands = [(p, b, k) for p, b, k in spots
             if (isinstance(b[k], (int, float)) and not isinstance(b[k], bool))
             or (isinstance(b[k], str) and num.match(b[k]))]
    if not cands:
        return "rescale: no numbers"
    path, box, key = rnd.choice(cands)
    f = 10.0 ** rnd.choice([rnd.randint(-9, 9), rnd.randint(-300, 300)])
    v = box[key]
    if isinstance(v, str):
        m = num.match(v)
        box[key] = f"{float(m.group(1)) * f:g}{m.group(2)}"
    else:
        try:
            box[key] = v * f
        except OverflowError:
            box[key] = math.inf
    return f"rescale {list(path)!r} by {f:g}"


def number(rnd: random.Random, spots) -> str:
    """A number (or 'number unit' string) replaced by another of the same kind."""
    cands = [(p, b, k) for p, b, k in spots if isinstance(b[k], (int, float, str))
             and not isinstance(b[k], bool) and re.match(r"^\s*[-+.\d]", str(b[k]))]
    if not cands:
        return "number: none"
    path, box, key = rnd.choice(cands)
    unit = str(box[key]).partition(" ")[2]
    x = rnd.choice([0, -1, 1e-12, 1e12, 1e-300, 1e300, rnd.uniform(0, 10), rnd.uniform(-10, 10)])
    box[key] = f"{x:g} {unit}".strip() if unit and rnd.random() < 0.8 else x
    return f"number {list(path)!r} = {box[key]!r}"


def _sources(doc) -> list:
    return [(k, e) for k, e in _elements(doc).items() if isinstance(e, dict)
            and isinstance(e.get("type"), str) and e["type"].endswith("_source")]


def table(rnd: random.Random, doc) -> str:
    """Drive a source from a table file: the good one, or one that must be refused."""
    srcs = _sources(doc)
    if not srcs:
        return "table: no sources"
    name, el = rnd.choice(srcs)
    wave = {"shape": "table", "file": rnd.choice(TABLE_FILES if rnd.random() < 0.6 else
                                                 ["base_profile.csv"])}
    if rnd.random() < 0.5:
        wave["time"] = rnd.choice(["t", "time", "t [s]", 0, 5, "nope", _scalar(rnd)])
    if rnd.random() < 0.5:
        wave["value"] = rnd.choice(["y", "value", 1, "y [mm]", "nope", _scalar(rnd)])
    if rnd.random() < 0.2:
        wave[rnd.choice(["gain", "derivative"])] = rnd.choice([1, 2, 3, "1 V*s/m", "2 s", _scalar(rnd)])
    el["waveform"] = wave
    return f"table {name} <- {wave!r}"


def part(rnd: random.Random, doc) -> str:
    """Add (or break) a part instance."""
    els = _elements(doc)
    if not isinstance(doc, dict) or "elements" not in doc or not isinstance(doc["elements"], dict):
        return "part: no elements"
    nodes = sorted({str(n) for e in els.values() if isinstance(e, dict)
                    and isinstance(e.get("nodes"), list) for n in e["nodes"]}) or ["a"]
    inst = {"type": "part", "part": rnd.choice(["suspension", "suspension", "nope", 3, None]),
            "ports": {"top": rnd.choice(nodes), "bottom": rnd.choice(nodes + ["ground"])}}
    for k in rnd.sample(["k", "b", "m", "x", "ports"], rnd.randint(0, 3)):
        inst[k] = _value(rnd) if k != "ports" else rnd.choice([{}, {"top": "a"}, [], "a",
                                                               {"top": "a", "bottom": "a"}])
    doc["elements"][rnd.choice(["P1", "P2", "P1.x", "Q"])] = inst
    return f"part {inst!r}"


def analysis(rnd: random.Random, doc) -> str:
    """Add or change an analysis or the probes."""
    if not isinstance(doc, dict):
        return "analysis: not a mapping"
    an = doc.get("analyses")
    if not isinstance(an, dict):
        an = doc["analyses"] = {}
    kind = rnd.choice(["transient", "ac", "transfer_function", "modes", "probes", "nope"])
    if kind == "probes":
        doc["probes"] = [rnd.choice(WORDS[30:36] + [_scalar(rnd)]) for _ in range(rnd.randint(0, 3))]
        return f"probes {doc['probes']!r}"
    fields = {"transient": ["stop", "step", "start", "rtol", "atol", "method", "initial"],
              "ac": ["start", "stop", "points", "input", "outputs"],
              "transfer_function": ["input", "output", "input_as"], "modes": [], "nope": ["x"]}[kind]
    entry = an.get(kind) if isinstance(an.get(kind), dict) else {}
    for f in rnd.sample(fields, min(len(fields), rnd.randint(0, 2))):
        entry[f] = _value(rnd)
    an[kind] = entry if entry or rnd.random() < 0.5 else rnd.choice([None, True, {}, [], 1])
    return f"analysis {kind}: {an[kind]!r}"


def mutate_text(rnd: random.Random, text: str) -> tuple:
    """One textual mutation: delete/duplicate/re-indent a line, insert junk, truncate."""
    lines = text.splitlines(keepends=True) or ["\n"]
    i = rnd.randrange(len(lines))
    op = rnd.choice(["delete", "duplicate", "indent", "dedent", "tab", "insert", "insert",
                     "insert", "truncate", "crlf"])
    if op == "delete":
        del lines[i]
    elif op == "duplicate":
        lines.insert(i, lines[i])
    elif op == "indent":
        lines[i] = " " * rnd.randint(1, 5) + lines[i]
    elif op == "dedent":
        lines[i] = lines[i].lstrip(" ")
    elif op == "tab":
        lines[i] = "\t" + lines[i]
    elif op == "crlf":
        return text.replace("\n", "\r\n"), "crlf"
    elif op == "insert":
        col = rnd.randint(0, len(lines[i]))
        lines[i] = lines[i][:col] + rnd.choice(TEXT_JUNK) + lines[i][col:]
    else:
        return text[:rnd.randint(0, len(text))], "truncate"
    return "".join(lines), f"{op} line {i + 1}"


def short_transient(doc):
    """Keep the run short: at most 20 ms of transient with 1 ms output steps."""
    an = doc.get("analyses") if isinstance(doc, dict) else None
    if isinstance(an, dict) and isinstance(an.get("transient"), dict):
        an["transient"]["stop"] = "20 ms"
        an["transient"]["step"] = "1 ms"
        an["transient"].pop("start", None)


def netlist_case(i: int, kind: str = "netlist") -> dict:
    """Case `i`: the netlist's bytes, the command, and what was done to it."""
    import yaml

    rnd = random.Random(f"{SEED}:{kind}:{i}")
    seed = rnd.choice(SEEDS)
    doc = yaml.safe_load(Path(seed).read_text(encoding="utf-8"))
    command = rnd.choice(["check", "check", "run", "run", "run", "tf", "dual"])
    gentle = rnd.random() < 0.5
    what = [f"seed {os.path.relpath(seed, REPO)}", command, "gentle" if gentle else "rough"]
    for _ in range(rnd.choice([1, 1, 1, 2, 2, 3])):
        what.append(mutate_doc(rnd, doc, gentle))
    if command == "run" and rnd.random() < 0.9:
        short_transient(doc)
    text = yaml.safe_dump(doc, sort_keys=False, allow_unicode=rnd.random() < 0.7,
                          default_flow_style=rnd.choice([False, None]), width=rnd.choice([80, 10**6]))
    if not gentle and rnd.random() < 0.5:
        text, w = mutate_text(rnd, text)
        what.append(w)
    data = text.encode("utf-8", "surrogatepass")
    if not gentle and rnd.random() < 0.08:      # bytes that are not UTF-8
        at = rnd.randint(0, len(data))
        data = data[:at] + rnd.choice([b"\xff", b"\xc3(", b"\xe2\x82", b"\xed\xa0\x80", b"\x80"]) + data[at:]
        what.append(f"bad byte at {at}")
    return {"data": data, "command": command, "what": "; ".join(map(str, what))}


def _argv(case: dict, path: Path, out: Path) -> list:
    cmd = case["command"]
    if cmd == "run":
        return ["run", str(path), "--out", str(out)] + (["--json"] if len(case["data"]) % 3 == 0 else [])
    if cmd == "dual":
        return ["dual", str(path), "-o", str(out / "dual.yaml")]
    return [cmd, str(path)]


def _files(root: Path) -> set:
    return {p for p in root.rglob("*") if p.is_file() or p.is_symlink()}


def prepare_workdir(root: Path):
    """Companion CSVs, and the files a hostile netlist names: a FIFO, a link to /dev/zero, a
    directory, a binary file and a table with a huge cell."""
    for c in COMPANIONS:
        shutil.copy(c, root)
    if not (root / "pipe.csv").exists():
        os.mkfifo(root / "pipe.csv")
        (root / "zero.csv").symlink_to("/dev/zero")
        (root / "dir.csv").mkdir()
        (root / "binary.csv").write_bytes(bytes(range(256)) * 4)
        (root / "huge_cell.csv").write_text("t,y\n0," + "x" * 100_000 + "\n")


class Hang(BaseException):
    """The per-case alarm went off (a BaseException: netsim's `except Exception` lets it by)."""


def _alarm(signum, frame):
    raise Hang(f"did not finish within {TIMEOUT} s")


def run_netlist_case(i: int, root: Path, kind: str = "netlist") -> dict:
    """Run netlist case `i` in-process; a dict with 'ok' and, when not ok, 'error'."""
    from netsim.cli.main import main

    case = netlist_case(i, kind)
    path = root / "fuzz.yaml"
    path.write_bytes(case["data"])
    out = root / "out"
    out.mkdir(exist_ok=True)
    before = _files(root)
    argv = _argv(case, path, out)
    err, stdout = io.StringIO(), io.StringIO()
    result = {"case": i, "kind": kind, "what": case["what"], "argv": argv, "ok": False}
    os.environ["NETSIM_DEBUG"] = "1"          # anything not netsim's own error escapes main()
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(stdout):
            try:
                status = main(argv)
            except SystemExit as exc:           # argparse
                status = exc.code
    except Hang as exc:
        result["error"] = f"hang: {exc}"
        return result
    except BaseException:                       # noqa: BLE001 - that is the finding
        result["error"] = traceback.format_exc()
        return result
    finally:
        os.environ.pop("NETSIM_DEBUG", None)
    stderr = err.getvalue()
    result["status"], result["stderr"] = status, stderr[-4000:]
    problems = []
    if "Traceback" in stderr or "internal error" in stderr:
        problems.append("a traceback or internal error on stderr")
    if status not in STATUSES:
        problems.append(f"exit status {status!r}")
    if status == 2:
        first = stderr.splitlines()[0] if stderr else ""
        if not first.startswith((str(path), "netsim: error", "usage:")) and ": error:" not in first:
            problems.append("no FILE:LINE:COL error line")
    strays = {str(p) for p in _files(root) - before if out not in p.parents and p != path}
    if strays:
        problems.append(f"files written outside the output directory: {sorted(strays)}")
    shutil.rmtree(out, ignore_errors=True)
    if problems:
        result["error"] = "; ".join(problems)
    else:
        result["ok"] = True
    return result


# ---------------------------------------------------------------- YAML reader cases

YAML_SNIPPETS = [
    "a: 1\nb:\n  c: 2\n  d: [1, 2]\ne:\n- x\n- y\nf: 3\n",
    "e:\n  K1: {type: spring, nodes: [a, b], k: 1}\n  M1: {type: mass, nodes: [a], m: 1}\n",
    "a: {b: 1, c: [x, y],\n     d: e}\nf: 1\n", "a: 'x''y'\nb: \"x\\ty\"\nc: -\n",
    "a: &x [1, {b: 2}]\nc: *x\n", "a: |\n  text\n", "? a\n: b\n", "title: µF Ω\n",
    "probes: [v(a), \"v(a,b)\"]\n", "a: 1e-9\nb: .inf\nc: 0x1F\nd: ~\n",
]


def yaml_text(i: int) -> str:
    rnd = random.Random(f"{SEED}:yaml:{i}")
    if rnd.random() < 0.6:
        text = Path(rnd.choice(YAML_FILES)).read_text(encoding="utf-8")
    else:
        text = rnd.choice(YAML_SNIPPETS)
    lines = text.splitlines(keepends=True) or [""]
    for _ in range(rnd.randint(1, 4)):
        j = rnd.randrange(len(lines))
        op = rnd.choice(["delete", "duplicate", "indent", "dedent", "insert", "insert", "insert",
                         "char"])
        if op == "delete" and len(lines) > 1:
            del lines[j]
        elif op == "duplicate":
            lines.insert(j, lines[j])
        elif op == "indent":
            lines[j] = " " * rnd.randint(1, 4) + lines[j]
        elif op == "dedent":
            lines[j] = lines[j].lstrip(" ")
        elif op == "char":
            c = rnd.randint(0, len(lines[j]))
            lines[j] = lines[j][:c] + chr(rnd.randint(0, 0x3000)) + lines[j][c + 1:]
        else:
            c = rnd.randint(0, len(lines[j]))
            lines[j] = lines[j][:c] + rnd.choice(TEXT_JUNK) + lines[j][c:]
    return "".join(lines)


def _canon(o):
    """A value with every position in it, as nested tuples (NaN made comparable)."""
    if isinstance(o, dict):
        return ("M", tuple(o.pos), tuple((_scalar_key(k), tuple(o.where_key(k)), tuple(o.where(k)),
                                          _canon(v)) for k, v in o.items()))
    if isinstance(o, list):
        return ("L", tuple(o.pos), tuple((tuple(o.where(j)), _canon(v)) for j, v in enumerate(o)))
    return _scalar_key(o)


def _scalar_key(o):
    if isinstance(o, float) and math.isnan(o):
        return ("nan",)
    return (type(o).__name__, o)


def run_yaml_case(i: int) -> dict:
    """Both YAML readers on text `i`: the same outcome, and only InputError as an error."""
    from netsim.read import yamlpos as yp
    from netsim.errors import InputError

    text = yaml_text(i)
    result = {"case": i, "kind": "yaml", "what": repr(text[:2000]), "ok": False}

    def outcome(load):
        try:
            return ("ok", _canon(load(text, "f.yaml")))
        except InputError as exc:
            return ("error", exc.lines())

    try:
        got = outcome(yp.load_text)
        if text.strip():
            full = outcome(yp._stream)
            if full != got:
                result["error"] = f"the readers differ:\n  load_text: {got!r:.2000}\n  _stream: {full!r:.2000}"
                return result
            doc = yp._fast(text, "f.yaml")
            if doc is not yp._GIVE_UP and ("ok", _canon(doc)) != full:
                result["error"] = f"the fast reader took a document the full one reads otherwise: {full!r:.2000}"
                return result
        if got[0] == "error" and any("\n" in line or not line.isprintable() for line in got[1]):
            result["error"] = f"an error line that is not one printable line: {got[1]!r}"
            return result
    except Hang as exc:
        result["error"] = f"hang: {exc}"
        return result
    except BaseException:                       # noqa: BLE001
        result["error"] = traceback.format_exc()
        return result
    result["ok"] = True
    return result


# ---------------------------------------------------------------- the worker and its watchdog

def _limit_memory():
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))


def worker(kind: str, start: int, stop: int, root: str):
    """Run cases start..stop-1 of `kind`; report each on the protocol stream (the original
    stdout): a line "start N", then one JSON object."""
    import faulthandler

    proto = os.fdopen(os.dup(1), "w", buffering=1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)                          # stray C-level output goes nowhere
    faulthandler.enable()                        # a crash leaves its Python stack on stderr
    _limit_memory()
    os.environ.setdefault("MPLBACKEND", "Agg")
    rootp = Path(root)
    os.chdir(rootp)
    prepare_workdir(rootp)
    signal.signal(signal.SIGALRM, _alarm)
    for i in range(start, stop):
        proto.write(f"start {i}\n")
        signal.alarm(TIMEOUT)
        try:
            res = run_yaml_case(i) if kind == "yaml" else run_netlist_case(i, rootp, kind)
        except Hang as exc:
            res = {"case": i, "kind": kind, "ok": False, "error": f"hang: {exc}"}
        finally:
            signal.alarm(0)
        proto.write(json.dumps(res, default=str) + "\n")


def run_cases(kind: str, start: int, stop: int, wait: float = TIMEOUT + 15) -> list:
    """Run cases in worker processes, restarting after a crash or a hang (no answer within
    `wait` seconds of a case's start); the failures."""
    failures = []
    root = tempfile.mkdtemp(prefix=f"netsim-fuzz-{kind}-")
    try:
        i = start
        while i < stop:
            i = _run_worker(kind, i, stop, root, failures, wait)
    finally:
        shutil.rmtree(root, ignore_errors=True)
    return failures


def _run_worker(kind, start, stop, root, failures, wait) -> int:
    """One worker from case `start`; returns the case to go on from."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(_src()), os.environ.get("PYTHONPATH", "")]))
    env.pop("NETSIM_DEBUG", None)
    with tempfile.TemporaryFile() as errf:
        p = subprocess.Popen([sys.executable, __file__, "--worker", kind, str(start), str(stop), root],
                             stdout=subprocess.PIPE, stderr=errf, text=True, env=env)
        try:
            return _watch(p, errf, kind, start, stop, failures, wait)
        finally:
            if p.poll() is None:
                p.kill()
                p.wait()


def _watch(p, errf, kind, start, stop, failures, wait) -> int:
    """Read the worker's answers; a case it does not answer in time is a hang."""
    lines: queue.Queue = queue.Queue()
    threading.Thread(target=lambda: [lines.put(x) for x in p.stdout] + [lines.put(None)],
                     daemon=True).start()
    current, deadline = None, time.monotonic() + 120      # imports, the first time
    last = start - 1                                       # the last case answered
    while True:
        try:
            line = lines.get(timeout=max(0.1, deadline - time.monotonic()))
        except queue.Empty:
            p.kill()
            p.wait()
            case = start if current is None else current
            failures.append({"case": case, "kind": kind, "ok": False,
                             "error": f"hang: no answer within {wait:g} s (killed)"})
            return case + 1
        if line is None:                  # the worker ended before answering them all
            p.wait()
            errf.seek(0)
            tail = errf.read().decode("utf-8", "replace")[-3000:]
            case = last + 1 if current is None or current == last else current
            failures.append({"case": case, "kind": kind, "ok": False,
                             "error": f"the worker died (status {p.returncode}):\n{tail}"})
            return case + 1
        if line.startswith("start "):
            current = int(line.split()[1])
            deadline = time.monotonic() + wait
            continue
        res = json.loads(line)
        last = res["case"]
        if not res["ok"]:
            failures.append(res)
        if res["case"] == stop - 1:
            p.wait()
            return stop


def _src() -> Path:
    """The folder holding the netsim under test (this checkout, or what pytest imported)."""
    mod = sys.modules.get("netsim")
    return Path(mod.__file__).resolve().parent.parent if mod is not None else REPO


def _report(failures: list) -> str:
    out = [f"{len(failures)} failing case(s)"]
    for f in failures[:8]:
        out.append(f"--- {f['kind']} case {f['case']} (python tests/cli/test_fuzz.py {f['kind']} {f['case']};"
                   f" NETSIM_FUZZ_SEED={SEED}): {f.get('what', '')}")
        out.append(str(f.get("error", ""))[-3000:])
        if f.get("stderr"):
            out.append("stderr: " + f["stderr"][-1000:])
    return "\n".join(out)


# ---------------------------------------------------------------- the tests

def test_netlists_in_process():
    """Mutated netlists through check/run/tf/dual: exit 0-3, no traceback, no hang, < 2 GiB."""
    import netsim  # noqa: F401  (the worker imports the same netsim)

    failures = run_cases("netlist", 0, NETLIST_CASES)
    assert not failures, _report(failures)


def test_yaml_readers_agree():
    """Mangled YAML through both readers: the same result or the same error, nothing else."""
    import netsim  # noqa: F401

    failures = run_cases("yaml", 0, YAML_CASES)
    assert not failures, _report(failures)


def test_command_line_sample(tmp_path):
    """A handful of cases through `python -m netsim` itself, under the memory and time limits."""
    import netsim  # noqa: F401

    prepare_workdir(tmp_path)
    env = dict(os.environ, PYTHONPATH=str(_src()), MPLBACKEND="Agg")
    env.pop("NETSIM_DEBUG", None)
    failures = []
    for i in range(CLI_CASES):
        case = netlist_case(i, "cli")
        path = tmp_path / "fuzz.yaml"
        path.write_bytes(case["data"])
        argv = _argv(case, path, tmp_path / "out")
        try:
            p = subprocess.run([sys.executable, "-m", "netsim", *argv], capture_output=True, text=True,
                               env=env, cwd=tmp_path, timeout=TIMEOUT, preexec_fn=_limit_memory,
                               errors="replace")
        except subprocess.TimeoutExpired:
            failures.append({"case": i, "kind": "cli", "what": case["what"],
                             "error": f"hang: no exit within {TIMEOUT} s"})
            continue
        if p.returncode not in STATUSES or "Traceback" in p.stderr or "internal error" in p.stderr:
            failures.append({"case": i, "kind": "cli", "what": case["what"],
                             "error": f"exit status {p.returncode}", "stderr": p.stderr})
        shutil.rmtree(tmp_path / "out", ignore_errors=True)
    assert not failures, _report(failures)


def test_the_harness_catches_what_it_should():
    """The harness itself: a case that raises, one that exhausts memory, one that hangs, one
    that kills the interpreter and one stuck where the alarm cannot reach it are each
    reported, and the cases after them still run."""
    failures = run_cases("selftest", 0, 7, wait=4)
    by_case = {f["case"]: f["error"] for f in failures}
    assert sorted(by_case) == [1, 2, 3, 4, 5], failures
    assert "ZeroDivisionError" in by_case[1]
    assert "MemoryError" in by_case[2]
    assert by_case[3].startswith("hang: did not finish")
    assert "the worker died" in by_case[4] and "Fatal Python error" in by_case[4]
    assert by_case[5].startswith("hang: no answer within 4 s")


def _selftest_case(i: int) -> dict:
    """Cases for `test_the_harness_catches_what_it_should`: fine, raises, eats memory, hangs,
    aborts, hangs with the alarm blocked, fine."""
    res = {"case": i, "kind": "selftest", "ok": False}
    try:
        if i == 1:
            1 / 0
        elif i == 2:
            bytearray(3 << 30)
        elif i == 3:
            signal.alarm(2)          # a shorter alarm: the test must not take 30 s
            while True:
                time.sleep(0.01)
        elif i == 4:
            os.abort()
        elif i == 5:
            signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})
            time.sleep(60)
    except Hang as exc:
        res["error"] = f"hang: {exc}"
        return res
    except BaseException:            # noqa: BLE001
        res["error"] = traceback.format_exc()
        return res
    res["ok"] = True
    return res


def _main(argv: list) -> int:
    if argv[:1] == ["--worker"]:
        kind, start, stop, root = argv[1], int(argv[2]), int(argv[3]), argv[4]
        if kind == "selftest":
            global run_netlist_case
            run_netlist_case = lambda i, root, kind: _selftest_case(i)  # noqa: E731
        worker(kind, start, stop, root)
        return 0
    if len(argv) == 2 and argv[0] in ("netlist", "yaml", "cli"):
        kind, i = argv[0], int(argv[1])
        root = Path(tempfile.mkdtemp(prefix="netsim-fuzz-one-"))
        try:
            prepare_workdir(root)
            os.chdir(root)
            if kind == "yaml":
                print("text:", repr(yaml_text(i)))
                res = run_yaml_case(i)
            else:
                case = netlist_case(i, kind)
                print(f"{case['what']}\n--- netlist:\n{case['data'].decode('utf-8', 'replace')}---")
                res = run_netlist_case(i, root, kind)
        finally:
            shutil.rmtree(root, ignore_errors=True)
        for k in ("argv", "status", "stderr", "error"):
            if k in res:
                print(f"{k}: {res[k]}")
        print("ok" if res["ok"] else "FAILED")
        return 0 if res["ok"] else 1
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))


FOUND = (831, 1272, 1954, 2747, 3987)   # internal errors the harness found beyond the default cases


def test_cases_the_fuzzer_found_stay_fixed():
    """Seed-0 cases that once ended in an internal error: a Schur reordering that failed on
    1e40 N/m springs, a singular frequency solve at 1e280 kg, an output grid with step 1e300 s
    overflowing, a Bode band beyond the floats (a 1e300 rad/s drive)."""
    failures = []
    for i in FOUND:
        failures += run_cases("netlist", i, i + 1)
    assert not failures, _report(failures)
