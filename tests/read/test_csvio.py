"""netsim.read.csvio: the one CSV dialect, its header splitter, header row, bounded reading and writers."""
import csv
import io

import numpy as np
import pytest

from netsim.read import csvio


def test_split_header_takes_the_last_bracketed_unit():
    assert csvio.split_header(" v(body) [m/s] ") == ("v(body)", "m/s")
    assert csvio.split_header("t[s]") == ("t", "s")
    assert csvio.split_header("force") == ("force", None)
    assert csvio.split_header("x [ ]") == ("x", None)
    assert csvio.split_header("a [N*s/m]") == ("a", "N*s/m")


def test_header_row_sniffs_the_delimiter_and_reports_its_line():
    lines = iter([(3, "t [s];acc_z [m/s^2]"), (4, "0;1")])
    assert csvio.header_row(lines, None) == (3, ["t [s]", "acc_z [m/s^2]"], ";")
    assert csvio.header_row(iter([(1, "a,b")]), ",") == (1, ["a", "b"], ",")
    assert csvio.header_row(iter([])) is None

    def error(lineno, exc):
        return ValueError(f"line {lineno}: {exc}")

    huge = '"' + "x" * 200_000 + '"'                  # beyond the csv module's field limit
    with pytest.raises(ValueError, match="^line 2: field larger than field limit"):
        csvio.header_row(iter([(2, huge)]), ",", error)


def test_read_csv_owes_a_decoding_error_before_the_callers_mistake(tmp_path):
    p = tmp_path / "x.csv"
    p.write_bytes(b"t,x\nword,1\n" + b"0,\xff\n")

    def parse(lines):
        next(iter(lines))
        raise KeyError("the caller's mistake")

    with pytest.raises(csvio.ReadError) as e:
        csvio.read_csv(p, parse, mistake=KeyError)
    assert e.value.kind == "decode"


@pytest.mark.parametrize("block", [1, 3, 1 << 16])
def test_write_columns_is_the_csv_writers_text_at_any_block(block):
    t = np.array([0.0, 1e-3, 2.5e-3])
    v = [np.array([1 / 3, float("nan"), -0.0]), np.array([1e22, float("inf"), 5e-324])]
    fh = io.StringIO()
    csvio.write_columns(fh, ["t [s]", "v(in,1) [V]", "f(K1) [N]"], [t, *v], block)
    ref = io.StringIO()
    w = csv.writer(ref, lineterminator="\n")
    w.writerow(["t [s]", "v(in,1) [V]", "f(K1) [N]"])
    w.writerows([repr(float(x)) for x in row] for row in np.array([t, *v]).T)
    assert fh.getvalue() == ref.getvalue()
    assert csvio.csv_line(["a b", "c,d"]) == 'a b,"c,d"\n'
