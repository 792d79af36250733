"""What a student hits in the first hour, and the hardening of netsim's outputs.

The README's Python example, `dual --set`, the generated netlist's name, output paths that
cannot be written, file modes and stale temporaries, name resolution from any folder, a
`name:` too long for a file name, and a missing optional dependency. Each test names the
item of the issue it covers.
"""
from __future__ import annotations

import csv
import errno
import os
import re
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

import netsim
from netsim.cli.main import main
from netsim.errors import InputError

ROOT = Path(__file__).resolve().parents[2]
RAIL = ROOT / "netlists" / "rail2dof_mech.yaml"
ROOT_USER = hasattr(os, "geteuid") and os.geteuid() == 0

SMALL = """netsim: 1
name: {name}
domain: translational
elements:
  M1: {{type: mass, nodes: [top], m: 1 kg}}
  K1: {{type: spring, nodes: [top, ground], k: 100 N/m}}
  F:  {{type: force_source, nodes: [top, ground], waveform: {{shape: step, value: 1 N}}}}
analyses:
  transient: {{stop: 0.05 s, step: 10 ms}}
probes: [x(top)]
"""


def _env():
    env = dict(os.environ)
    env.pop("NETSIM_DEBUG", None)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _netsim(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "netsim", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, env=_env(), timeout=300)


def _small(tmp_path, name="small"):
    path = tmp_path / f"{name}.yaml"
    path.write_text(SMALL.format(name=name))
    return path


def _no_traceback(stderr):
    assert "Traceback" not in stderr and "internal error" not in stderr, stderr


def _read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]


# ------------------------------------------------------------------ 7: overrides through dual


def _readme_snippet() -> str:
    text = (ROOT / "README.md").read_text()
    api = text[text.index("## The Python API"):]
    return re.search(r"```python\n(.*?)```", api, re.S).group(1)


def test_readme_python_example_prints_every_pair_ok(tmp_path):
    """Item 7: the README's snippet (a load with overrides, then dual and compare) agrees."""
    (tmp_path / "netlists").mkdir()
    shutil.copy(RAIL, tmp_path / "netlists")
    code = _readme_snippet()
    assert 'overrides={"b1"' in code and "compare(net, elec)" in code
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                       env=_env(), timeout=300)
    assert p.returncode == 0, p.stderr
    rows = [line for line in p.stdout.splitlines() if "<->" in line]
    assert len(rows) == 9, p.stdout
    assert all(line.split()[-1] == "ok" for line in rows), p.stdout


def test_dual_keeps_the_overrides_in_the_generated_netlist(tmp_path):
    """Item 7: build/write of a network loaded with overrides writes the parameters as overridden."""
    from netsim.analogies.dual import build, write

    net = netsim.load(str(RAIL), overrides={"b1": "45 N*s/m", "speed": "60 rpm"})
    text = write(build(net, "impedance", 100.0), None)
    dual = netsim.loads(text)
    assert dual.parameters["b1"].to("N*s/m").magnitude == pytest.approx(45, rel=1e-15)
    assert dual.parameters["speed"].to("rpm").magnitude == pytest.approx(60, rel=1e-15)
    assert dual.parameters["b2"].to("N*s/m").magnitude == pytest.approx(57.53, rel=1e-15)
    assert "overridden" in text   # says so, and what the netlist had
    plain = write(build(netsim.load(str(RAIL)), "impedance", 100.0), None)
    assert "overridden" not in plain


def test_dual_set_then_run_agrees_with_run_set(tmp_path):
    """Item 7: `netsim dual --set b1=...` and `run --set b1=...` of the source give the same waves."""
    out = tmp_path / "rail_elec.yaml"
    r = _netsim("dual", RAIL, "--scale", "100", "--set", "b1=45 N*s/m", "-o", out)
    assert r.returncode == 0, r.stderr
    r = _netsim("run", RAIL, "--set", "b1=45 N*s/m", "--out", tmp_path / "a")
    assert r.returncode == 0, r.stderr
    r = _netsim("run", out, "--out", tmp_path / "b")
    assert r.returncode == 0, r.stderr
    ha, a = _read_csv(tmp_path / "a" / "rail2dof_mech.csv")
    hb, b = _read_csv(next((tmp_path / "b").glob("*.csv")))
    col_a = {h.split(" [")[0]: i for i, h in enumerate(ha)}
    col_b = {h.split(" [")[0]: i for i, h in enumerate(hb)}
    for pa, pb, factor in (("v(body)", "v(body)", 1.0), ("x(bogie)", "x(bogie)", 1.0),
                           ("f(K2)", "i(L_K2)", 100.0)):
        va = [row[col_a[pa]] for row in a]
        vb = [row[col_b[pb]] * factor for row in b]
        peak = max(abs(x) for x in va)
        assert max(abs(x - y) for x, y in zip(va, vb)) <= 1e-5 * peak, pa
    r = _netsim("dual", RAIL, "--set", "b9=1")
    assert r.returncode == 2 and "b9" in r.stderr
    _no_traceback(r.stderr)


