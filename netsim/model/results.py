"""Results of a transient analysis: probe arrays with units, summaries and the CSV file."""
from __future__ import annotations

import errno
import functools
import os
import re
import stat
import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..read.csvio import BLOCK, write_columns
from ..tables import table_text


@dataclass
class TransientResult:
    """Probe samples on the output grid.

    Attributes
    ----------
    t : ndarray
        Output times in s.
    probes : list of str
        Probe names as written in the netlist, e.g. ``"v(body)"``.
    units : list of str
        ASCII unit of each probe (``"m/s"``, ``"m/s^2"``, ``"N"``, ``"V"`` ...).
    values : ndarray
        One row per probe, one column per time.
    events : list of dict
        A network with switched elements (B2): every mode change after t = 0, in time order,
        ``{"t": T, "element": NAME, "from": MODE, "to": MODE}``; empty otherwise.
    initial_modes : dict
        The switched elements' modes at the start, ``{NAME: MODE}``.
    """

    name: str
    title: str
    t: np.ndarray
    probes: list
    units: list
    values: np.ndarray
    method: str = ""
    seconds: float = 0.0
    extra: dict = field(default_factory=dict)
    events: list = field(default_factory=list)
    initial_modes: dict = field(default_factory=dict)

    def event_counts(self) -> dict:
        """Mode changes per switched element ({NAME: count}, every element of
        `initial_modes`, in its order)."""
        out = {name: 0 for name in self.initial_modes}
        for e in self.events:
            out[e["element"]] = out.get(e["element"], 0) + 1
        return out

    def __getitem__(self, probe: str) -> np.ndarray:
        """The samples of one probe (SI magnitudes)."""
        return self.values[self._index(probe)]

    def _index(self, probe: str) -> int:
        key = probe.replace(" ", "")
        for i, p in enumerate(self.probes):
            if p.replace(" ", "") == key:
                return i
        raise KeyError(f"no probe {probe!r}; probes: {', '.join(self.probes)}")

    def unit(self, probe: str) -> str:
        """ASCII unit of a probe."""
        return self.units[self._index(probe)]

    def quantity(self, probe: str):
        """The samples of a probe as a pint Quantity array."""
        from ..read.units import Quantity

        return Quantity(self[probe], self.unit(probe).replace("^", "**"))

    def stats(self) -> dict:
        """Per probe: unit, RMS, min, max and mean over the output samples."""
        out = {}
        for p, u, v in zip(self.probes, self.units, self.values):
            out[p] = {"unit": u, "rms": float(np.sqrt(np.mean(v * v))), "min": float(v.min()),
                      "max": float(v.max()), "mean": float(v.mean())}
        return out

    def table(self) -> str:
        """The summary table printed by `netsim run`."""
        rows = [("probe", "unit", "RMS", "min", "max", "mean")]
        for p, s in self.stats().items():
            rows.append((p, s["unit"], *(f"{s[k]:.6g}" for k in ("rms", "min", "max", "mean"))))
        return table_text(rows, left=2)

    def to_csv(self, path) -> str:
        """Write `t [s],PROBE [unit],...`, via a temporary file renamed into place.

        The rows are written a block at a time (CSV_BLOCK values), each value as Python's
        shortest round-trip `repr` (netsim.read.csvio.write_columns): the memory beyond
        the result is one block, not a copy of the whole table."""
        header = ["t [s]"] + [f"{p} [{u}]" for p, u in zip(self.probes, self.units)]
        values = np.asarray(self.values, dtype=float)
        if values.ndim < 2:                  # one probe given as a flat array
            values = values.reshape(1, -1)
        return atomic_write(path, lambda fh: write_columns(fh, header, [self.t, *values], CSV_BLOCK))


CSV_BLOCK = BLOCK        # values formatted and written at a time by `to_csv` (tests vary it)

# The output grid's memory: a run holds its times and one row per probe, all float64, and a
# larger grid than MAX_CELLS values is an input error at `step:` (before any work is done).
MAX_CELLS = 200_000_000  # points × (probes + 1): 1.6 GB of float64


def _bytes(n: float) -> str:
    return f"{n / 1e9:.3g} GB" if n >= 1e9 else f"{n / 1e6:.3g} MB"


def check_size(points: int, probes: int) -> str | None:
    """Why an output grid of `points` times and `probes` probes is too large to hold, or None.

    The results are points × (probes + 1) float64 values (the times included); above
    MAX_CELLS the message says how much memory they would need and how many points are
    allowed with this many probes."""
    cells = int(points) * (int(probes) + 1)
    if cells <= MAX_CELLS:
        return None
    allowed = MAX_CELLS // (int(probes) + 1)
    return (f"{int(points):,} output points × {probes} probe{'s' * (probes != 1)} would need"
            f" {_bytes(8.0 * cells)} of memory for the results alone ({float(cells):.3g} values of"
            f" 8 bytes, the times included); netsim holds at most {MAX_CELLS:.3g} values"
            f" ({_bytes(8.0 * MAX_CELLS)}): at most {allowed:,} points with {probes}"
            f" probe{'s' * (probes != 1)}")


