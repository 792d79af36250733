"""A `table` source's file: a CSV of `name [unit]` columns (netsim.read.csvio's dialect)
read into the times and values of a `Table` waveform.

The columns are named by their full header or its name part (`time:`, `value:`); the time
must not decrease. Every mistake is a `TableError` at the file's line.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from ..errors import excerpt
from ..read import csvio
from . import waveforms
from .waveforms import TableError


def _is_number(s: str) -> bool:
    """True if s parses as a float."""
    try:
        float(s)
        return True
    except ValueError:
        return False


def read_table(path, time=None, value=None):
    """Read a CSV table: (times, values, time_unit, value_unit); columns named by header text or name part.

    Only a regular file of at most MAX_TABLE_BYTES is read, and its numbers go straight into
    float arrays (netsim.read.csvio): a device, a pipe or a folder, or a larger file, is a
    TableError without a line (the netlist's `file:` is to blame)."""
    name = str(Path(path))
    try:
        return csvio.read_csv(path, lambda lines: _read_table(lines, name, time, value),
                              waveforms.MAX_TABLE_BYTES, "all", TableError)
    except csvio.ReadError as e:
        if e.kind == "missing":
            msg = f"table file '{name}' not found"
        elif e.kind == "special":
            msg = f"table file '{name}' is {e.detail}, not a regular file"
        elif e.kind == "big":
            msg = (f"table file '{name}' is larger than {e.detail}, the most netsim reads for a table"
                   " (netsim.model.waveforms.MAX_TABLE_BYTES)")
        else:
            msg = f"cannot read table file '{name}': {e.detail}"
        raise TableError(msg, path=name) from None


def _read_table(lines, name, time, value):
    """The table of `lines` (see `read_table`), with its errors in the row-by-row reader's order."""
    head = csvio.header_row(lines, ",", lambda lineno, exc: _not_csv(exc, lineno, name))
    if head is None:
        raise TableError(f"table file '{name}' is empty: a header row naming the columns is required", path=name)
    hline, header, _ = head
    if all(_is_number(f) for f in header):
        raise TableError("the first row is numeric: a header row naming the columns is required",
                         line=hline, path=name)
    if len(header) < 2:
        raise TableError(f"the table needs two columns (time and value), the header has {len(header)}",
                         line=hline, path=name)
    names = [csvio.split_header(h)[0] for h in header]

    def shown(i):                    # a header as messages quote it (bounded: a line may be huge)
        return repr(excerpt(header[i], 80))

    def column(key, what):
        """Index of the column that `key` names (full header text first, then the name part)."""
        if isinstance(key, int) and not isinstance(key, bool):
            if 0 <= key < len(header):
                return key
        else:
            key_s = str(key).strip()
            if key_s in header:
                return header.index(key_s)
            hits = [i for i, n in enumerate(names) if n == key_s]
            if len(hits) == 1:
                return hits[0]
            if len(hits) > 1:
                raise TableError(f"{what} column '{excerpt(key_s, 80)}' is ambiguous: "
                                 + ", ".join(shown(i) for i in hits[:20]), line=hline, path=name)
        listed = ", ".join(shown(i) for i in range(min(len(header), 20)))
        more = f" ... ({len(header)} in all)" if len(header) > 20 else ""
        raise TableError(f"no column '{excerpt(key, 80)}' for the {what}; available columns: "
                         + listed + more, line=hline, path=name)

    ti = column(time, "time") if time is not None else None
    vi = column(value, "value") if value is not None else None
    if ti is None:
        ti = 0 if vi != 0 else 1
    if vi is None:
        vi = next(i for i in range(len(header)) if i != ti)

    def exact(lineno, line):
        """One row as the row-by-row reader read it: its two values, or its error."""
        fields = [f.strip() for f in _csv_line(line, lineno, name)]
        out = []
        for idx in (ti, vi):
            cell = fields[idx] if idx < len(fields) else ""
            if cell == "":
                raise TableError(f"missing value in column '{excerpt(header[idx], 80)}'", line=lineno, path=name)
            try:
                x = float(cell)
            except ValueError:
                raise TableError(f"non-numeric value '{excerpt(cell)}' in column '{excerpt(header[idx], 80)}'",
                                 line=lineno, path=name) from None
            if not math.isfinite(x):
                raise TableError(f"non-finite value '{excerpt(cell)}' in column '{excerpt(header[idx], 80)}'",
                                 line=lineno, path=name)
            out.append(x)
        return out

    data, rows = csvio.read_rows(lines, ",", (ti, vi), finite=True, exact=exact)
    if not data.shape[0]:
        raise TableError("the table has no data rows", line=hline, path=name)
    t, v = data[:, 0], data[:, 1]
    bad = np.flatnonzero(t[1:] < t[:-1])
    if bad.size:
        r = int(bad[0]) + 1
        raise TableError(f"time decreases ({t[r]:g} after {t[r - 1]:g})", line=rows.line(r), path=name)
    return t, v, csvio.split_header(header[ti])[1], csvio.split_header(header[vi])[1]


def _not_csv(exc, lineno, name) -> TableError:
    """A line that CSV cannot read."""
    return TableError(f"cannot read the line as CSV: {exc}", line=lineno, path=name)


def _csv_line(line, lineno, name):
    """The fields of one line (quotes as CSV has them); a line CSV cannot read is a TableError."""
    try:
        return csvio.csv_fields(line)
    except csv.Error as e:
        raise _not_csv(e, lineno, name) from None
