"""The floors of netsim hold: no import cycle, no module importing a floor above its own, and the
command line starting without the heavy libraries (docs/architecture.md describes the floors).

Every module under netsim/ is read with the `ast` module, never imported, so every import is
seen: absolute and relative, at the top of a module and lazy ones inside functions. The floors,
lowest first:

    base  netsim/errors.py, netsim/tables.py   (import nothing of netsim)
    read < model < engine < analysis < analogies < studies < report < serve < cli

A module may import its own floor and the floors below it. The top (netsim/__init__.py,
netsim/__main__.py and the public facades netsim/dual.py, netsim/compare.py) may import
anything; below it, a floor calls the floors' own functions, not the README's `netsim.load`,
`netsim.simulate`, `netsim.plot`. The version is allowed everywhere (`from netsim import
__version__`, or `import netsim` read only for `netsim.__version__`: a constant of the root
package, set before it imports anything) and is not an edge of the import graph.
"""
from __future__ import annotations

import ast
import dataclasses
import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from conftest import PKG_ROOT, netsim_env

FLOORS = ("base", "read", "model", "engine", "analysis", "analogies", "studies", "report", "serve",
          "cli")
BASE = {"netsim.errors", "netsim.tables"}
TOP = {"netsim", "netsim.__main__", "netsim.dual", "netsim.compare", "netsim.notebook"}
# what `netsim --help` must not load (each costs tens to hundreds of milliseconds to import)
HEAVY = ("numpy", "scipy", "matplotlib", "pint", "sympy", "networkx")


@dataclasses.dataclass(frozen=True)
class Import:
    """One import statement of a netsim module, resolved to the netsim module it loads."""

    source: str          # the importing module, e.g. "netsim.engine.transient"
    target: str          # the module imported, e.g. "netsim.engine.signals"
    where: str           # "netsim/engine/transient.py:42"

    def __str__(self):
        return f"{self.where}: {self.source} -> {self.target}"


def module_name(path: Path, package: Path) -> str:
    """The dotted name of the module at `path` inside the package folder `package`."""
    parts = list(path.relative_to(package.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules(package: Path) -> dict:
    """Every module of the package folder: {dotted name: path}."""
    return {module_name(p, package): p for p in sorted(package.rglob("*.py"))}


def _named(node: ast.ImportFrom, source: str, is_package: bool) -> str:
    """The absolute module name `from X import ...` reads X from (relative ones resolved)."""
    if not node.level:
        return node.module or ""
    base = source.split(".") if is_package else source.split(".")[:-1]
    base = base[: len(base) - node.level + 1]
    return ".".join(base + ([node.module] if node.module else []))


def _version_only(node: ast.Import, scope: ast.AST, root: str) -> bool:
    """`import netsim` in a scope that reads nothing of it but `netsim.__version__`."""
    if [a.name for a in node.names] != [root] or node.names[0].asname:
        return False
    reads = {n.attr for n in ast.walk(scope) if isinstance(n, ast.Attribute)
             and isinstance(n.value, ast.Name) and n.value.id == root}
    return reads == {"__version__"}


def imports(package: Path) -> list:
    """Every import of a netsim module by a netsim module, at any depth of the code.

    `from P import name` counts as an import of P.name when that is a module, else of P;
    an import of a name that is no module of the package is kept as it is (see
    `test_every_netsim_import_names_a_module`). The root package's version constant is no
    import (`from netsim import __version__`, or `import netsim` read only for it)."""
    known = modules(package)
    root = package.name
    found = []
    for source, path in known.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        scopes = [tree] + [n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]
        innermost = {}                     # import node -> the innermost function (or module) holding it
        for scope in scopes:
            for node in ast.walk(scope):
                if isinstance(node, (ast.Import, ast.ImportFrom)):
                    innermost[node] = scope
        for node, scope in innermost.items():
            if isinstance(node, ast.Import):
                if _version_only(node, scope, root):
                    continue
                targets = [a.name for a in node.names]
            else:
                named = _named(node, source, path.name == "__init__.py")
                if named == root and all(a.name == "__version__" for a in node.names):
                    continue
                targets = [f"{named}.{a.name}" if f"{named}.{a.name}" in known else named
                           for a in node.names]
            where = f"{path.relative_to(package.parent)}:{node.lineno}"
            found += [Import(source, t, where) for t in dict.fromkeys(targets)
                      if t == root or t.startswith(root + ".")]
    return sorted(found, key=lambda i: (i.where.split(":")[0], int(i.where.split(":")[1])))


def floor(name: str):
    """The floor index of a module (len(FLOORS) for the top), None for a module with no floor."""
    parts = name.split(".")
    if name in TOP:
        return len(FLOORS)
    if name in BASE:
        return 0
    if len(parts) > 1 and parts[1] in FLOORS[1:]:
        return FLOORS.index(parts[1])
    return None


def reaching_up(found: list) -> list:
    """The imports of a module from a floor above its own."""
    return [i for i in found if floor(i.source) is not None and floor(i.target) is not None
            and floor(i.target) > floor(i.source)]


def cycles(found: list) -> list:
    """Each import cycle as a closed list of modules [a, b, ..., a], one per strongly connected
    component of the import graph (Tarjan's algorithm, iterative)."""
    graph: dict = {}
    for i in found:
        graph.setdefault(i.source, set()).add(i.target)
        graph.setdefault(i.target, set())
    index, low, stack, on_stack, components = {}, {}, [], set(), []
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is None:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[node])
                if low[node] == index[node]:
                    component = []
                    while True:
                        top = stack.pop()
                        on_stack.discard(top)
                        component.append(top)
                        if top == node:
                            break
                    if len(component) > 1 or node in graph[node]:
                        components.append(set(component))
            elif child not in index:
                index[child] = low[child] = len(index)
                stack.append(child)
                on_stack.add(child)
                work.append((child, iter(sorted(graph[child]))))
            elif child in on_stack:
                low[node] = min(low[node], index[child])
    return [_loop(graph, component) for component in components]


def _loop(graph: dict, component: set) -> list:
    """One closed path through a strongly connected component, from its first module."""
    first = min(component)
    path, seen, node = [first], {first}, first
    while True:
        nxt = min(n for n in graph[node] if n in component)
        path.append(nxt)
        if nxt in seen:
            return path[path.index(nxt):]
        seen.add(nxt)
        node = nxt


def _explain(found: list, loop: list) -> str:
    """A cycle with the import line of each of its edges."""
    lines = {(i.source, i.target): i.where for i in found}
    return " -> ".join(loop) + "\n" + "\n".join(
        f"    {lines[a, b]}: {a} -> {b}" for a, b in zip(loop, loop[1:]))


PACKAGE = PKG_ROOT / "netsim"


@pytest.fixture(scope="module")
def found():
    return imports(PACKAGE)


def test_every_module_has_a_floor():
    """A new module goes into a floor's folder (or is one of the listed base or top modules)."""
    lost = [name for name in modules(PACKAGE) if floor(name) is None]
    assert not lost, f"modules outside every floor (move them, or list them in {__name__}): {lost}"


def test_every_netsim_import_names_a_module(found):
    """Lazy imports run only when their function does: a stale one is found here."""
    known = set(modules(PACKAGE))
    stale = [str(i) for i in found if i.target not in known]
    assert not stale, "imports of netsim modules that do not exist:\n" + "\n".join(stale)


def test_no_module_imports_a_floor_above_its_own(found):
    up = [i for i in reaching_up(found) if i.target != PACKAGE.name]
    assert not up, f"{len(up)} import(s) reaching up a floor:\n" + "\n".join(map(str, up))


def test_no_floor_goes_through_the_public_api(found):
    """The root package is the top floor (the README's API for scripts): a floor calls the
    floors' own functions (`netsim.model.netlist.load`/`loads`, `netsim.engine.transient`,
    `netsim.report.plotting.plot_transient`), not `netsim.load`, `netsim.simulate`, `netsim.plot`."""
    up = [i for i in reaching_up(found) if i.target == PACKAGE.name]
    assert not up, f"{len(up)} import(s) of the root package's API below it:\n" + "\n".join(map(str, up))


def test_no_import_cycle(found):
    loops = cycles(found)
    assert not loops, "import cycles:\n" + "\n".join(_explain(found, loop) for loop in loops)


def test_the_command_line_starts_without_the_heavy_libraries(tmp_path):
    """`import netsim.cli` and `netsim --help` load none of numpy, scipy, matplotlib, pint, sympy,
    networkx (so the help and the argument errors come at once; no timing needed)."""
    code = textwrap.dedent(f"""
        import contextlib, io, json, sys
        import netsim.cli
        after_import = [m for m in {HEAVY!r} if m in sys.modules]
        with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):
            netsim.cli.main(["--help"])
        print(json.dumps([after_import, [m for m in {HEAVY!r} if m in sys.modules]]))
    """)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                       env=netsim_env(), timeout=120)
    assert p.returncode == 0, p.stderr
    after_import, after_help = json.loads(p.stdout)
    assert after_import == [], f"import netsim.cli loads {after_import}"
    assert after_help == [], f"netsim --help loads {after_help}"


