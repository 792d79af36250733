"""Hardening of `netsim sweep` (issue "Hardening", items 17-19): resuming from a damaged
results file, resuming without the plan, and no process outliving a killed sweep.

17. `--resume` reads the results file without changing it first; a line that is not UTF-8,
    not a row of this sweep (cells, point number, parameter values of the plan, numbers,
    status) or a second row of a point is skipped with a warning naming FILE:LINE, kept byte
    for byte in NAME_sweep.skipped, and its point run again; a header cut short starts the
    sweep anew (nothing is "another sweep" that is only a torn header); a file that is not
    this sweep's is refused and left as it is.
18. `--resume` without the plan file, with rows to keep, refuses (exit 2, naming the plan
    file) and changes nothing.
19. The pool workers (and the multiprocessing resource tracker) end when the sweep's
    process is killed with SIGKILL; and the issue's acceptance check: kill -9 at random
    points of sweeps, resume, and the results are those of an uninterrupted sweep, each
    point once, with no file left over and no process left behind (5 sweeps; 20 with
    NETSIM_LONG_TESTS=1).
"""
from __future__ import annotations

import csv
import io
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
import uuid
from contextlib import redirect_stdout
from pathlib import Path

import pytest

import netsim
from netsim.cli.main import main

PKG_ROOT = Path(netsim.__file__).resolve().parents[1]        # the netsim under test
NETLIST = str(PKG_ROOT / "netlists" / "rail2dof_mech.yaml")
SMALL = ["--vary", "b1=30,60", "--vary", "k1=300,400", "--metric", "rms a(body)"]   # 4 points
NAME = "rail2dof_mech_sweep"
TIMING = ("seconds", "finished", "worker")
TAG = "NETSIM_TEST_TAG"
LONG = os.environ.get("NETSIM_LONG_TESTS") == "1"


def _sweep(out, *extra, jobs="1"):
    """`netsim sweep` of the 4-point sweep in this process -> (exit status, JSON report or None)."""
    buf = io.StringIO()
    with redirect_stdout(buf):
        code = main(["sweep", NETLIST, *SMALL, "--jobs", jobs, "--out", str(out), "--quiet", "--json", *extra])
    try:
        return code, json.loads(buf.getvalue())
    except ValueError:
        return code, None


