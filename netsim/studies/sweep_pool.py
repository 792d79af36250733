"""Where a sweep's points run: `run_point` (one simulation and its metrics, never raising),
on a local process pool (`local`) whose workers die with the sweep (`die_with_parent`), or
on a Dask cluster (`on_dask`). Each calls `on_row(row)` in the sweep's process as a point
finishes.
"""
from __future__ import annotations

import os
import sys
import time

from ..errors import InputError, SimulationError
from .options import CLI


def run_point(task: dict) -> dict:
    """Simulate one point and compute its metrics; never raises: errors go into the row."""
    import socket

    import numpy as np

    from ..errors import NetsimError
    from ..model.netlist import loads
    from .comfort import metric_value
    from ..engine.transient import simulate

    t0 = time.perf_counter()
    row = {"point": task["point"], "status": "ok", "error": ""}
    try:
        net = loads(task["text"], file=task["file"], overrides=task["overrides"],
                    probes=list(dict.fromkeys(p for _, p, _ in task["metrics"])))
        res = simulate(net)
        w0, w1 = task["window"]
        sel = (res.t >= (-np.inf if w0 is None else w0) - 1e-12) & (res.t <= (np.inf if w1 is None else w1) + 1e-12)
        if sel.sum() < 2:
            raise InputError("the --window holds fewer than 2 output samples", CLI)
        for func, probe, col in task["metrics"]:
            row[col] = metric_value(func, res.t[sel], res[probe][sel])
    except NetsimError as exc:
        row.update(status="error", error=" ".join(exc.lines()))
    except Exception as exc:  # a failed point is recorded, never fatal
        row.update(status="error", error=f"{type(exc).__name__}: {exc}")
    row.update(seconds=time.perf_counter() - t0, finished=time.time(),
               worker=f"{socket.gethostname()}:{os.getpid()}")
    return row


#: one BLAS thread per worker: the networks are small, and threads per worker oversubscribe the
#: cores (on 2 cores the rail model runs ~4x slower with OpenBLAS's default threads)
WORKER_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def _worker_init(parent: int | None = None):
    """Set up a pool worker: interrupts are the parent's business; it dies with the parent
    (`parent`, its pid); the engine loaded."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)   # the parent decides what an interrupt does
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if parent is not None:
        die_with_parent(parent)
    import netsim.engine.transient  # noqa: F401  (loads the engine before the first point)


#: how often a worker looks whether its parent is still there (s), where the kernel cannot tell it
WATCH_SECONDS = 0.5


def die_with_parent(parent: int) -> None:
    """End this process when process `parent` ends, even by SIGKILL (which no handler sees).

    On Linux the kernel kills it (`prctl(PR_SET_PDEATHSIG, SIGKILL)`); everywhere a daemon
    thread also watches the parent pid change (an orphan is adopted by init or a subreaper)
    and ends the process. A parent already gone when this runs ends it at once."""
    import threading

    if sys.platform.startswith("linux"):
        try:
            import ctypes
            import signal

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)      # 1 = PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:           # the parent died before the kernel was told
        os._exit(1)

    def watch():
        while True:
            time.sleep(WATCH_SECONDS)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, name="netsim-watch-parent", daemon=True).start()


def local(tasks, jobs, on_row):
    """Run tasks on a local process pool; on_row(row) for each as it finishes."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool

    # spawned workers start their BLAS with the environment below (a forked one inherits the
    # parent's threads); the parent's environment is restored once they run
    saved = {k: os.environ.get(k) for k in WORKER_ENV}
    os.environ.update(WORKER_ENV)
    ex = ProcessPoolExecutor(max_workers=jobs, initializer=_worker_init, initargs=(os.getpid(),),
                             mp_context=multiprocessing.get_context("spawn"))
    try:
        try:
            futs = [ex.submit(run_point, t) for t in tasks]
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
        for f in as_completed(futs):
            try:
                on_row(f.result())
            except BrokenProcessPool:
                raise SimulationError("a worker process died; the finished points are kept,"
                                      " --resume runs the rest") from None
        ex.shutdown(wait=True)
    finally:
        procs = list((getattr(ex, "_processes", None) or {}).values())   # shutdown() forgets them
        ex.shutdown(wait=False, cancel_futures=True)
        for p in procs:
            if p.is_alive():
                p.terminate()      # a point in progress is lost, never half-written: --resume reruns it
        for p in procs:
            p.join(timeout=5)


def on_dask(tasks, jobs, scheduler, on_row):
    """Run tasks on a Dask distributed cluster (`scheduler` address, or a LocalCluster)."""
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError:
        raise InputError("--scheduler/--dask need Dask: pip install \"dask[distributed]\"", CLI) from None
    cluster = None
    if scheduler:
        client = Client(scheduler, timeout="30s")
    else:
        cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=40)
        client = Client(cluster)
    try:
        futs = client.map(run_point, tasks, pure=False)
        index = {f.key: t["point"] for f, t in zip(futs, tasks)}
        for f in as_completed(futs):
            try:
                row = f.result()
            except Exception as exc:     # the worker itself failed
                row = {"point": index[f.key], "status": "error", "error": f"{type(exc).__name__}: {exc}",
                       "finished": time.time(), "worker": "dask"}
            on_row(row)
    finally:
        try:
            client.cancel(futs)
        except Exception:
            pass
        client.close()
        if cluster is not None:
            cluster.close()


def cores() -> int:
    """The cores this process may use."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