# ------------------------------------------------------------------ 12: names of outputs


def test_dual_name_has_the_analogy_and_a_non_default_scale(tmp_path, capsys):
    """Item 12: duals at two scales are two netlists with two names, so two results."""
    from netsim.analogies.dual import build, write

    net = netsim.load(str(RAIL))
    names = {}
    for analogy, scale in (("mobility", 1.0), ("mobility", 100.0), ("impedance", 0.5),
                           ("mobility", 1 / 3)):
        names[analogy, scale] = netsim.loads(write(build(net, analogy, scale), None)).name
    assert names["mobility", 1.0] == "rail2dof_mech_mobility"
    assert names["mobility", 100.0] == "rail2dof_mech_mobility_s100"
    assert names["impedance", 0.5] == "rail2dof_mech_impedance_s0.5"
    assert len(set(names.values())) == 4
    src = _small(tmp_path)
    for s in ("1", "100"):
        assert main(["dual", str(src), "--scale", s, "-o", str(tmp_path / f"d{s}.yaml")]) == 0
        assert main(["run", str(tmp_path / f"d{s}.yaml"), "--out", str(tmp_path / "res")]) == 0
    assert sorted(p.name for p in (tmp_path / "res").iterdir()) == ["small_mobility.csv",
                                                                   "small_mobility_s100.csv"]


def test_run_and_compare_plots_have_their_own_default_names(tmp_path, capsys):
    """Item 12: run's time plot is DIR/NAME.png; compare's overlay is DIR/A_vs_B.png beside it."""
    src = _small(tmp_path)
    assert main(["dual", str(src), "-o", str(tmp_path / "e.yaml")]) == 0
    res = tmp_path / "res"
    assert main(["run", str(src), "--out", str(res), "--plot"]) == 0
    before = (res / "small.png").stat().st_mtime_ns
    assert main(["compare", str(src), str(tmp_path / "e.yaml"), "--out", str(res), "--plot"]) == 0
    assert (res / "small_vs_small_mobility.png").stat().st_size > 1000
    assert (res / "small.png").stat().st_mtime_ns == before


# ------------------------------------------------------------------ 10 / H16: unwritable outputs


def _err(capsys):
    err = capsys.readouterr().err
    _no_traceback(err)
    return err


def test_out_under_a_file_or_naming_a_file_is_an_input_error(tmp_path, capsys, monkeypatch):
    """Item 10: --out that cannot be a folder: exit 2 naming the path and why; nothing simulated."""
    monkeypatch.chdir(tmp_path)
    src = _small(tmp_path)
    Path("afile").write_text("x")
    assert main(["run", str(src), "--out", "afile/sub"]) == 2
    err = _err(capsys)
    assert err.startswith("netsim: error: cannot write") and "'afile/sub'" in err
    assert "'afile' is a file" in err
    assert main(["run", str(src), "--out", "afile"]) == 2
    err = _err(capsys)
    assert "'afile'" in err and "is a file" in err
    assert Path("afile").read_text() == "x"


def test_plot_path_that_cannot_be_written_fails_before_any_file(tmp_path, capsys, monkeypatch):
    """Item 10: --plot naming a folder or a path under a file: exit 2, and no CSV left behind."""
    monkeypatch.chdir(tmp_path)
    src = _small(tmp_path)
    Path("afolder").mkdir()
    Path("afile").write_text("x")
    for bad, why in (("afolder", "'afolder' is a folder"), ("afile/p.png", "'afile' is a file")):
        assert main(["run", str(src), "--out", "res", "--plot", bad]) == 2
        err = _err(capsys)
        assert err.startswith("netsim: error:") and f"'{bad}'" in err and why in err
        assert not Path("res").exists()
    assert main(["compare", str(src), str(src), "--out", "res", "--plot", "afile/c.png"]) == 2
    assert "'afile' is a file" in _err(capsys)