# ---------------------------------------------------------------- the checker itself

def _tree(tmp_path, files: dict) -> Path:
    """A package `netsim` in tmp_path with the given {relative path: source}."""
    for rel, text in files.items():
        p = tmp_path / "netsim" / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(textwrap.dedent(text))
    return tmp_path / "netsim"


def test_the_checker_sees_lazy_relative_and_absolute_imports(tmp_path):
    """A synthetic tree: a lazy relative import reaching up, an absolute one inside a class, a
    cycle inside a floor, the root package's API reached from a floor, and the allowed
    `from .. import __version__` and `import netsim` read only for `netsim.__version__`."""
    pkg = _tree(tmp_path, {
        "__init__.py": "__version__ = '0'\n",
        "errors.py": "",
        "read/__init__.py": "",
        "read/units.py": "from .. import __version__\nfrom . import expr\n"
                         "def v():\n    import netsim\n    return netsim.__version__\n",
        "read/expr.py": "def f():\n    from .units import g\n    from ..cli import main\n",
        "model/__init__.py": "",
        "model/netlist.py": "class N:\n    def m(self):\n        import netsim.report.check\n"
                            "        from netsim.read import units\n",
        "report/__init__.py": "", "report/check.py": "def f():\n    import netsim\n    return netsim.load\n",
        "cli/__init__.py": "", "cli/main.py": "",
    })
    found = imports(pkg)
    assert sorted(map(str, reaching_up(found))) == [
        "netsim/model/netlist.py:3: netsim.model.netlist -> netsim.report.check",
        "netsim/read/expr.py:3: netsim.read.expr -> netsim.cli.main",
        "netsim/report/check.py:2: netsim.report.check -> netsim"]
    assert cycles(found) == [["netsim.read.expr", "netsim.read.units", "netsim.read.expr"]]
    assert [i.source for i in found if i.target == "netsim"] == ["netsim.report.check"]
    assert "netsim.model.netlist -> netsim.read.units" in {f"{i.source} -> {i.target}" for i in found}