# ------------------------------------------------------------------ writing files
#
# Every file netsim writes (CSV, PNG, JSON, the dual netlist, the schema) goes through
# `atomic_write`: checked first (`check_writable`), written to a hidden temporary beside
# it, then renamed into place, so a failed run never leaves a partial file. The temporary
# is `.netsim-HOST-PID-RANDOM.tmp`: a writer killed with SIGKILL leaves it behind, and the
# next write in that folder removes it once its process is gone (`clean_stale`).

TMP_PREFIX = ".netsim-"
STALE_SECONDS = 3600    # a temporary whose owner cannot be asked is stale after this long
_TMP_NEW = re.compile(r"\.netsim-([0-9a-f]{6})-(\d+)-[0-9a-f]{8}\.tmp")
_TMP_OLD = re.compile(r"\.netsim-[a-z0-9_]{8}\.tmp")     # tempfile.mkstemp's, before the pid
@functools.cache
def _host_tag() -> str:
    """Six hex digits of this machine's name: a pid is only meaningful on its own host."""
    import hashlib
    import socket

    return hashlib.sha1(socket.gethostname().encode("utf-8", "replace")).hexdigest()[:6]


def temp_name(pid: int | None = None) -> str:
    """The name of a new temporary of process `pid` (default: this one)."""
    import secrets

    return f"{TMP_PREFIX}{_host_tag()}-{os.getpid() if pid is None else pid}-{secrets.token_hex(4)}.tmp"


def _alive(pid: int) -> bool:
    """Whether process `pid` of this host exists (signal 0 asks without sending anything)."""
    if pid == os.getpid() or os.name == "nt":   # on Windows os.kill would end the process
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OSError):   # another user's process: it exists
        return True
    return True


def clean_stale(folder) -> list:
    """Remove the temporaries of netsim writers that died in `folder`; returns their names.

    Stale: of this host and its process is gone; or of another host, or of an older
    netsim that did not put its pid in the name, and untouched for STALE_SECONDS. The
    temporary of a writer still running (another netsim, a sweep's workers) is kept."""
    removed = []
    try:
        entries = [e for e in os.scandir(folder) if e.name.startswith(TMP_PREFIX)]
    except OSError:
        return removed
    now = time.time()
    for e in entries:
        m = _TMP_NEW.fullmatch(e.name)
        if m is None and not _TMP_OLD.fullmatch(e.name):
            continue
        try:
            if not e.is_file(follow_symlinks=False):
                continue
            if m is not None and m.group(1) == _host_tag():
                stale = not _alive(int(m.group(2)))
            else:
                stale = now - e.stat(follow_symlinks=False).st_mtime > STALE_SECONDS
            if stale:
                os.unlink(e.path)
                removed.append(e.name)
        except OSError:      # removed meanwhile by another netsim, or not ours to remove
            continue
    return removed


def _name_max(folder: str) -> int:
    try:
        return os.pathconf(folder or ".", "PC_NAME_MAX")
    except (OSError, ValueError, AttributeError):
        return 255


# what netsim appends to a netlist's name to name its output files (the longest counts)
OUTPUT_SUFFIXES = (".csv", ".png", "_tf.png", "_ac.csv", "_ac.png", "_network.png", "_fit.png",
                   "_sweep.csv", "_sweep.json", "_sweep.png", "_sweep.parquet", "_sweep.skipped")


def _existing_folder(folder) -> str:
    """`folder`, or its nearest ancestor that exists (where the file system's limits are asked)."""
    head = os.path.abspath(os.fspath(folder) or ".")
    while not os.path.isdir(head) and os.path.dirname(head) != head:
        head = os.path.dirname(head)
    return head


def check_name(net, folder="results", longer_by: int = 0) -> None:
    """An InputError at the netlist's `name:` when the files named after it (NAME.csv ...
    NAME_sweep.parquet, in `folder`) would be longer than the file system allows.

    A name is what the user finds the results by, so it is not shortened behind their back:
    it is a mistake in the netlist, reported where it is. `longer_by`: bytes a name derived
    from this one adds (a dual's `_mobility_s100`)."""
    limit = _name_max(_existing_folder(folder))
    longest = max(len(s) for s in OUTPUT_SUFFIXES)
    n = len(os.fsencode(net.name)) + longer_by
    if n + longest <= limit:
        return
    doc = getattr(net, "doc", None)
    pos = doc.where("name") if doc is not None and "name" in doc else net.where()
    shown = net.name if len(net.name) <= 40 else f"{net.name[:24]}...{net.name[-12:]}"
    what = "the name" + (" of what is derived from it" if longer_by else "")
    raise InputError(f"name '{shown}' is too long for the file names of its results: {what} is"
                     f" {n} bytes, and with '{max(OUTPUT_SUFFIXES, key=len)}' it would pass the file"
                     f" system's limit of {limit}", pos,
                     f"use at most {limit - longest - longer_by} characters")


