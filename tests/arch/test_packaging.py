"""netsim as a wheel: every subpackage listed in pyproject.toml, every module and data file in
the wheel, and the wheel working on its own (not only the editable checkout).

The wheel is built from a copy of the sources (pyproject.toml, README.md, netsim/, components/)
in a temporary folder, so the shared checkout gets no build/ or egg-info of it. `pip wheel` runs
without build isolation when this Python has what the build needs (setuptools and, for
setuptools before 70.1, wheel), else with it (pip then installs the build requirements of
pyproject.toml into a temporary environment). About 5 s on an idle machine, 15 s on a busy one.
"""
from __future__ import annotations

import importlib.metadata
import importlib.util
import json
import shutil
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

from conftest import COMPONENTS, NETLISTS, ROOT

SOURCES = ("pyproject.toml", "README.md", "netsim", "components")


def _can_build_without_isolation() -> bool:
    """setuptools' bdist_wheel is in setuptools from 70.1, in the `wheel` package before (read
    from the metadata: importing setuptools here would fight pytest's distutils)."""
    try:
        version = importlib.metadata.version("setuptools")
    except importlib.metadata.PackageNotFoundError:
        return False
    major, minor = (int(x) for x in version.split(".")[:2])
    return (major, minor) >= (70, 1) or importlib.util.find_spec("wheel") is not None


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The path of a wheel built from a copy of this checkout."""
    if importlib.util.find_spec("pip") is None:
        pytest.skip("pip is not installed")
    work = tmp_path_factory.mktemp("wheel")
    src = work / "src"
    src.mkdir()
    for name in SOURCES:
        copy = shutil.copytree if (ROOT / name).is_dir() else shutil.copy2
        copy(ROOT / name, src / name, **({"ignore": shutil.ignore_patterns("__pycache__")}
                                         if (ROOT / name).is_dir() else {}))
    isolation = ["--no-build-isolation"] if _can_build_without_isolation() else []
    p = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", *isolation, "-q",
                        "-w", str(work / "dist"), str(src)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    (built,) = (work / "dist").glob("netsim-*.whl")
    return built


def _packages_on_disk() -> set:
    """Every folder under netsim/ with an __init__.py, as a dotted package name."""
    return {".".join(init.parent.relative_to(ROOT).parts) for init in (ROOT / "netsim").rglob("__init__.py")}


def test_every_package_is_listed_in_pyproject():
    """pyproject.toml lists its packages (components/ is mapped into netsim.components, which
    packages.find cannot do): a new subpackage must be added there, or its wheel lacks it."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    listed = set(config["packages"])
    missing = sorted(_packages_on_disk() - listed)
    assert not missing, f"packages missing from [tool.setuptools] packages in pyproject.toml: {missing}"


def test_the_wheel_holds_every_module_and_data_file(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    wanted = {p.relative_to(ROOT).as_posix() for p in (ROOT / "netsim").rglob("*.py")
              if "__pycache__" not in p.parts}
    wanted.add("netsim/model/netlist.schema.json")
    wanted |= {f"netsim/components/{p.name}" for p in COMPONENTS.glob("*.yaml")}
    wanted |= {f"netsim/components/parts/{p.name}" for p in (COMPONENTS / "parts").glob("*.yaml")}
    missing = sorted(wanted - names)
    assert not missing, f"files missing from {wheel.name}: {missing}"


def test_the_wheel_runs_on_its_own(wheel, tmp_path):
    """The wheel's files alone (unpacked first on sys.path, ahead of the editable checkout) run
    `netsim run` outside the checkout on netlists/rail2dof_mech.yaml and on
    netlists/rail2dof_parts.yaml (built from components/parts/): the component library and its
    parts are found inside the package."""
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    work = tmp_path / "work"
    shutil.copytree(NETLISTS, work / "netlists")
    env = {"PYTHONPATH": str(site), "MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin"}
    code = ("import json, sys, netsim, netsim.model.library as lib; "
            "print(json.dumps([netsim.__file__, str(lib.components_dir())]))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=work,
                       env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    module, components = map(Path, json.loads(p.stdout))
    assert site in module.parents, f"netsim came from {module}, not from the wheel"
    assert site in components.parents, f"the component library came from {components}"
    for name in ("rail2dof_mech", "rail2dof_parts"):
        run = subprocess.run([sys.executable, "-m", "netsim", "run", f"netlists/{name}.yaml", "--json",
                              "--out", str(tmp_path / "out")],
                             capture_output=True, text=True, cwd=work, env=env, timeout=300)
        assert run.returncode == 0, run.stderr
        summary = json.loads(run.stdout)["analyses"]["transient"]["probes"]["v(body)"]
        assert summary["rms"] == pytest.approx(0.16122, rel=2e-3), name
