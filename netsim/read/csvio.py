"""netsim's one CSV dialect, read and written: a header row of `name [unit]` columns
(`split_header`), `#` comment lines and blank lines skipped, numbers in full precision.

Written (`csv_writer`, `csv_line`, `write_columns`): comma separated, LF line ends, quotes
only where a cell needs them, floats as Python's shortest round-trip `repr`: the transient
results, the ac sweep, the sweep's results.

Read (`read_csv`, `header_row`, `read_rows`): a `table` waveform's file and the measured data
of `netsim compare NETLIST MEASURED.csv`, bounded and streamed:

- only a regular file is read: a device (``/dev/zero`` would never end), a named pipe (it
  would block), a socket or a folder is refused before anything is read;
- at most `MAX_BYTES` are read, counted as they are read (``getsize`` says 0 for a device and
  a file may grow meanwhile), so nothing can make netsim read more;
- the text is decoded and split into lines a chunk at a time, and the numbers go straight
  into float arrays: the memory is that of the numbers (8 bytes a value), not of the text's
  lines and cells as Python objects (14 to 19 times the file before).

A row that the fast path cannot take (a quoted field, an empty cell, a word, a decimal comma
in a cell that also holds one...) goes to the caller's exact per-row reader, which returns its
values or raises the caller's own error for that line, so every message and line number is
that of the row-by-row reader.
"""
from __future__ import annotations

import codecs
import csv
import os
import re
import stat
from array import array
from bisect import bisect_right
from itertools import chain
from operator import itemgetter

import numpy as np

MAX_BYTES = 100 * 2**20   # the largest table or measured CSV netsim reads (100 MiB)
CHUNK = 1 << 18           # bytes read and decoded at a time
BLOCK = 1 << 16           # values formatted and written at a time by `write_columns`
_HEADER = re.compile(r"^(?P<name>.*?)\s*\[(?P<unit>[^\[\]]*)\]$")

_KINDS = ((stat.S_ISDIR, "a folder"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISFIFO, "a named pipe"),
          (stat.S_ISSOCK, "a socket"))
# what str.splitlines breaks at (a table's lines, as read before), and what universal newlines
# do (a measured CSV's lines, as Python's text files read them before)
_ALL_BREAKS = "\n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029"
_NEWLINE = re.compile("\r\n|\r|\n")
BOM = codecs.BOM_UTF8


def size_text(n: int) -> str:
    """A byte count as the limit messages say it: `100 MiB`, or bytes below one MiB."""
    return f"{n / 2**20:g} MiB" if n >= 2**20 else f"{n} bytes"


class ReadError(Exception):
    """The file cannot be read. `kind` is "missing", "os" (an OSError: `detail` is its text,
    `strerror` its reason), "special" (`detail`: what it is, "a character device"), "big"
    (`detail`: the limit, "100 MiB") or "decode" (`detail`: the UnicodeDecodeError's text,
    positions counted in the whole file after its byte order mark)."""

    def __init__(self, kind: str, detail: str, strerror: str | None = None):
        super().__init__(detail)
        self.kind, self.detail, self.strerror = kind, detail, strerror or detail


