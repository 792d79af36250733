"""Hardening of the files netsim reads and writes besides the netlist (issue "Hardening").

- Item 6: a `table` waveform's file and a measured CSV (`netsim compare NETLIST DATA.csv`)
  are read by one bounded reader (netsim.read.csvio): a device, pipe or folder is refused before
  anything is read, at most 100 MiB are read (counted as read, not by `getsize`), and the
  numbers go straight into float arrays: the memory is about the file's size (it was 14 and
  19 times), with the same values, errors and line numbers.
- Item 7: the output grid is bounded by the memory of its results (points × (probes + 1)
  values, results.MAX_CELLS), an input error at `step:` that says what it would need and how
  many points fit; the CSV is written a block of rows at a time (no copy of the whole table),
  with the same text, and still through a temporary file.

Each item has tests that fail on the code before these changes. Command-line cases and
anything that touches /dev/zero run in a subprocess under a time limit and a 2 GiB
address-space limit (the old code read /dev/zero until memory ran out).
"""
from __future__ import annotations

import math
import os
import resource
import subprocess
import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import netsim
from netsim.studies import measure
from netsim.model import results, waveforms
from netsim.errors import InputError
from netsim.studies.measure import read_measured
from netsim.model.results import TransientResult
from netsim.model.table_file import read_table
from netsim.model.waveforms import TableError

SRC = Path(netsim.__file__).resolve().parent.parent      # the netsim under test
AS_LIMIT = 2 << 30

NETLIST = ("netsim: 1\nname: t\ndomain: electrical\nelements:\n"
           "  V: {type: voltage_source, nodes: [a, 0], waveform: {shape: table, file: FILE}}\n"
           "  R1: {type: resistor, nodes: [a, b], R: 1 kohm}\n"
           "  C1: {type: capacitor, nodes: [b, 0], C: 1 uF}\n"
           "analyses:\n  transient: {stop: 5 ms, step: 0.1 ms}\n")
RC = ("netsim: 1\nname: rc\ndomain: electrical\nelements:\n"
      "  V: {type: voltage_source, nodes: [a, 0], waveform: {shape: step, value: 1}}\n"
      "  R1: {type: resistor, nodes: [a, b], R: 1 kohm}\n"
      "  C1: {type: capacitor, nodes: [b, 0], C: 1 uF}\n"
      "probes: [v(b)]\nanalyses:\n  transient: {stop: 5 ms, step: 0.1 ms}\n")


def _limits():
    resource.setrlimit(resource.RLIMIT_AS, (AS_LIMIT, AS_LIMIT))


def run(args, cwd, timeout=60, code=None):
    """(status, stdout, stderr) of `python -m netsim ARGS` (or of `python -c CODE`) under a
    time and a memory limit; a traceback fails the test."""
    env = dict(os.environ, PYTHONPATH=str(SRC), MPLBACKEND="Agg", OPENBLAS_NUM_THREADS="1")
    env.pop("NETSIM_DEBUG", None)
    cmd = [sys.executable, "-c", code] if code else [sys.executable, "-m", "netsim", *map(str, args)]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=cwd, timeout=timeout,
                           preexec_fn=_limits)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{cmd} did not finish within {timeout} s")
    assert "Traceback" not in p.stderr and "internal error" not in p.stderr, p.stderr[-2000:]
    return p.returncode, p.stdout, p.stderr


def write(tmp_path, text, name="t.csv"):
    p = tmp_path / name
    p.write_bytes(text.encode("utf-8") if isinstance(text, str) else text)
    return p


def peak_of(fn):
    """(result, peak bytes traced) of fn()."""
    tracemalloc.start()
    try:
        out = fn()
        return out, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


# ---------------------------------------------------------------- item 6: devices and limits

def test_table_on_a_device_is_refused_before_reading(tmp_path):
    """read_table of /dev/zero, or of a link to it, read for ever (until MemoryError)."""
    (tmp_path / "zero.csv").symlink_to("/dev/zero")
    code = ("import sys\nfrom netsim.model.table_file import read_table\nfrom netsim.model.waveforms import TableError\n"
            "for f in ('/dev/zero', 'zero.csv', '.'):\n"
            "    try:\n        read_table(f)\n    except TableError as e:\n"
            "        print(e.line, e.message)\n")
    status, out, _ = run(None, tmp_path, code=code)
    assert status == 0
    assert out.splitlines() == [
        "None table file '/dev/zero' is a character device, not a regular file",
        "None table file 'zero.csv' is a character device, not a regular file",
        "None table file '.' is a folder, not a regular file"]