def test_dual_draw_schema_outputs_that_cannot_be_written(tmp_path, capsys, monkeypatch):
    """Item 10: dual -o, draw -o and schema -o into an impossible place: exit 2 naming it."""
    monkeypatch.chdir(tmp_path)
    src = _small(tmp_path)
    Path("afile").write_text("x")
    Path("afolder").mkdir()
    for argv, bad in ((["dual", str(src), "-o", "afile/d.yaml"], "afile/d.yaml"),
                      (["dual", str(src), "-o", "afolder"], "afolder"),
                      (["draw", str(src), "-o", "afile/n.png"], "afile/n.png"),
                      (["draw", str(src), "--out", "afile"], "afile"),
                      (["schema", "-o", "afolder"], "afolder")):
        assert main(argv) == 2, argv
        err = _err(capsys)
        assert err.startswith("netsim: error: cannot write") and f"'{bad}" in err, (argv, err)
    assert Path("afile").read_text() == "x" and not any(Path("afolder").iterdir())


def test_atomic_write_reports_the_reason_in_the_users_terms(tmp_path):
    """Hardening 16: the one helper every writer uses raises InputError naming path and reason."""
    from netsim.model.results import atomic_write

    (tmp_path / "f").write_text("x")
    cases = {tmp_path / "f" / "a" / "b.csv": "is a file", tmp_path: "is a folder",
             tmp_path / ("n" * 300 + ".csv"): "too long"}
    for path, why in cases.items():
        with pytest.raises(InputError) as info:
            atomic_write(path, lambda fh: fh.write("data"))
        assert str(path) in info.value.message and why in info.value.message
        assert info.value.exit_code == 2


def test_atomic_write_permission_denied_is_an_input_error(tmp_path, monkeypatch):
    """Hardening 16: a folder where files cannot be created (simulated: tests may run as root)."""
    from netsim.model import results

    real_open = os.open

    def refuse(path, flags, *a, **k):
        if os.path.basename(os.fspath(path)).startswith(".netsim-"):
            raise PermissionError(errno.EACCES, "Permission denied", path)
        return real_open(path, flags, *a, **k)

    monkeypatch.setattr(results.os, "open", refuse)
    with pytest.raises(InputError) as info:
        results.atomic_write(tmp_path / "x.csv", lambda fh: fh.write("data"))
    assert f"'{tmp_path / 'x.csv'}'" in info.value.message and "ermission denied" in info.value.message
    assert not list(tmp_path.iterdir())


@pytest.mark.skipif(ROOT_USER or not hasattr(os, "geteuid"), reason="root may write a read-only folder")
def test_read_only_folder_is_an_input_error(tmp_path, capsys):
    """Hardening 16: a real read-only folder."""
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        assert main(["run", str(_small(tmp_path)), "--out", str(ro)]) == 2
        err = _err(capsys)
        assert str(ro) in err and "ermission" in err
    finally:
        ro.chmod(0o755)


# ------------------------------------------------------------------ 14 / H20: modes and stale temps


@pytest.fixture
def umask():
    old = os.umask(0o022)
    try:
        yield os.umask
    finally:
        os.umask(old)


def test_new_files_follow_the_umask_and_rewrites_keep_the_mode(tmp_path, umask):
    """Item 14: 0644 under umask 022 (was 0600 whatever the umask), 0600 under 077; a rewrite
    keeps the file's mode."""
    from netsim.model.results import atomic_write

    p = tmp_path / "a.csv"
    atomic_write(p, lambda fh: fh.write("1"))
    assert stat.S_IMODE(p.stat().st_mode) == 0o644
    umask(0o077)
    q = tmp_path / "b.csv"
    atomic_write(q, lambda fh: fh.write("1"))
    assert stat.S_IMODE(q.stat().st_mode) == 0o600
    umask(0o022)
    p.chmod(0o640)
    atomic_write(p, lambda fh: fh.write("2"))
    assert stat.S_IMODE(p.stat().st_mode) == 0o640 and p.read_text() == "2"
    png = tmp_path / "b.png"
    atomic_write(png, lambda fh: fh.write(b"\x89PNG"), mode="wb")
    assert stat.S_IMODE(png.stat().st_mode) == 0o644


