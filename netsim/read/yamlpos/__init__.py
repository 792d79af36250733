"""YAML reading that keeps the source position of every node.

The result is plain dicts and lists (`LMap`, `LList`) that can tell where each key, value
and item came from; plain scalars are resolved by YAML 1.2 core rules (so `1e-9` is a
number), duplicate keys are rejected (YAML's silent overwrite would lose an element), and
alias bombs and oversized files are refused.

Two readers give the same result:

- a fast reader for the block-and-flow subset that netlists are written in (block
  mappings and sequences, one-line or continued flow collections, plain and simple quoted
  scalars, comments). It classifies each line by its *shape* (the line with every name and
  number character deleted, for the whole text at once with `str.translate`); a run of
  element lines is then built a column at a time with C-level operations, and one call
  per element makes its mapping. It keeps no positions, only each collection's line:
  positions are worked out when asked for, by re-reading that line. Anything outside the
  subset (and anything YAML would reject) makes it give up, and then
- the full reader: PyYAML's C parser, whose event stream is turned straight into
  LMap/LList (no node tree is composed), keeping the parser's marks. It reports every YAML
  error, duplicate key, alias bomb and oversized document at its position.

The package's parts: `located` (LMap, LList and their positions), `full` (the full
reader), `fast` (the fast reader's main loop) with `runs` (its column-at-a-time runs),
`shapes` (the shape compiler), `scanner` (one logical line, with positions), `scalars`
(the core schema's plain scalars), `source` (a document's lines and marks). Here: the
entry points, `load_text`, `load_file`, `read_file`, which read `MAX_BYTES` from this
module at each call (so that it is set in one place, here).
"""
from __future__ import annotations

import os
import stat

from ...errors import InputError, Pos
from .fast import _GIVE_UP, _fast
from .located import LList, LMap
from .scalars import resolve_plain
from .source import MAX_ALIAS_NODES, MAX_DEPTH, MAX_NODES, line_col

__all__ = ["MAX_BYTES", "MAX_NODES", "MAX_ALIAS_NODES", "MAX_DEPTH", "LMap", "LList", "Pos",
           "load_text", "load_file", "read_file", "line_col", "tab_near", "resolve_plain"]

MAX_BYTES = int(os.environ.get("NETSIM_MAX_BYTES", 64 * 1024 * 1024))  # a 3e5-element netlist is ~20 MB


def load_text(text: str, file: str = "<string>"):
    """Parse YAML text into LMap/LList/scalars with positions; errors become InputError."""
    if len(text.encode("utf-8", "surrogatepass")) > MAX_BYTES:
        raise InputError(f"file is larger than {MAX_BYTES // 2**20} MiB", Pos(file, 1, 1))
    import gc

    was_enabled = gc.isenabled()
    gc.disable()   # millions of new objects, no cycles among them: collections only cost time
    try:
        doc = _fast(text, file)
        if doc is _GIVE_UP:
            doc = _stream(text, file)
        return doc
    finally:
        if was_enabled:
            gc.enable()


def load_file(path: str):
    """Read and parse a YAML file; a missing, unreadable, special or oversized file, or one
    that is not UTF-8, is an InputError."""
    return load_text(read_file(path), path)


_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISFIFO, "a named pipe"),
          (stat.S_ISSOCK, "a socket"))


def read_file(path, limit: int | None = None, what: str = "file") -> str:
    """The text of the regular file `path`: at most `limit` bytes (default `MAX_BYTES`), UTF-8.

    A device, pipe, socket or directory is refused before anything is read (``/dev/zero``
    would never end, a FIFO would block), and the bytes are counted as they are read, so a
    file that grows, or says it is smaller than it is (``/proc``), cannot make it read more.
    Text that is not UTF-8 is an error at the line and column of the first bad byte."""
    limit = MAX_BYTES if limit is None else limit
    path = os.fspath(path)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0) \
        | getattr(os, "O_BINARY", 0)
    too_big = f"{what} is larger than {limit // 2**20} MiB" if limit >= 2**20 else \
        f"{what} is larger than {limit} bytes"
    try:
        fd = os.open(path, flags)      # non-blocking: opening a FIFO must not wait for a writer
    except OSError as exc:
        raise InputError(f"cannot read {what}: {exc.strerror}", Pos(path)) from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            kind = next((k for test, k in _KINDS if test(st.st_mode)), "not a regular file")
            raise InputError(f"cannot read {what}: it is {kind}, not a regular file", Pos(path))
        if st.st_size > limit:
            raise InputError(too_big, Pos(path, 1, 1))
        chunks, n = [], 0
        step = max(st.st_size + 1, 1 << 16)
        while True:
            b = os.read(fd, min(step, limit + 1 - n))
            if not b:
                break
            chunks.append(b)
            n += len(b)
            if n > limit:
                raise InputError(too_big, Pos(path, 1, 1))
    except OSError as exc:
        raise InputError(f"cannot read {what}: {exc.strerror}", Pos(path)) from None
    finally:
        os.close(fd)
    data = b"".join(chunks)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        head = data[:exc.start].decode("utf-8")
        bad = data[exc.start:exc.end]
        raise InputError(f"not UTF-8 text (byte{'s' * (len(bad) > 1)} "
                         + " ".join(f"0x{c:02x}" for c in bad[:4]) + f": {exc.reason})",
                         Pos(path, *line_col(head, len(head))),
                         "save the file as UTF-8") from None


def tab_near(text: str, line: int, col: int):
    """A tab character near (line, col) of `text` that explains a YAML error there (the full
    reader's `tab_near`, imported on that error only)."""
    from .full import tab_near as near

    return near(text, line, col)


def _stream(text: str, file: str):
    """The full reader (`full._stream`); it and PyYAML are imported when the fast reader gives
    up, not by every netlist (20 ms of each run)."""
    from .full import _stream as stream

    return stream(text, file)

