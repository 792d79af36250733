"""netsim.read.units across threads: one pint registry per process."""

RACE = """
import sys, threading
from netsim.read import units
barrier = threading.Barrier(8)
regs = []
def go():
    barrier.wait()
    regs.append(id(units.ureg()))
threads = [threading.Thread(target=go) for _ in range(8)]
for t in threads:
    t.start()
for t in threads:
    t.join()
print(len(set(regs)))
"""


def test_threads_asking_at_once_share_one_registry():
    """Eight threads ask for the registry at the same moment in a fresh process (as the
    playground's first requests do): one registry (before the lock: 6-7), since pint refuses
    arithmetic between quantities of two."""
    import subprocess
    import sys

    from conftest import netsim_env

    out = subprocess.run([sys.executable, "-c", RACE], capture_output=True, text=True,
                         env=netsim_env(), timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "1"