class Lines:
    """The content lines of a text file as (line number, text without its line break):
    blank lines and lines starting with `#` (after blanks) are counted but not given.

    `breaks`: "all" splits lines where ``str.splitlines`` does (LF, CR LF, CR, VT, FF, FS,
    GS, RS, NEL, LS, PS), "newline" only at LF, CR LF and CR. Use it as a context manager
    (the file is closed on leaving); errors are `ReadError`, from the constructor (missing,
    special, larger than `limit`) or while iterating (a read error, more than `limit`
    bytes, text that is not UTF-8). `drain()` reads the rest, for a caller that has found
    a mistake but owes a reading or decoding error first; `count` is the number of content
    lines read so far, a chunk at a time (all of them after `drain()`)."""

    def __init__(self, path, limit: int = MAX_BYTES, breaks: str = "all"):
        self.path, self.limit = os.fspath(path), int(limit)
        self._split = str.splitlines if breaks == "all" else _split_newline
        self._breaks = _ALL_BREAKS if breaks == "all" else "\r\n"
        self.fd = None
        flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0) \
            | getattr(os, "O_BINARY", 0)
        try:
            self.fd = os.open(self.path, flags)   # non-blocking: a FIFO must not wait for a writer
            st = os.fstat(self.fd)
        except FileNotFoundError as exc:
            self.close()
            raise ReadError("missing", str(exc), exc.strerror) from None
        except OSError as exc:
            self.close()
            raise ReadError("os", str(exc), exc.strerror) from None
        except ValueError:                        # a NUL in the name
            raise ReadError("os", "its name holds a NUL character") from None
        if not stat.S_ISREG(st.st_mode):
            self.close()
            raise ReadError("special", next((k for test, k in _KINDS if test(st.st_mode)),
                                            "not a regular file"))
        if st.st_size > self.limit:
            self.close()
            raise ReadError("big", size_text(self.limit))
        self.count = 0        # content lines read so far (all of them after drain())
        self._it = chain.from_iterable(self._batches())

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def close(self):
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None

    def __iter__(self):
        return self._it

    def __next__(self):
        return next(self._it)

    def drain(self):
        """Read and decode the rest of the file (a ReadError if that fails); `count` is then
        the number of content lines in the whole file."""
        for _ in self._it:
            pass

    def _texts(self):
        """The file's text, a decoded chunk at a time; the last one with `final` True."""
        dec = codecs.getincrementaldecoder("utf-8")()
        n, done, lead = 0, 0, b""      # lead: the first bytes, until they tell whether a BOM starts them
        while True:
            try:
                b = os.read(self.fd, min(CHUNK, self.limit + 1 - n))
            except OSError as exc:
                raise ReadError("os", str(exc), exc.strerror) from None
            n += len(b)
            if n > self.limit:
                raise ReadError("big", size_text(self.limit))
            eof = not b
            if lead is not None:
                lead += b
                if len(lead) < len(BOM) and not eof:
                    continue
                b, lead = (lead[len(BOM):] if lead.startswith(BOM) else lead), None
            pending = len(dec.getstate()[0])
            try:
                text = dec.decode(b, final=eof)
            except UnicodeDecodeError as exc:
                start = done - pending + exc.start
                end = start + (exc.end - exc.start)
                what = (f"byte 0x{exc.object[exc.start]:02x} in position {start}" if end == start + 1
                        else f"bytes in position {start}-{end - 1}")
                raise ReadError("decode", f"'utf-8' codec can't decode {what}: {exc.reason}") from None
            done += len(b)
            yield text, eof
            if eof:
                return

    def _batches(self):
        """Lists of the content lines, one list a chunk (iterated by a C-level chain)."""
        carry = []           # the start of a line that goes on in the next chunk
        lineno = 0
        for text, final in self._texts():
            if final:
                head = "".join(carry) + text
            else:
                # a CR at the end may be the first half of a CR LF: it stays for the next chunk
                end = len(text) - 1 if text.endswith("\r") else len(text)
                cut = max(text.rfind(c, 0, end) for c in self._breaks) + 1
                if cut == 0:
                    carry.append(text)
                    continue
                head, tail = text[:cut], text[cut:]
                if carry:
                    head = "".join(carry) + head
                carry = [tail] if tail else []
            parts = self._split(head)
            batch = [(i, line) for i, line in enumerate(parts, lineno + 1)
                     if (s := line.lstrip()) and s[0] != "#"]
            lineno += len(parts)
            self.count += len(batch)
            yield batch


def _split_newline(text: str) -> list:
    parts = _NEWLINE.split(text)
    if parts and parts[-1] == "":
        parts.pop()
    return parts


class LineMap:
    """The file line of each data row, kept as the rows where the numbering jumps (after a
    comment or a blank line) rather than one number a row."""

    def __init__(self):
        self.rows, self.lines = [], []

    def line(self, row: int) -> int:
        i = bisect_right(self.rows, row) - 1
        return self.lines[i] + (row - self.rows[i])


def read_rows(lines, delimiter: str, take, width: int | None = None, decimal_comma: bool = False,
              finite: bool = False, exact=None):
    """The data rows of `lines` ((line number, text) pairs) as a (rows × len(take)) float
    array of the columns `take` (indices), and a LineMap of the rows' line numbers.

    The fast path splits a line at `delimiter` and reads the cells with `float` (after turning
    decimal commas into points, with `decimal_comma`). A row it cannot read as it stands (a
    quote, a cell `float` refuses, not `width` fields, a value not finite with `finite`) is
    given to `exact(lineno, line)`, which returns the row's values (len(take) floats) or
    raises the caller's error for that line."""
    take = list(take)
    k = len(take)
    get = itemgetter(*take) if k > 1 else (lambda f, i=take[0]: (f[i],))
    flat = array("d")
    extend = flat.extend
    lmap = LineMap()
    rows_at, lines_at = lmap.rows, lmap.lines
    nxt, r = -1, 0
    for lineno, line in lines:
        if lineno != nxt:
            rows_at.append(r)
            lines_at.append(lineno)
        nxt = lineno + 1
        text = line.replace(",", ".") if decimal_comma else line
        try:
            if '"' in text:
                raise ValueError
            fields = text.split(delimiter)
            if width is not None and len(fields) != width:
                raise ValueError
            vals = [*map(float, get(fields))]
            if finite:
                s = sum(vals)            # inf or NaN if any value is (or if the sum overflows)
                if s - s:
                    raise ValueError
        except (ValueError, IndexError):
            vals = exact(lineno, line)
        extend(vals)
        r += 1
    data = np.frombuffer(flat, dtype=float) if len(flat) else np.empty(0)
    return data.reshape(-1, k), lmap