def test_run_csv_mode_follows_umask(tmp_path):
    """Item 14, through the command line: `umask 022; netsim run` writes a 0644 CSV."""
    src = _small(tmp_path)
    p = subprocess.run(["sh", "-c", f'umask 022 && exec "{sys.executable}" -m netsim run "{src}" --out'
                        f' "{tmp_path / "res"}"'], capture_output=True, text=True, env=_env())
    assert p.returncode == 0, p.stderr
    assert stat.S_IMODE((tmp_path / "res" / "small.csv").stat().st_mode) == 0o644


BLOCKING_WRITER = """
import sys, time
from netsim.model.results import atomic_write
def writer(fh):
    fh.write("half a file"); fh.flush()
    print("writing", flush=True)
    time.sleep(120)
atomic_write(sys.argv[1], writer)
"""


def _blocked_writer(path):
    p = subprocess.Popen([sys.executable, "-c", BLOCKING_WRITER, str(path)], stdout=subprocess.PIPE,
                         text=True, env=_env())
    assert p.stdout.readline().strip() == "writing"
    return p


def _temps(folder):
    return sorted(n for n in os.listdir(folder) if n.startswith(".netsim-"))


def test_temporary_of_a_killed_writer_is_removed_by_the_next_write(tmp_path):
    """Hardening 20: kill -9 mid-write leaves a hidden temporary; the next write there removes
    it, but not the temporary of a writer still running."""
    from netsim.model.results import atomic_write

    killed = _blocked_writer(tmp_path / "a.csv")
    killed.send_signal(signal.SIGKILL)
    killed.wait()
    left = _temps(tmp_path)
    assert len(left) == 1 and not (tmp_path / "a.csv").exists()
    alive = _blocked_writer(tmp_path / "b.csv")
    try:
        live = [n for n in _temps(tmp_path) if n not in left]
        assert len(live) == 1
        atomic_write(tmp_path / "c.csv", lambda fh: fh.write("c"))
        assert _temps(tmp_path) == live          # the killed one is gone, the live one stays
    finally:
        alive.kill()
        alive.wait()
    assert (tmp_path / "c.csv").read_text() == "c"


def test_stale_temporaries_planted_are_cleaned_and_others_kept(tmp_path):
    """Hardening 20: a dead pid's temporary, and an old one of an older netsim (no pid), go;
    a recent one without a pid, and files not of netsim's naming, stay."""
    from netsim.model import results

    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    planted = results.temp_name(dead.pid)
    (tmp_path / planted).write_text("partial")
    old_style = tmp_path / ".netsim-abc123xy.tmp"
    old_style.write_text("partial")
    old = time.time() - 2 * results.STALE_SECONDS
    os.utime(old_style, (old, old))
    recent = tmp_path / ".netsim-q1w2e3r4.tmp"
    recent.write_text("partial")
    mine = tmp_path / ".netsim-notes.txt"
    mine.write_text("a user's file")
    results.atomic_write(tmp_path / "x.csv", lambda fh: fh.write("x"))
    assert _temps(tmp_path) == sorted([recent.name, mine.name])


# ------------------------------------------------------------------ 16: name resolution


def test_names_resolve_in_the_netlists_folder_itself(capsys, monkeypatch, tmp_path):
    """Item 16: `netsim compare mech elec` inside netlists/ finds ./*_mech.yaml and ./*_elec.yaml."""
    from netsim.analogies.compare import resolve_name

    monkeypatch.chdir(ROOT / "netlists")
    assert os.path.samefile(resolve_name("mech"), RAIL)
    assert os.path.samefile(resolve_name("rail2dof_elec"), ROOT / "netlists" / "rail2dof_elec.yaml")
    assert main(["compare", "mech", "elec", "--json", "--out", str(tmp_path)]) == 0
    capsys.readouterr()


