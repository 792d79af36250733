"""Hardening of netsim's input (issue "Hardening", items 21, 22 and the netlist file itself).

- Item 21: a character YAML does not allow, and bytes that are not UTF-8, are reported at their
  true line and column on one line; user text quoted in a message (a YAML escape can put a
  newline, or a terminal's escape sequence, into a value) is shown escaped.
- Item 22: a netlist may name any file (a table's `file:`); `confine=` keeps a server's
  netlists inside one folder (symbolic links followed: a link to /dev/zero is outside too);
  files' contents are echoed in messages only as short escaped excerpts
  (`netsim.errors.excerpt`). (Tables that are devices, pipes or folders: the table reader's,
  tests/read/test_files_read_and_written.py.)
- The netlist file: a device, FIFO or directory is refused before anything is read, and at
  most `netsim.read.yamlpos.MAX_BYTES` bytes are read, counted as they are read.

Each test fails on the code before these changes. Command-line cases run in a subprocess under
a time limit and a 2 GiB address-space limit (the old code read /dev/zero until memory ran out,
or blocked on a FIFO for ever).
"""
from __future__ import annotations

import os
import resource
import subprocess
import sys
from pathlib import Path

import pytest

import netsim
from netsim.model import netlist
from netsim.read import yamlpos
from netsim.errors import InputError

SRC = Path(netsim.__file__).resolve().parent.parent      # the netsim under test
GOOD = ("netsim: 1\nname: t\ndomain: electrical\nelements:\n"
        "  R1: {type: resistor, nodes: [a, 0], R: 1}\n"
        "  C1: {type: capacitor, nodes: [a, 0], C: 1 uF}\n")


def errors(text: str, file: str = "f.yaml", **kw) -> list:
    """The error lines of loading `text` (the test fails if it loads)."""
    with pytest.raises(InputError) as exc:
        netlist.loads(text, file=file, **kw)
    return exc.value.lines()


def both_readers(text: str) -> list:
    """The error lines of the YAML text, the same from the fast and the full reader."""
    with pytest.raises(InputError) as a:
        yamlpos.load_text(text, "f.yaml")
    with pytest.raises(InputError) as b:
        yamlpos._stream(text, "f.yaml")
    assert a.value.lines() == b.value.lines()
    return a.value.lines()


def _limits():
    resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))


def cli(*args, cwd=None, timeout=30):
    """(status, stderr) of `python -m netsim ARGS`, under a time and a memory limit."""
    env = dict(os.environ, PYTHONPATH=str(SRC), MPLBACKEND="Agg")
    env.pop("NETSIM_DEBUG", None)
    try:
        p = subprocess.run([sys.executable, "-m", "netsim", *map(str, args)], capture_output=True,
                           text=True, env=env, cwd=cwd, timeout=timeout, preexec_fn=_limits)
    except subprocess.TimeoutExpired:
        pytest.fail(f"netsim {' '.join(map(str, args))} did not finish within {timeout} s")
    assert "Traceback" not in p.stderr and "internal error" not in p.stderr, p.stderr
    return p.returncode, p.stderr


def table_netlist(file: str) -> str:
    return ("netsim: 1\nname: t\ndomain: electrical\nelements:\n"
            f"  V: {{type: voltage_source, nodes: [a, 0], waveform: {{shape: table, file: {file}}}}}\n"
            "  R1: {type: resistor, nodes: [a, 0], R: 1}\n")


# ---------------------------------------------------------------- item 21: positions, one line

def test_control_character_at_its_line_and_column():
    """A control character on line 5: reported there, on one line (was 1:1 with a second
    line `in "<unicode string>", position 112`)."""
    text = GOOD.replace("R: 1}", "R: 1\x01}")
    assert both_readers(text) == [
        "f.yaml:5:43: error: YAML syntax: unacceptable character #x0001: control characters are"
        " not allowed (write it as an escape in a double-quoted string, or delete it)"]


@pytest.mark.parametrize("head, line, col", [
    ("title: µΩ µΩ\n", 2, 6),             # libyaml counts bytes: the column is in characters
    ("title: 'a\r\n  b'\n", 3, 6),        # CR LF is one line break
    ("title: 'a\x85b\u2028c'\n", 4, 6),   # NEL and LS break lines for YAML
    ("\ufeffa: 1\n", 2, 6),               # a byte order mark
])
def test_control_character_after_multibyte_text_and_other_breaks(head, line, col):
    lines = both_readers(head + "x: 1 \x1b\n")
    assert lines[0].startswith(f"f.yaml:{line}:{col}: error: YAML syntax: unacceptable character #x001b")
    assert len(lines) == 1 and "\n" not in lines[0]


def test_control_character_on_the_first_line_of_a_bom_file():
    assert both_readers("\ufeffa: \x02\n")[0].startswith("f.yaml:1:4: ")


