"""Defer two of numpy's submodules that every `netsim` process would otherwise import unused.

scipy (1.17, through its vendored ``array_api_compat``) clones numpy's namespace when
``scipy.sparse`` or ``scipy.linalg`` is first imported: it reads every public name of
numpy, and numpy loads its lazy submodules on that first read. Two of them are costly and
netsim never uses them in a command: ``numpy.testing`` (it imports ``unittest``,
``difflib``...) and ``numpy.f2py`` (the Fortran wrapper generator, which compiles a few
hundred regular expressions). Together they were 0.10-0.17 s of every ``netsim run`` and
``netsim check`` (``python -X importtime``; benchmarks/README.md has the figures).

:func:`defer` puts a finder in front of :data:`sys.meta_path` that gives those two modules
the standard library's :class:`importlib.util.LazyLoader`: the module object exists at once
and executes on its first attribute access, so anything that really uses it still gets the
real module. It is installed by the command line only (``netsim.cli.main.main``), never by
``import netsim``: a library user's process is left as it is.
"""
from __future__ import annotations

import sys

DEFERRED = frozenset({"numpy.testing", "numpy.f2py"})


class _Deferring:
    """A meta-path finder (the protocol of `importlib.abc.MetaPathFinder`, not its class: that
    import alone costs 6 ms) wrapping the real loader of the DEFERRED modules in a LazyLoader."""

    def find_spec(self, name, path, target=None):
        if name not in DEFERRED:
            return None
        import importlib.util

        for finder in sys.meta_path:
            if finder is self or not hasattr(finder, "find_spec"):
                continue
            spec = finder.find_spec(name, path, target)
            if spec is not None:
                if spec.loader is not None and hasattr(spec.loader, "exec_module"):
                    spec.loader = importlib.util.LazyLoader(spec.loader)
                return spec
        return None


def defer() -> None:
    """Install the deferring finder once (a no-op when numpy is already imported)."""
    if "numpy" in sys.modules or any(isinstance(f, _Deferring) for f in sys.meta_path):
        return
    sys.meta_path.insert(0, _Deferring())
