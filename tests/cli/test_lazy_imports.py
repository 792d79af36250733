"""The command line defers numpy.testing and numpy.f2py (netsim/cli/lazy.py): a run loads
neither's code, and both still work when something does use them."""
import subprocess
import sys

from conftest import NETLISTS, netsim_env

PROBE = """
import sys
from netsim.cli.main import main
main(["check", {path!r}])
loaded = [m for m in ("unittest", "numpy.f2py.crackfortran", "numpy.testing._private.utils")
          if m in sys.modules]
print("LOADED", loaded)
import numpy
numpy.testing.assert_allclose([1.0], [1.0])          # the real module, on first use
print("AFTER", "numpy.testing._private.utils" in sys.modules)
"""


def test_check_loads_neither_numpy_testing_nor_f2py_and_both_still_work():
    path = str(NETLISTS / "rail2dof_mech.yaml")
    out = subprocess.run([sys.executable, "-c", PROBE.format(path=path)], capture_output=True,
                         text=True, env=netsim_env(), timeout=120)
    assert out.returncode == 0, out.stderr
    lines = dict(line.split(" ", 1) for line in out.stdout.splitlines()
                 if line.startswith(("LOADED", "AFTER")))
    assert lines["LOADED"] == "[]"
    assert lines["AFTER"] == "True"


def test_defer_is_a_no_op_once_numpy_is_imported():
    import numpy  # noqa: F401  (the test process has numpy already)
    from netsim.cli import lazy

    before = list(sys.meta_path)
    lazy.defer()
    assert sys.meta_path == before