def test_table_on_a_device_from_a_netlist_is_an_error_at_file(tmp_path):
    (tmp_path / "zero.csv").symlink_to("/dev/zero")
    (tmp_path / "n.yaml").write_text(NETLIST.replace("FILE", "zero.csv"))
    status, _, err = run(["run", "n.yaml", "--out", "res"], tmp_path)
    col = NETLIST.splitlines()[4].index("file:") + 1 + len("file: ")
    assert status == 2 and err.startswith(f"n.yaml:5:{col}: error: ") and "not a regular file" in err
    assert len(err.splitlines()) == 1 and not (tmp_path / "res").exists()


def test_measured_csv_linked_to_a_device(tmp_path):
    """`netsim compare NETLIST DATA.csv` with DATA.csv -> /dev/zero grew to 3.8 GB."""
    (tmp_path / "rc.yaml").write_text(RC)
    (tmp_path / "data.csv").symlink_to("/dev/zero")
    status, _, err = run(["compare", "rc.yaml", "data.csv"], tmp_path)
    assert status == 2
    assert err.splitlines() == [
        "data.csv: error: cannot read measured data: it is a character device, not a regular file"]


def test_measured_csv_fifo_does_not_block(tmp_path):
    (tmp_path / "rc.yaml").write_text(RC)
    os.mkfifo(tmp_path / "data.csv")
    status, _, err = run(["compare", "rc.yaml", "data.csv"], tmp_path, timeout=30)
    assert status == 2 and "a named pipe, not a regular file" in err


def test_size_limits_are_documented_constants():
    assert waveforms.MAX_TABLE_BYTES == measure.MAX_MEASURED_BYTES == 100 * 2**20


def test_a_file_beyond_the_limit_is_refused_unread(tmp_path):
    """A sparse file of 100 MiB + 1 byte: refused by its size, before anything is read (the
    old reader read it and failed in the csv module)."""
    p = tmp_path / "big.csv"
    with open(p, "wb") as fh:
        fh.truncate(waveforms.MAX_TABLE_BYTES + 1)
    with pytest.raises(TableError) as e:
        read_table(p)
    assert e.value.line is None
    assert str(e.value) == (f"{p}: table file '{p}' is larger than 100 MiB, the most netsim reads"
                            " for a table (netsim.model.waveforms.MAX_TABLE_BYTES)")
    with pytest.raises(InputError) as e:
        read_measured(p)
    assert e.value.message == ("measured data is larger than 100 MiB, the most netsim reads"
                               " (netsim.studies.measure.MAX_MEASURED_BYTES)")
    assert e.value.pos == (str(p), 0, 0)


def test_limits_count_the_bytes_read_not_the_size(monkeypatch, tmp_path):
    """/proc/self/status is a regular file whose size says 0: the bytes read count."""
    proc = "/proc/self/status"
    if not os.path.exists(proc) or os.path.getsize(proc) != 0:
        pytest.skip("needs Linux's /proc")
    monkeypatch.setattr(waveforms, "MAX_TABLE_BYTES", 200)
    monkeypatch.setattr(measure, "MAX_MEASURED_BYTES", 200)
    with pytest.raises(TableError, match="is larger than 200 bytes, the most netsim reads"):
        read_table(proc)
    with pytest.raises(InputError, match="is larger than 200 bytes, the most netsim reads"):
        read_measured(proc)
    ok = write(tmp_path, "t,x\n" + "0,1\n" * 49)            # 200 bytes: at the limit, read
    assert read_table(ok)[0].size == 49
    over = write(tmp_path, "t,x\n" + "0,1\n" * 49 + "\n", "over.csv")
    with pytest.raises(TableError, match="larger than 200 bytes"):
        read_table(over)


def test_not_utf8_measured_data_is_an_input_error(tmp_path):
    """The old reader let the UnicodeDecodeError out (a traceback)."""
    p = write(tmp_path, b"t,acc\n0,1\n0.1,\xff2\n0.2,3\n")
    with pytest.raises(InputError) as e:
        read_measured(p)
    assert e.value.message == ("cannot read measured data: not UTF-8 text ('utf-8' codec can't"
                               " decode byte 0xff in position 14: invalid start byte)")


# ---------------------------------------------------------------- item 6: memory

def _table_file(tmp_path, rows):
    rng = np.random.default_rng(0)
    t, v = np.arange(rows) * 1e-4, rng.standard_normal(rows)
    text = "t [s],v(in) [V]\n" + "".join(f"{a!r},{b!r}\n" for a, b in zip(t.tolist(), v.tolist()))
    return write(tmp_path, text), t, v