def test_name_resolution_in_the_current_folder(tmp_path, capsys, monkeypatch):
    """Item 16: ./NAME.yaml and ./*_NAME.yaml are found when netlists/ has no answer; several
    matches in one folder are an input error listing them."""
    from netsim.analogies.compare import resolve_name

    monkeypatch.chdir(tmp_path)
    (tmp_path / "netlists").mkdir()
    (tmp_path / "solo.yaml").write_text(SMALL.format(name="solo"))
    (tmp_path / "one_y.yaml").write_text(SMALL.format(name="one_y"))
    for n in ("a_x", "c_x"):
        (tmp_path / f"{n}.yaml").write_text(SMALL.format(name=n))
    assert resolve_name("solo") == "solo.yaml"
    assert resolve_name("y") == "one_y.yaml"
    with pytest.raises(InputError) as info:
        resolve_name("x")
    assert "a_x.yaml" in info.value.message and "c_x.yaml" in info.value.message
    assert main(["compare", "x", "solo"]) == 2
    err = _err(capsys)
    assert err.startswith("netsim: error: 'x' matches several") and "a_x.yaml" in err and "c_x.yaml" in err
    assert main(["compare", "nothing", "solo"]) == 2
    err = _err(capsys)
    assert "netsim: error: no netlist 'nothing'" in err and "./nothing.yaml" in err


def test_netlists_folder_answers_before_the_current_folder(tmp_path, monkeypatch):
    """Item 16: in the project's root the contract's netlists/ wins, so the tutorial's
    ./rail_elec.yaml beside netlists/rail2dof_elec.yaml does not make `elec` ambiguous."""
    from netsim.analogies.compare import resolve_name

    monkeypatch.chdir(tmp_path)
    (tmp_path / "netlists").mkdir()
    (tmp_path / "netlists" / "rail2dof_elec.yaml").write_text(SMALL.format(name="e1"))
    (tmp_path / "rail_elec.yaml").write_text(SMALL.format(name="e2"))
    (tmp_path / "elec.yaml").write_text(SMALL.format(name="e3"))
    assert resolve_name("elec") == os.path.join("netlists", "rail2dof_elec.yaml")
    (tmp_path / "netlists" / "elec.yaml").write_text(SMALL.format(name="e4"))
    assert resolve_name("elec") == os.path.join("netlists", "elec.yaml")


# ------------------------------------------------------------------ H14: a name too long


def test_a_name_too_long_for_a_file_name_is_an_input_error_at_the_name(tmp_path, capsys):
    """Hardening 14: a 300-character name: `check` and `run` say so at `name:` (exit 2)."""
    long = "n" * 300
    src = tmp_path / "long.yaml"
    src.write_text(SMALL.format(name=long))
    for argv in (["check", str(src)], ["run", str(src), "--out", str(tmp_path / "res")],
                 ["draw", str(src), "--out", str(tmp_path / "res")]):
        assert main(argv) == 2, argv
        err = _err(capsys)
        assert err.startswith(f"{src}:2:7: error: name") and "too long" in err, err
    assert not (tmp_path / "res").exists()
    ok = "n" * 200   # long, but its files fit
    src.write_text(SMALL.format(name=ok))
    assert main(["run", str(src), "--out", str(tmp_path / "res")]) == 0
    assert (tmp_path / "res" / f"{ok}.csv").is_file()


# ------------------------------------------------------------------ 9: optional dependencies


def test_tf_symbolic_without_sympy_names_the_extra(tmp_path):
    """Item 9: with sympy missing, `tf --symbolic` says pip install 'netsim[symbolic]', exit 2."""
    code = ("import sys; sys.modules['sympy'] = None\n"
            "from netsim.cli.main import main\n"
            f"sys.exit(main(['tf', {str(RAIL)!r}, '--symbolic']))\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=_env(),
                       timeout=300)
    assert p.returncode == 2, p.stderr
    _no_traceback(p.stderr)
    assert "pip install 'netsim[symbolic]'" in p.stderr and "sympy" in p.stderr


def test_missing_optional_dependency_mechanism():
    """Item 9: the generic mapping from a missing module to its pip extra."""
    from netsim.errors import MissingDependency, missing_dependency

    for module, extra in (("sympy", "symbolic"), ("pyarrow.parquet", "parquet"),
                          ("distributed", "dask"), ("dask", "dask")):
        err = missing_dependency(ModuleNotFoundError(f"No module named '{module}'", name=module))
        assert isinstance(err, MissingDependency) and err.exit_code == 2
        assert f"pip install 'netsim[{extra}]'" in err.lines()[0]
    assert missing_dependency(ModuleNotFoundError("No module named 'nosuch'", name="nosuch")) is None