def csv_fields(line: str, delimiter: str = ","):
    """The fields of one line as the csv module reads it, a line at a time (quotes; without
    them the same as a split, which has no field size limit)."""
    if '"' not in line:
        return line.split(delimiter)
    return next(csv.reader([line], delimiter=delimiter), [])


# ------------------------------------------------------------------ the header row


def split_header(text: str) -> tuple:
    """A `name [unit]` column header as (name, unit); unit is None without brackets (or
    with empty ones). `"acc_z [m/s^2]"` -> ("acc_z", "m/s^2"), `"t[s]"` -> ("t", "s")."""
    text = text.strip()
    m = _HEADER.match(text)
    if not m:
        return text, None
    return m["name"], (m["unit"].strip() or None)


def header_row(lines, delimiter: str | None = ",", error=None):
    """The first content line of `lines` as the header row.

    Parameters
    ----------
    lines : Lines or iterable of (int, str)
        The content lines (line number, text).
    delimiter : str or None
        The cells' separator; None: the one of ``,`` ``;`` tab the line holds most (``,``
        if it holds none), as a measured CSV is read.
    error : callable, optional
        ``error(line number, csv.Error)`` -> the exception to raise for a line CSV cannot
        read (the caller's own error); without it the csv.Error itself is raised.

    Returns
    -------
    tuple or None
        (line number, the cells stripped, the delimiter); None for a file without a line.
    """
    first = next(iter(lines), None)
    if first is None:
        return None
    lineno, line = first
    if delimiter is None:
        delimiter = max((",", ";", "\t"), key=line.count) if any(d in line for d in ",;\t") else ","
    try:
        cells = csv_fields(line, delimiter)
    except csv.Error as exc:
        if error is None:
            raise
        raise error(lineno, exc) from None
    return lineno, [c.strip() for c in cells], delimiter


def read_csv(path, parse, limit: int = MAX_BYTES, breaks: str = "all", mistake=Exception):
    """Open a CSV file bounded (`Lines`) and return what `parse(lines)` makes of it.

    Parameters
    ----------
    path : str or path-like
        The file; only a regular file is read, at most `limit` bytes.
    parse : callable
        ``parse(lines)`` -> the result; it reads the header (`header_row`) and the rows
        (`read_rows`) and raises the caller's errors for the content.
    limit : int
        The most bytes read.
    breaks : str
        Where lines break: "all" (``str.splitlines``) or "newline" (LF, CR LF, CR).
    mistake : type or tuple of types
        The caller's error for the content: raised only once the rest of the file has been
        read and decoded, so that a file that cannot be read or is not UTF-8 says so first.

    Raises
    ------
    ReadError
        The file is missing, special, too large, unreadable or not UTF-8.
    """
    with Lines(path, limit, breaks) as lines:
        try:
            return parse(lines)
        except mistake:
            lines.drain()
            raise


# ------------------------------------------------------------------ writing


def csv_writer(fh):
    """A `csv.writer` of netsim's dialect on `fh` (opened with newline="")."""
    return csv.writer(fh, lineterminator="\n")


def csv_line(cells) -> str:
    """One row as `csv_writer` writes it, with its new line."""
    import io

    buf = io.StringIO()
    csv_writer(buf).writerow(cells)
    return buf.getvalue()


def write_columns(fh, header, columns, block: int = BLOCK) -> None:
    """Write the header row, then the float `columns` row by row.

    Parameters
    ----------
    fh : text file
        Opened for writing with newline="" (`atomic_write` opens it so).
    header : list of str
        The column headers, `name [unit]`; quoted where a header needs it.
    columns : sequence of array-like
        The columns (equal lengths), converted to float.
    block : int
        About how many values are formatted at a time: the memory beyond the columns is one
        block, not a copy of the whole table. The text does not depend on it.

    Each value is written as Python's shortest round-trip `repr` (``0.1``, ``nan``,
    ``-inf``), rows ending with LF: the same text as `csv_writer` writing the reprs.
    """
    columns = [np.asarray(c, dtype=float).reshape(-1) for c in columns]
    n = columns[0].size if columns else 0
    width = len(columns)
    rows = max(1, block // max(width, 1))
    fh.write(csv_line(header))
    buf = np.empty((min(rows, n), width))
    for i in range(0, n, rows):
        b = buf[: min(rows, n - i)]
        for j, c in enumerate(columns):
            b[:, j] = c[i:i + rows]
        fh.write("".join([",".join(map(repr, r)) + "\n" for r in b.tolist()]))