def _cannot(path: str, reason: str, what: str | None, hint: str | None = None) -> InputError:
    return InputError(f"cannot write {what + ' to ' if what else ''}'{path}': {reason}", None, hint)


def check_writable(path, folder: bool = False, what: str | None = None) -> str:
    """Raise InputError unless `path` can be written: a file (or, with `folder`, a folder)
    whose missing parent folders can be created. Nothing is created. The message names
    the path as the user wrote it and the reason: a part of it is a file, the file is a
    folder, permission denied, a name too long for the file system."""
    p = os.fspath(path)
    if not p:
        raise _cannot(p, "the path is empty", what)
    if folder:
        head, missing = p, []
    else:
        if os.path.isdir(p):
            raise _cannot(p, f"'{p}' is a folder", what, "give the name of a file in it")
        head, missing = os.path.dirname(p), [os.path.basename(p)]
    while head and not os.path.isdir(head):       # up to the nearest folder that exists
        if os.path.islink(head) and not os.path.exists(head):
            raise _cannot(p, f"'{head}' is a link to nothing ({os.readlink(head)})", what)
        if os.path.lexists(head):
            raise _cannot(p, f"'{head}' is a file, not a folder", what)
        parent = os.path.dirname(head)
        missing.append(os.path.basename(head))
        if parent == head:
            break
        head = parent
    base = head or "."
    limit = _name_max(base)
    for part in missing:
        n = len(os.fsencode(part))
        if n > limit:
            shown = part if len(part) <= 40 else f"{part[:24]}...{part[-12:]}"
            raise _cannot(p, f"the name '{shown}' is too long ({n} bytes; the file system"
                          f" allows {limit})", what)
    if not os.access(base, os.W_OK | os.X_OK):
        raise _cannot(p, f"permission denied: cannot create files in '{base}'", what)
    return p


_REASONS = {errno.EACCES: "permission denied", errno.EPERM: "permission denied",
            errno.EROFS: "the file system is read-only", errno.ENOSPC: "no space left on the device",
            errno.EDQUOT: "disk quota exceeded", errno.EFBIG: "the file is too large",
            errno.ENAMETOOLONG: "a name in it is too long", errno.EISDIR: "it is a folder",
            errno.ENOTDIR: "a part of it is a file, not a folder", errno.ENOENT: "its folder vanished",
            errno.ELOOP: "too many symbolic links", errno.EBUSY: "the file is busy",
            errno.ETXTBSY: "the file is busy", errno.EEXIST: "a file is in the way"}
_WRITE_FULL = {errno.ENOSPC, errno.EDQUOT, errno.EFBIG}   # also when met inside the writer


def _write_error(path: str, exc: OSError, what: str | None) -> InputError:
    """An OSError met while writing, as an input error naming the path and the reason."""
    reason = _REASONS.get(exc.errno, exc.strerror or str(exc))
    if exc.errno in (errno.EACCES, errno.EPERM) and exc.filename is not None \
            and os.path.basename(os.fspath(exc.filename)).startswith(TMP_PREFIX):
        reason = f"permission denied: cannot create files in '{os.path.dirname(path) or '.'}'"
    return _cannot(path, reason, what)


def atomic_write(path, writer, mode="w", what: str | None = None) -> str:
    """Call writer(fh) on a temporary file beside `path`, then rename it: never a partial file.

    A new file gets the mode the umask gives (0644 under umask 022); a file rewritten keeps
    its mode. A path that cannot be written is an InputError naming it and the reason
    (`what`, e.g. "results", is said before it)."""
    path = os.fspath(path)
    check_writable(path, what=what)
    d = os.path.dirname(os.path.abspath(path))
    tmp = None
    try:
        try:
            os.makedirs(d, exist_ok=True)
            clean_stale(d)
            fd, tmp = _create_temp(d)
            try:
                keep = stat.S_IMODE(os.stat(path).st_mode)
            except OSError:
                keep = None
            if keep is not None and hasattr(os, "fchmod"):
                os.fchmod(fd, keep)
            fh = os.fdopen(fd, mode, **({"newline": "", "encoding": "utf-8"} if "b" not in mode else {}))
        except OSError as exc:
            raise _write_error(path, exc, what) from None
        try:
            with fh:
                writer(fh)
        except OSError as exc:
            if exc.errno in _WRITE_FULL:
                raise _write_error(path, exc, what) from None
            raise
        try:
            os.replace(tmp, path)
        except OSError as exc:
            raise _write_error(path, exc, what) from None
        tmp = None
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
    return path


def _create_temp(folder: str):
    """A new temporary in `folder`, opened for writing, mode 0666 less the umask."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0)
    for _ in range(100):
        tmp = os.path.join(folder, temp_name())
        try:
            return os.open(tmp, flags, 0o666), tmp
        except FileExistsError:
            continue
    raise FileExistsError(errno.EEXIST, "no free temporary name", folder)