def test_table_memory_is_about_the_file(tmp_path):
    """A table took 14 times its file (the text, its lines and cells as objects)."""
    p, t, v = _table_file(tmp_path, 150_000)
    size = p.stat().st_size
    (tt, vv, tu, vu), peak = peak_of(lambda: read_table(p))
    np.testing.assert_array_equal(tt, t)
    np.testing.assert_array_equal(vv, v)
    assert (tu, vu) == ("s", "V")
    assert peak < 3 * size, f"peak {peak / 1e6:.1f} MB for a {size / 1e6:.1f} MB table"


def test_measured_memory_is_about_the_file(tmp_path):
    """Measured data took 19 times its file."""
    rng = np.random.default_rng(1)
    n = 150_000
    data = np.column_stack([np.arange(n) / 200.0, rng.standard_normal(n), rng.standard_normal(n)])
    text = "time [s];acc_z [m/s^2];disp_z [mm]\n" + "".join(
        f"{a:.6f};{b:.6f};{c:.6f}\n".replace(".", ",") for a, b, c in data.tolist())
    p = write(tmp_path, text)
    size = p.stat().st_size
    m, peak = peak_of(lambda: read_measured(p))
    np.testing.assert_allclose(m.t, data[:, 0], rtol=0, atol=5e-7)
    np.testing.assert_allclose(m.columns["disp_z"], data[:, 2], rtol=0, atol=5e-7)
    assert m.units == {"acc_z": "m/s^2", "disp_z": "mm"}
    assert peak < 3 * size, f"peak {peak / 1e6:.1f} MB for a {size / 1e6:.1f} MB CSV"


# ---------------------------------------------------------------- item 6: the same reading

TRICKY = ("\ufeff# recorded on the rig\r\n"
          't [s],v(body) [m/s],"v(in,1) [V]",note\r\n'
          "\r\n"
          "0,0.5,1,a\r"
          "1e-3, 1.5 ,2,b\x0c"            # a form feed ends a line, as str.splitlines says
          '2e-3,-0.5,"3",c\u2028'
          "# a comment\n"
          "3e-3,1_0,4,d\n"
          "4e-3,1e-300,5")


@pytest.mark.parametrize("chunk", [1, 2, 3, 7, 1 << 20])
def test_table_reads_the_same_at_any_chunk(monkeypatch, tmp_path, chunk):
    """Lines split where the old reader split them (str.splitlines), across chunk ends too."""
    from netsim.read import csvio

    monkeypatch.setattr(csvio, "CHUNK", chunk)
    p = write(tmp_path, TRICKY)
    t, v, tu, vu = read_table(p)
    assert t.tolist() == [0.0, 1e-3, 2e-3, 3e-3, 4e-3] and v.tolist() == [0.5, 1.5, -0.5, 10.0, 1e-300]
    assert (tu, vu) == ("s", "m/s")
    assert read_table(p, value="v(in,1)")[1].tolist() == [1.0, 2.0, 3.0, 4.0, 5.0]
    bad = write(tmp_path, TRICKY.replace("1_0", "1..0"), "bad.csv")
    with pytest.raises(TableError) as e:
        read_table(bad)
    assert (e.value.line, e.value.message) == (8, "non-numeric value '1..0' in column 'v(body) [m/s]'")
    back = write(tmp_path, TRICKY.replace("3e-3", "1e-4"), "back.csv")
    with pytest.raises(TableError) as e:
        read_table(back)
    assert (e.value.line, e.value.message) == (8, "time decreases (0.0001 after 0.002)")
    inf = write(tmp_path, TRICKY.replace(" 1.5 ", "1e999").replace("1_0", "x"), "inf.csv")
    with pytest.raises(TableError) as e:   # the first bad row counts, whatever kind of bad
        read_table(inf)
    assert (e.value.line, e.value.message) == (5, "non-finite value '1e999' in column 'v(body) [m/s]'")
    utf = write(tmp_path, TRICKY.encode("utf-8").replace(b"1_0", b"1\xe2\x82"), "utf.csv")
    with pytest.raises(TableError) as e:
        read_table(utf)
    assert e.value.line is None and e.value.message == (
        f"cannot read table file '{utf}': 'utf-8' codec can't decode bytes in position 126-127:"
        " invalid continuation byte")                  # as bytes.decode("utf-8-sig") says
    assert TRICKY.encode("utf-8")[3:].index(b"1_0") + 1 == 126      # after the byte order mark