def _rows(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    """A finished 4-point sweep: its folder (copied by each test before damaging it)."""
    out = tmp_path_factory.mktemp("done")
    code, rep = _sweep(out)
    assert code == 0 and rep["ran"] == 4
    return out


@pytest.fixture
def copy(done, tmp_path):
    out = tmp_path / "sw"
    shutil.copytree(done, out)
    return out


def _lines(out) -> list:
    return (out / f"{NAME}.csv").read_bytes().split(b"\n")


def _set_lines(out, lines):
    (out / f"{NAME}.csv").write_bytes(b"\n".join(lines))


def _check_complete(out, done):
    """Every point once, with the numbers of the undamaged sweep; the file is UTF-8 CSV."""
    rows = _rows(out / f"{NAME}.csv")
    assert [int(r["point"]) for r in rows] == [0, 1, 2, 3]
    ref = _rows(done / f"{NAME}.csv")
    keep = [c for c in ref[0] if c not in TIMING]
    assert [[r[c] for c in keep] for r in rows] == [[r[c] for c in keep] for r in ref]
    return rows


# ------------------------------------------------------------------ item 17: damaged results


def test_a_line_that_is_not_utf8_is_skipped_named_kept_and_rerun(copy, done, capsys):
    lines = _lines(copy)
    finished = {int(r["point"]): r["finished"] for r in _rows(done / f"{NAME}.csv")}
    raw = lines[3].replace(b",ok,", b",o\xff\xfek,")        # line 4: the row of point 2
    lines[3] = raw
    _set_lines(copy, lines)
    code, rep = _sweep(copy, "--resume")
    err = capsys.readouterr().err
    assert code == 0, err
    assert f"{NAME}.csv:4: warning: not UTF-8 text (byte 0xff" in err and "point 2 runs again" in err
    assert "internal error" not in err
    assert rep["ran"] == 1 and rep["skipped"] == 3
    rows = _check_complete(copy, done)
    for r in rows:                                       # the other rows are kept, not recomputed
        assert (r["finished"] == finished[int(r["point"])]) == (r["point"] != "2")
    assert (copy / f"{NAME}.skipped").read_bytes() == raw + b"\n"     # never lost
    assert len(rep["warnings"]) == 1 and rep["warnings"][0] in err
    code, rep = _sweep(copy, "--resume")                 # once repaired, nothing more to say
    assert code == 0 and rep["ran"] == 0 and "warning" not in capsys.readouterr().err
    assert (copy / f"{NAME}.skipped").read_bytes() == raw + b"\n"


def test_a_superscript_in_the_point_column_is_skipped_and_rerun(copy, done, capsys):
    lines = _lines(copy)
    lines[2] = "²".encode() + lines[2][1:]                # "1,..." -> "²,...": '²'.isdigit() is True
    _set_lines(copy, lines)
    code, rep = _sweep(copy, "--resume")
    err = capsys.readouterr().err
    assert code == 0, err
    assert f"{NAME}.csv:3: warning: the point '²' is not a point number" in err
    assert rep["ran"] == 1 and rep["skipped"] == 3
    _check_complete(copy, done)
    assert (copy / f"{NAME}.skipped").read_bytes() == lines[2] + b"\n"


def _cell(j, value):
    """A damage: cell j of the row becomes `value` (bytes)."""
    def damage(line):
        cells = line.split(b",")
        cells[j] = value
        return b",".join(cells)
    return damage


@pytest.mark.parametrize("damage, reason", [
    (lambda ln: ln + b",extra", "10 cells where the header has 9"),
    (_cell(1, b"31.0"), "its b1 [N*s/m] is '31.0', where point 1 of the plan has 30.0"),
    (_cell(2, b""), "its k1 [N/m] is '', where point 1 of the plan has 400.0"),
    (_cell(4, b"fine"), "its status is 'fine', not ok or error"),
    (_cell(3, "1.2²".encode()), "its rms a(body) [m/s^2] is '1.2²', not a number"),
    (_cell(7, b"yesterday"), "its finished is 'yesterday', not a number"),
    (_cell(0, b"7"), "point 7 is not in this sweep of 4 points (0 to 3)"),
    (_cell(0, b"-1"), "the point '-1' is not a point number"),
    (_cell(4, b'"ok'), "not a row of CSV cells"),
    (lambda ln: b"\0" * len(ln), "1 cells where the header has 9"),       # zeros after a crash
])
def test_a_malformed_row_is_skipped_with_its_line_and_reason(copy, done, capsys, damage, reason):
    lines = _lines(copy)
    lines[2] = damage(lines[2])                          # line 3: the row of point 1
    _set_lines(copy, lines)
    code, rep = _sweep(copy, "--resume")
    err = capsys.readouterr().err
    assert code == 0, err
    assert f"{NAME}.csv:3: warning: {reason}" in err
    assert rep["ran"] == 1 and rep["skipped"] == 3
    _check_complete(copy, done)
    assert (copy / f"{NAME}.skipped").read_bytes() == lines[2] + b"\n"


def test_a_second_row_of_a_point_is_skipped_and_the_first_kept(copy, done, capsys):
    lines = _lines(copy)
    dup = lines[1].replace(b",ok,", b",ok,", 1)[:-1] + b"9"       # point 0 again, another worker
    lines.insert(len(lines) - 1, dup)
    _set_lines(copy, lines)
    code, rep = _sweep(copy, "--resume")
    err = capsys.readouterr().err
    assert code == 0, err
    assert f"{NAME}.csv:6: warning: a second row of point 0 (the first is on line 2" in err
    assert "point 0 keeps its row of line 2" in err
    assert rep["ran"] == 0 and rep["skipped"] == 4
    rows = _check_complete(copy, done)
    assert rows[0]["worker"] == _rows(done / f"{NAME}.csv")[0]["worker"]


def test_a_torn_last_row_is_dropped_with_a_note(copy, done, capsys):
    data = (copy / f"{NAME}.csv").read_bytes()
    (copy / f"{NAME}.csv").write_bytes(data[:-20])        # killed while writing point 3's row
    code, rep = _sweep(copy, "--resume")
    err = capsys.readouterr().err
    assert code == 0 and rep["ran"] == 1 and rep["skipped"] == 3, err
    assert f"{NAME}.csv:5: note: the last line is cut short" in err and "point 3 runs again" in err
    _check_complete(copy, done)
    assert not (copy / f"{NAME}.skipped").exists()       # a torn row is no result to keep


@pytest.mark.parametrize("cut", [1, 30, -2, -1])
def test_a_torn_header_is_recognised_and_written_anew(copy, done, capsys, cut):
    head = _lines(copy)[0] + b"\n"
    (copy / f"{NAME}.csv").write_bytes(head[:cut])       # killed while writing the header
    code, rep = _sweep(copy, "--resume")
    err = capsys.readouterr().err
    assert code == 0, err
    assert "another sweep" not in err and f"{NAME}.csv:1: note: the header is cut short" in err
    assert rep["ran"] == 4 and rep["skipped"] == 0
    _check_complete(copy, done)


def test_a_file_of_another_sweep_is_refused_and_left_as_it_is(copy, capsys):
    for content in (b"hello, this is not a sweep", b"t [s],x [m]\n0,1\n", b"\xff\xfe\x00p\x00o\n"):
        (copy / f"{NAME}.csv").write_bytes(content)
        code, rep = _sweep(copy, "--resume")
        err = capsys.readouterr().err
        assert code == 2 and "holds the results of another sweep" in err and f"{NAME}.csv" in err, err
        assert "internal error" not in err
        assert (copy / f"{NAME}.csv").read_bytes() == content          # not truncated


@pytest.mark.parametrize("plan", [b'{"netlist": "x", "points": [[1', b'{"netlist": "\xff"}', b"[1, 2]"])
def test_an_unreadable_plan_is_exit_2_naming_it(copy, capsys, plan):
    before = (copy / f"{NAME}.csv").read_bytes()
    (copy / f"{NAME}.json").write_bytes(plan)
    code, rep = _sweep(copy, "--resume")
    err = capsys.readouterr().err
    assert code == 2, err
    assert f"{NAME}.json" in err and "is not a sweep plan" in err and "internal error" not in err
    assert (copy / f"{NAME}.csv").read_bytes() == before and (copy / f"{NAME}.json").read_bytes() == plan


def test_scan_changes_nothing_and_keeps_multiline_errors(tmp_path):
    """A row whose error cell runs over lines (written so by earlier versions) is one row."""
    from netsim.studies.sweep_file import Results

    header = ["point", "b1", "status", "error", "seconds", "finished", "worker"]
    p = tmp_path / "r.csv"
    p.write_bytes(b",".join(h.encode() for h in header) + b'\n0,1.0,error,"two\nlines, here",0.1,5.0,h:1\n'
                  b"1,2.0,ok,,0.1,6.0,h:1\n\xff\n2,3.0,o")
    before = p.read_bytes()
    sc = Results(str(p), header, [(1.0,), (2.0,), (3.0,)]).scan()
    assert p.read_bytes() == before
    assert sorted(sc.rows) == [0, 1] and sc.rows[0]["error"] == "two\nlines, here"
    assert [(b.number, b.reason[:12]) for b in sc.bad] == [(5, "not UTF-8 te")]
    assert sc.torn.number == 6 and sc.torn.point == 2


# ------------------------------------------------------------------ item 18: no plan


def test_resume_without_the_plan_refuses_and_keeps_the_rows(copy, capsys):
    before = (copy / f"{NAME}.csv").read_bytes()
    (copy / f"{NAME}.json").rename(copy / "plan.json")
    for _ in range(2):                                           # refused, and refused again
        code, rep = _sweep(copy, "--resume")
        err = capsys.readouterr().err
        assert code == 2, err
        assert f"{NAME}.json" in err and "is missing" in err and "4 rows" in err and "internal" not in err
        assert (copy / f"{NAME}.csv").read_bytes() == before    # not overwritten
        assert not (copy / f"{NAME}.json").exists()             # no plan made up for the rows
    (copy / "plan.json").rename(copy / f"{NAME}.json")          # the plan back: every row kept
    code, rep = _sweep(copy, "--resume")
    assert code == 0 and rep["ran"] == 0 and rep["skipped"] == 4
    (copy / f"{NAME}.json").unlink()
    (copy / f"{NAME}.csv").unlink()
    code, rep = _sweep(copy, "--resume")                        # nothing to keep: a first run
    assert code == 0 and rep["ran"] == 4 and (copy / f"{NAME}.json").exists()


def test_resume_with_nothing_to_keep_starts_anew_whatever_the_plan(copy, capsys):
    """A header alone (a fresh sweep killed before its plan was replaced) keeps nothing: the
    plan of an older sweep beside it is no reason to refuse."""
    plan = json.loads((copy / f"{NAME}.json").read_text())
    plan["points"] = plan["points"][:2]
    (copy / f"{NAME}.json").write_text(json.dumps(plan))
    (copy / f"{NAME}.csv").write_bytes(_lines(copy)[0] + b"\n")
    code, rep = _sweep(copy, "--resume")
    assert code == 0 and rep["ran"] == 4, capsys.readouterr().err
    assert len(json.loads((copy / f"{NAME}.json").read_text())["points"]) == 4


# ------------------------------------------------------------------ item 19: no orphans


def _tagged(tag: str) -> list:
    """Pids of live (not zombie) processes whose environment holds NETSIM_TEST_TAG=tag."""
    try:
        import psutil
    except ImportError:
        psutil = None
    found = []
    if psutil is not None:
        for p in psutil.process_iter(["status"]):
            try:
                if p.info["status"] != psutil.STATUS_ZOMBIE and p.environ().get(TAG) == tag:
                    found.append(p.pid)
            except (psutil.Error, OSError):
                continue
        return found
    want = f"{TAG}={tag}".encode()
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat", "rb") as fh:
                state = fh.read().rsplit(b")", 1)[1].split()[0]
            with open(f"/proc/{d}/environ", "rb") as fh:
                env = fh.read().split(b"\0")
        except OSError:
            continue
        if state != b"Z" and want in env:
            found.append(int(d))
    return found


needs_proc = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="finds processes in /proc (Linux)")