def test_lone_surrogate_is_an_input_error():
    """Text (from the API) holding a lone surrogate: an input error at it, not a crash."""
    assert both_readers("a: 1\nb: x\ud800\n") == [
        "f.yaml:2:5: error: not valid text: a lone surrogate (U+D800) is not a character"]


@pytest.mark.parametrize("bad, line, col", [
    (b"\xff", 5, 33),            # an invalid start byte
    (b"\xc3(", 5, 33),           # an invalid continuation byte
    (b"\xe2\x82", 7, 1),         # truncated at the end of the file
])
def test_invalid_utf8_at_the_first_bad_byte(tmp_path, bad, line, col):
    if line == 7:
        data = GOOD.encode() + bad
    else:
        data = GOOD.encode().replace(b"[a,", b"[a" + bad + b",", 1)
    path = tmp_path / "bad.yaml"
    path.write_bytes(data)
    with pytest.raises(InputError) as exc:
        netlist.load(str(path))
    (msg,) = exc.value.lines()
    assert msg.startswith(f"{path}:{line}:{col}: error: not UTF-8 text (byte"), msg
    status, stderr = cli("check", path)
    assert status == 2 and stderr.splitlines() == [msg]


def test_invalid_utf8_after_multibyte_text(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_bytes(GOOD.replace("name: t", "name: t\ntitle: µµ").encode() + b"title2: \xb5\n")
    with pytest.raises(InputError) as exc:
        netlist.load(path)
    assert exc.value.pos == (str(path), 8, 9)


@pytest.mark.parametrize("value, shown", [
    ('"electrical\\n"', "'electrical\\n'"),
    ('"\\e[31mred"', "'\\x1b[31mred'"),
    ('"elec\\ttrical"', "'elec\\ttrical'"),
    ('"electrical\\u200b"', "'electrical\\u200b'"),
])
def test_user_text_in_messages_is_escaped(value, shown):
    """A YAML escape puts a newline (or ESC, a tab, an invisible character) into a value; the
    message quotes it escaped, on one line."""
    lines = errors(GOOD.replace("domain: electrical", f"domain: {value}"))
    assert len(lines) == 1 and lines[0].isprintable(), lines
    assert f"unknown domain {shown}" in lines[0]


def test_did_you_mean_with_a_newline_in_the_name():
    lines = errors(GOOD.replace("type: resistor", 'type: "resistr\\n"'))
    assert lines == ["f.yaml:5:14: error: element R1: unknown element type 'resistr\\n'"
                     " (did you mean 'resistor'?)"]


def test_every_line_on_stderr_is_one_line(tmp_path):
    path = tmp_path / "nl.yaml"
    path.write_text(GOOD.replace("nodes: [a, 0]", 'nodes: [a, 0], "x\\ny\\rz": 1', 1))
    status, stderr = cli("check", path)
    assert status == 2
    assert stderr.splitlines() == [f"{path}:5:39: error: element R1: 'resistor' has no key"
                                   " 'x\\ny\\rz' (keys: R, current, domain, nodes, type)"]


def test_escape_and_excerpt():
    from netsim.errors import escape, excerpt

    assert escape("µF Ω a\\b") == "µF Ω a\\b"
    assert escape("a\nb\r\t\x1b\x7f\u2028\ufeff\ud800\U000e0001") == \
        "a\\nb\\r\\t\\x1b\\x7f\\u2028\\ufeff\\ud800\\U000e0001"
    assert excerpt("root:x:0:0:root:/root:/bin/bash,daemon:x:1:1:daemon") == \
        "root:x:0:0:root:/root:/bin/bash,daemon:x..."
    assert len(excerpt("x" * 1000)) == 43 and excerpt("short") == "short"
    assert excerpt("\n" * 100, 10) == "\\n" * 5 + "..."
    assert excerpt("ab\x00cd", 3) == "ab..."                # an escape is never cut in half
    assert excerpt("abc", 3) == "abc"


# ---------------------------------------------------------------- item 22: files a netlist reads

@pytest.fixture
def folder(tmp_path):
    """A playground folder with a table in it, and a secret outside it."""
    inner = tmp_path / "play"
    inner.mkdir()
    (inner / "drive.csv").write_text("t [s],v [V]\n0,0\n1,1\n")
    (tmp_path / "secret.csv").write_text("t [s],v [V]\n0,0\n1,2\n")
    return inner


def test_confine_allows_files_inside(folder):
    net = netlist.loads(table_netlist("drive.csv"), confine=folder)
    assert net.confine == os.path.realpath(folder) and net.base_dir == str(folder)
    (folder / "net.yaml").write_text(table_netlist("drive.csv"))
    assert netlist.load(folder / "net.yaml", confine=folder).elements["V"].waveform is not None


@pytest.mark.parametrize("name", ["../secret.csv", "/etc/passwd", "'{folder}/../secret.csv'",
                                  "link.csv", "dirlink/secret.csv", "zero.csv", "/dev/zero"])
def test_confine_refuses_files_outside(folder, name):
    """Outside the folder, by `..`, an absolute path, or a symbolic link: an input error at
    `file:`, which shows the name as written, not where the link leads."""
    (folder / "link.csv").symlink_to(folder.parent / "secret.csv")
    (folder / "zero.csv").symlink_to("/dev/zero")
    (folder / "dirlink").symlink_to(folder.parent)
    name = name.format(folder=folder)
    lines = errors(table_netlist(name), confine=folder)
    shown = name.strip("'")
    assert lines == [f"f.yaml:5:75: error: table file '{shown}' is outside the folder this"
                     " netlist may read (name a file in the netlist's own folder)"]
    (folder / "net.yaml").write_text(table_netlist(name))
    with pytest.raises(InputError) as exc:
        netlist.load(folder / "net.yaml", confine=folder)
    assert exc.value.lines() == [f"{folder / 'net.yaml'}:5:75:" + lines[0].split(":", 3)[3]]


def test_confine_with_a_base_outside_and_an_integer_name(folder, tmp_path):
    """`file: 0` names the file `0`; a `base` outside the folder does not widen it."""
    (tmp_path / "0").write_text("t [s],v [V]\n0,0\n1,1\n")
    assert netlist.loads(table_netlist("0"), base=tmp_path).elements["V"].waveform is not None
    assert "table file '0' is outside" in errors(table_netlist("0"), base=tmp_path, confine=folder)[0]


def test_base_for_text(folder, tmp_path):
    """`base` resolves the file names of a netlist given as text."""
    assert netlist.loads(table_netlist("drive.csv"), base=folder).base_dir == str(folder)
    assert "not found" in errors(table_netlist("drive.csv"), base=tmp_path)[0]


def test_network_file_path(folder):
    net = netlist.loads(GOOD, confine=folder)
    assert net.file_path("drive.csv", net.where()) == os.path.realpath(folder / "drive.csv")
    with pytest.raises(InputError, match="outside the folder"):
        net.file_path("../secret.csv", net.where())
    assert netlist.loads(GOOD, base=folder).file_path("../x", None) == str(folder / "../x")


def test_confined_path():
    from netsim.errors import Pos

    assert netlist.confined_path("/usr/bin/../lib", "/usr", None) == os.path.realpath("/usr/lib")
    with pytest.raises(InputError) as exc:
        netlist.confined_path("/usrx/a", "/usr", Pos("f", 2, 3))
    assert exc.value.pos == ("f", 2, 3)


# ---------------------------------------------------------------- the netlist file itself

@pytest.mark.parametrize("path, kind", [("/dev/zero", "a character device"),
                                        ("/dev/null", "a character device")])
def test_netlist_that_is_a_device(path, kind):
    status, stderr = cli("check", path, timeout=20)
    assert status == 2
    assert stderr.splitlines() == [f"{path}: error: cannot read file: it is {kind}, not a regular file"]


def test_netlist_that_is_a_fifo_or_a_directory(tmp_path):
    os.mkfifo(tmp_path / "pipe.yaml")
    status, stderr = cli("check", tmp_path / "pipe.yaml", timeout=20)
    assert status == 2 and stderr.splitlines() == [
        f"{tmp_path / 'pipe.yaml'}: error: cannot read file: it is a named pipe, not a regular file"]
    status, stderr = cli("run", tmp_path, "--out", tmp_path / "out", timeout=20)
    assert status == 2 and "it is a directory, not a regular file" in stderr


def test_read_file_counts_the_bytes_it_reads(tmp_path):
    """A file may say it is smaller than it is (/proc reports 0 bytes): the limit holds."""
    proc = Path("/proc/self/maps")
    if not proc.exists() or os.stat(proc).st_size:
        pytest.skip("needs a /proc file that reports size 0")
    with pytest.raises(InputError, match="larger than 100 bytes"):
        yamlpos.read_file(proc, limit=100)
    (tmp_path / "a.yaml").write_text("x" * 200)
    with pytest.raises(InputError, match=r"larger than 100 bytes") as exc:
        yamlpos.read_file(tmp_path / "a.yaml", limit=100)
    assert exc.value.pos == (str(tmp_path / "a.yaml"), 1, 1)
    assert yamlpos.read_file(tmp_path / "a.yaml", limit=200) == "x" * 200


def test_oversized_netlist_is_refused(tmp_path, monkeypatch):
    monkeypatch.setattr(yamlpos, "MAX_BYTES", 1000)
    path = tmp_path / "big.yaml"
    path.write_text(GOOD + "# " + "x" * 1000 + "\n")
    with pytest.raises(InputError, match="larger than 1000 bytes"):
        netlist.load(path)
    path.write_text(GOOD)
    assert netlist.load(path).name == "t"