@pytest.mark.parametrize("chunk", [1, 3, 1 << 20])
def test_measured_reads_the_same_at_any_chunk(monkeypatch, tmp_path, chunk):
    """Universal newlines (a form feed is not a line break here), decimal commas, empty cells
    (NaN), quotes, comments, and the errors at their lines."""
    from netsim.read import csvio

    monkeypatch.setattr(csvio, "CHUNK", chunk)
    text = ("\ufefftime [ms];acc [m/s^2];x\r\n# c\r0,5;1;\n\n1,5;\x0c2;\"3,5\"\n2,5; -1 ;4\n")
    m = read_measured(write(tmp_path, text))
    assert m.t.tolist() == [0.0005, 0.0015, 0.0025] and m.time_column == "time"
    assert m.columns["acc"].tolist() == [1.0, 2.0, -1.0]
    assert np.isnan(m.columns["x"][0]) and m.columns["x"][1:].tolist() == [3.5, 4.0]
    with pytest.raises(InputError) as e:
        read_measured(write(tmp_path, text.replace(" -1 ", "abc"), "bad.csv"))
    assert e.value.pos.line == 6 and e.value.message == "column 'acc': not a number: 'abc'"
    with pytest.raises(InputError) as e:
        read_measured(write(tmp_path, text.replace(" -1 ;4", "1"), "short.csv"))
    assert e.value.pos.line == 6 and e.value.message == "row has 2 fields, the header 3"
    # too few rows is said first, even where a row or the header is wrong too
    for few in ("t,t\n0,1\n", "t,acc\n0,x\n", "# c\n\nt,acc\n0,1\n"):
        with pytest.raises(InputError, match="at least two data rows"):
            read_measured(write(tmp_path, few, "few.csv"))
    with pytest.raises(InputError, match="two columns of the same name") as e:
        read_measured(write(tmp_path, "# c\nt,t\n0,1\n1,2\n", "dup.csv"))
    assert e.value.pos.line == 2


def test_long_cells_are_quoted_short(tmp_path):
    """A cell of a megabyte was quoted whole in the message."""
    junk = "x" * 1_000_000
    with pytest.raises(TableError) as e:
        read_table(write(tmp_path, f"t,v\n0,1\n1,{junk}\n"))
    assert e.value.line == 3 and len(str(e.value)) < 200 and "xxx..." in str(e.value)
    with pytest.raises(InputError) as e:
        read_measured(write(tmp_path, f"t,v\n0,1\n1,{junk}\n", "m.csv"))
    assert e.value.pos.line == 3 and len(e.value.message) < 200


# ---------------------------------------------------------------- item 7: the output grid

def _grid_netlist(stop, step, probes):
    return RC.replace("probes: [v(b)]", "probes: [" + ", ".join(probes) + "]").replace(
        "transient: {stop: 5 ms, step: 0.1 ms}", f"transient: {{stop: {stop}, step: {step}}}")


def test_grid_bounded_by_memory_with_its_probes():
    """4e7 points x 9 probes (3.2 GB of results) passed the old cap of 5e7 points."""
    probes = ["v(a)", "v(b)", '"v(a,b)"', "f(R1)", "f(C1)", "f(V)", "x(C1)", "x(R1)", "x(V)"]
    text = _grid_netlist("40 s", "1 us", probes)
    with pytest.raises(InputError) as e:
        netsim.loads(text, "g.yaml")
    err = e.value
    line = text.splitlines().index(next(ln for ln in text.splitlines() if "transient:" in ln)) + 1
    assert (err.pos.line, err.pos.col) == (line, text.splitlines()[line - 1].index("1 us") + 1)
    assert err.message == (
        "transient: 40,000,001 output points × 9 probes would need 3.2 GB of memory for the"
        " results alone (4e+08 values of 8 bytes, the times included); netsim holds at most 2e+08"
        " values (1.6 GB): at most 20,000,000 points with 9 probes")
    assert err.hint == "use a step of at least 2.01e-06 s, or fewer probes"
    # the hint's step fits
    netsim.loads(_grid_netlist("40 s", "2.01 us", probes), "g.yaml")
    # with one probe the same grid is 0.64 GB and allowed
    net = netsim.loads(_grid_netlist("40 s", "1 us", ["v(b)"]), "g.yaml")
    assert results.check_size(40_000_001, len(net.probes)) is None