def _kill_tagged(tag):
    for pid in _tagged(tag):
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass


def _gone(tag, seconds=5.0) -> list:
    """Wait until no process of `tag` lives; returns those still alive after `seconds`."""
    deadline = time.monotonic() + seconds
    while True:
        left = _tagged(tag)
        if not left or time.monotonic() > deadline:
            return left
        time.sleep(0.1)


def _env(tag):
    env = dict(os.environ, **{TAG: tag})
    env["PYTHONPATH"] = str(PKG_ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _start(argv, tag, log, err=subprocess.STDOUT):
    return subprocess.Popen([sys.executable, "-m", "netsim", *argv], env=_env(tag), cwd=str(PKG_ROOT),
                            start_new_session=True, stdout=log, stderr=err)


@needs_proc
def test_workers_die_with_a_parent_killed_by_sigkill(tmp_path):
    tag = uuid.uuid4().hex
    out = tmp_path / "sw"
    csv_path = out / f"{NAME}.csv"
    argv = ["sweep", NETLIST, "--vary", "b1=30:90:200", "--vary", "k1=300,400", "--metric", "rms a(body)",
            "--jobs", "2", "--out", str(out), "--quiet"]
    with open(tmp_path / "log", "wb") as log:
        proc = _start(argv, tag, log)
        try:
            deadline = time.monotonic() + 90
            while time.monotonic() < deadline and proc.poll() is None:
                if csv_path.exists() and csv_path.read_bytes().count(b"\n") >= 4:     # header + 3 rows
                    break
                time.sleep(0.05)
            assert proc.poll() is None, (tmp_path / "log").read_text()
            before = _tagged(tag)
            assert proc.pid in before and len(before) >= 3      # the parent, 2 workers (+ tracker)
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait(timeout=10)
            left = _gone(tag, 5.0)
            assert not left, f"processes left after kill -9 of the sweep: {left} (of {before})"
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            _kill_tagged(tag)


_CHILD = r"""
import os, subprocess, sys, time
grandchild = subprocess.Popen([sys.executable, "-c", sys.argv[1]], stdout=sys.stdout)
print(grandchild.pid, flush=True)
time.sleep(60)
"""
_GRANDCHILD = r"""
import os, sys, time
from netsim.studies.sweep_pool import die_with_parent
sys.platform = "darwin"            # no prctl: the watching thread alone must end it
die_with_parent(os.getppid())
print("ready", flush=True)
time.sleep(60)
"""


@needs_proc
def test_the_fallback_watcher_ends_a_worker_whose_parent_died(tmp_path):
    tag = uuid.uuid4().hex
    log_path = tmp_path / "log"
    with open(log_path, "wb") as log:
        child = subprocess.Popen([sys.executable, "-c", _CHILD, _GRANDCHILD], env=_env(tag), stdout=log,
                                 stderr=subprocess.STDOUT, start_new_session=True)
        try:
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline:
                text = log_path.read_text()
                if ("ready" in text and any(w.isdigit() for w in text.split())) or "Error" in text:
                    break
                time.sleep(0.05)
            assert "ready" in text, text
            grandchild = next(int(w) for w in text.split() if w.isdigit())
            assert grandchild in _tagged(tag)
            os.kill(child.pid, signal.SIGKILL)
            child.wait(timeout=10)
            assert not _gone(tag, 3.0)
        finally:
            if child.poll() is None:
                child.kill()
                child.wait()
            _kill_tagged(tag)


@needs_proc
def test_the_kernel_is_told_to_kill_a_worker_with_its_parent():
    code = ("import ctypes, os; from netsim.studies.sweep_pool import die_with_parent; die_with_parent(os.getppid());"
            " v = ctypes.c_int(0); ctypes.CDLL(None).prctl(2, ctypes.byref(v), 0, 0, 0); print(v.value)")
    res = subprocess.run([sys.executable, "-c", code], env=_env("none"), capture_output=True, text=True,
                         timeout=60)
    assert res.returncode == 0 and res.stdout.split() == [str(int(signal.SIGKILL))], res.stderr


def test_a_worker_whose_parent_is_already_gone_ends_at_once():
    code = "from netsim.studies.sweep_pool import die_with_parent; die_with_parent(1); print('alive')"
    res = subprocess.run([sys.executable, "-c", code], env=_env("none"), capture_output=True, text=True,
                         timeout=60)
    assert (res.returncode, res.stdout, res.stderr) == (1, "", "")


# ------------------------------------------------------------------ the acceptance check

BIG = ["--vary", "b1=30:90:12", "--vary", "k1=300,400", "--metric", "rms a(body)", "--jobs", "2", "--quiet"]
TOTAL = 24


def _complete_rows(path) -> dict:
    """point -> finished stamp of the rows complete on disk (a line ending in a new line)."""
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return {}
    body = data[:data.rfind(b"\n") + 1].decode("utf-8")
    rows = list(csv.reader(io.StringIO(body, newline="")))[1:]
    out = {}
    for r in rows:
        assert r[0] not in out, f"point {r[0]} twice in {path}"
        out[r[0]] = r[-2]
    return out


def _wait_rows(proc, path, n, seconds=120):
    """Wait until `path` holds n complete rows, or the command ends."""
    deadline = time.monotonic() + seconds
    while proc.poll() is None and time.monotonic() < deadline:
        try:
            if path.read_bytes().count(b"\n") >= n + 1:
                return
        except FileNotFoundError:
            pass
        time.sleep(0.01)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """An uninterrupted sweep: its rows and how long the command took."""
    out = tmp_path_factory.mktemp("reference")
    t0 = time.monotonic()
    res = subprocess.run([sys.executable, "-m", "netsim", "sweep", NETLIST, *BIG, "--out", str(out)],
                         env=_env("reference"), cwd=str(PKG_ROOT), capture_output=True, timeout=300)
    assert res.returncode == 0, res.stderr
    return _rows(out / f"{NAME}.csv"), time.monotonic() - t0


@needs_proc
@pytest.mark.parametrize("sweep_no", range(20 if LONG else 5))
def test_kill_9_at_random_points_then_resume(tmp_path, reference, sweep_no):
    """The issue's acceptance check: kill -9 at random points of a sweep (once or twice),
    then the next run: no partial file left, visible or hidden; no row lost or duplicated;
    no orphaned process; the results are the uninterrupted sweep's."""
    ref, seconds = reference
    rnd = random.Random(1700 + sweep_no)
    out = tmp_path / "sw"
    csv_path = out / f"{NAME}.csv"
    tag = uuid.uuid4().hex
    argv = ["sweep", NETLIST, *BIG, "--out", str(out)]
    seen = {}                            # point -> finished, of every row once complete on disk
    try:
        for k in range(1 if rnd.random() < 0.5 else 2):
            with open(tmp_path / f"log{k}", "wb") as log:
                proc = _start(argv + (["--resume"] if k else []), tag, log)
                if rnd.random() < 0.5 or len(seen) >= TOTAL:     # at a random time of the command
                    time.sleep(rnd.uniform(0.1, 1.05) * seconds)
                else:                           # after a random number of new rows, and a bit
                    _wait_rows(proc, csv_path, rnd.randint(len(seen) + 1, TOTAL))
                    time.sleep(rnd.uniform(0, 0.1))
                if proc.poll() is None:
                    os.kill(proc.pid, signal.SIGKILL)
                proc.wait(timeout=30)
            left = _gone(tag, 5.0)
            assert not left, f"orphaned after kill -9: {left}"
            now = _complete_rows(csv_path)
            for p, f in seen.items():                                    # nothing lost
                assert now.get(p) == f, f"the row of point {p} was lost or recomputed"
            seen.update(now)
        with open(tmp_path / "last", "wb") as log, open(tmp_path / "last.err", "wb") as err:
            proc = _start(argv + ["--resume", "--json"], tag, log, err)
            assert proc.wait(timeout=300) == 0, (tmp_path / "last.err").read_text()
        assert not _gone(tag, 5.0)
        rep = json.loads((tmp_path / "last").read_text())
        assert rep["ran"] + rep["skipped"] == TOTAL and rep["skipped"] == len(seen)
    finally:
        _kill_tagged(tag)
    files = set(os.listdir(out))
    files.discard(f"{NAME}.parquet")
    assert files == {f"{NAME}.csv", f"{NAME}.json"}, files    # no temporary, nothing skipped
    rows = _rows(csv_path)
    assert [int(r["point"]) for r in rows] == list(range(TOTAL))         # each exactly once
    keep = [c for c in ref[0] if c not in TIMING]
    assert [[r[c] for c in keep] for r in rows] == [[r[c] for c in keep] for r in ref]
    for r in rows:
        if r["point"] in seen:
            assert r["finished"] == seen[r["point"]]


# ------------------------------------------------------------------ writing and reading failures


def test_results_that_are_not_a_regular_file_are_exit_2(copy, capsys):
    (copy / f"{NAME}.csv").unlink()
    (copy / f"{NAME}.csv").mkdir()
    code, _ = _sweep(copy, "--resume")
    err = capsys.readouterr().err
    assert code == 2 and "is not a regular file" in err and f"{NAME}.csv" in err, err
    (copy / f"{NAME}.csv").rmdir()
    os.mkfifo(copy / f"{NAME}.csv")                    # reading it would wait for ever
    try:
        res = subprocess.run([sys.executable, "-m", "netsim", "sweep", NETLIST, *SMALL, "--jobs", "1",
                              "--out", str(copy), "--quiet", "--resume"], env=_env("fifo"),
                             cwd=str(PKG_ROOT), capture_output=True, text=True, timeout=60)
    except subprocess.TimeoutExpired:
        pytest.fail("--resume waited for ever on a FIFO as its results file")
    assert res.returncode == 2 and "is not a regular file" in res.stderr, res.stderr


def test_a_full_disk_while_appending_is_exit_2_and_keeps_the_rows(copy, capsys, monkeypatch):
    import errno

    from netsim.studies import sweep as sw

    lines = _lines(copy)
    _set_lines(copy, lines[:3] + [b""])                # points 0 and 1 kept; 2 and 3 to run
    calls = []

    def full(self):
        calls.append(1)
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(sw.Results, "_sync", full)
    code, _ = _sweep(copy, "--resume")
    err = capsys.readouterr().err
    assert code == 2 and calls and "No space left on device" in err and "--resume" in err, err
    assert "internal error" not in err
    monkeypatch.undo()
    code, rep = _sweep(copy, "--resume")
    assert code == 0 and rep["skipped"] >= 2