def test_check_size():
    assert results.MAX_CELLS == 200_000_000
    assert results.check_size(100_000_000, 1) is None
    assert results.check_size(200_000_000, 0) is None
    msg = results.check_size(100_000_001, 1)
    assert "1.6 GB" in msg and "at most 100,000,000 points with 1 probe" in msg
    assert "at most 40,000,000 points with 4 probes" in results.check_size(10**9, 4)


def test_grid_too_large_on_the_command_line(tmp_path):
    (tmp_path / "g.yaml").write_text(_grid_netlist("400 s", "1 us", ["v(a)", "v(b)"]))
    status, _, err = run(["run", "g.yaml", "--out", "res"], tmp_path)
    assert status == 2 and len(err.splitlines()) == 1
    assert err.startswith("g.yaml:10:34: error: transient: 400,000,001 output points × 2 probes"
                          " would need 9.6 GB of memory")
    assert "at most 66,666,666 points with 2 probes" in err and not (tmp_path / "res").exists()


# ---------------------------------------------------------------- item 7: the CSV

SPECIAL = [0.0, -0.0, 1e-5, 1e16, 1e-300, 5e-324, float("nan"), float("inf"), float("-inf"), 0.1,
           1 / 3, 123456789012345680.0, 1e22, 2.5, -1.5e-7]


@pytest.mark.parametrize("block", [1, 4, 1 << 16])
def test_csv_text_is_unchanged_at_any_block(monkeypatch, tmp_path, block):
    monkeypatch.setattr(results, "CSV_BLOCK", block)
    t = np.arange(len(SPECIAL)) * 1e-3
    v = np.array([SPECIAL, SPECIAL[::-1]])
    res = TransientResult("x", "x", t, ["v(in,1)", "f(K1)"], ["V", "N"], v)
    path = res.to_csv(tmp_path / "x.csv")
    rows = [f"{a!r},{b!r},{c!r}" for a, b, c in zip(t.tolist(), SPECIAL, SPECIAL[::-1])]
    assert Path(path).read_bytes() == ('t [s],"v(in,1) [V]",f(K1) [N]\n' + "\n".join(rows) + "\n").encode()
    one = TransientResult("x", "x", t[:2], [], [], np.zeros((0, 2))).to_csv(tmp_path / "none.csv")
    assert Path(one).read_text() == "t [s]\n0.0\n0.001\n"


def test_csv_is_written_in_blocks():
    """Writing made a copy of the whole table (vstack) besides the result: 40 MB here."""
    n, k = 1_000_000, 4
    res = TransientResult("x", "x", np.arange(n) * 1e-6, [f"v(n{i})" for i in range(k)], ["V"] * k,
                          np.random.default_rng(0).standard_normal((k, n)))
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        path, peak = peak_of(lambda: res.to_csv(os.path.join(d, "x.csv")))
        with open(path) as fh:
            assert sum(1 for _ in fh) == n + 1
    assert peak < 12e6, f"peak {peak / 1e6:.1f} MB writing {n * (k + 1) * 8 / 1e6:.0f} MB of results"


def test_failed_csv_write_leaves_no_file(tmp_path):
    """Streaming still goes through the temporary: a write that fails part way (the file size
    limit here) leaves neither the CSV nor the temporary."""
    code = ("import resource, signal, numpy as np\n"
            "from netsim.model.results import TransientResult\nfrom netsim.errors import InputError\n"
            "signal.signal(signal.SIGXFSZ, signal.SIG_IGN)\n"
            "resource.setrlimit(resource.RLIMIT_FSIZE, (1 << 20, 1 << 20))\n"
            "r = TransientResult('x', 'x', np.arange(200000) * 1e-3, ['v(a)'], ['V'],"
            " np.ones((1, 200000)) / 3)\n"
            "try:\n    r.to_csv('out.csv')\nexcept InputError as e:\n    print(e.message)\n")
    status, out, _ = run(None, tmp_path, code=code)
    assert status == 0 and out.strip() == "cannot write 'out.csv': the file is too large"
    assert os.listdir(tmp_path) == []


def test_table_run_end_to_end(tmp_path):
    """A table read by the new reader drives a run as before (values in SI from its units)."""
    write(tmp_path, "# drive\nt [ms],u [mV]\n0,0\n1,1000\n5,1000\n", "drive.csv")
    (tmp_path / "n.yaml").write_text(NETLIST.replace("FILE", "drive.csv"))
    net = netsim.load(tmp_path / "n.yaml")
    wave = net.elements["V"].waveform
    assert math.isclose(wave(0.5e-3), 0.5) and math.isclose(wave(3e-3), 1.0)
