"""The results file of a sweep, `DIR/NAME_sweep.csv`, and its plan `NAME_sweep.json`:
one row per finished point, appended and pushed to the disk as each point finishes;
on `--resume` read back line by line and checked against the plan (`Results.scan`), the
lines it cannot keep moved to `NAME_sweep.skipped` (`Results.repair`); at the end
rewritten in point order, with a Parquet copy when pyarrow is importable.

The rows are written in netsim's CSV dialect (netsim.read.csvio). They are read back here
with the csv module, a record at a time from the file's bytes, not by csvio's float reader:
a row holds text (status, error, worker) and resume must keep every byte it does not
understand, and say on which line it is.
"""
from __future__ import annotations

import csv
import json
import os
import re
from dataclasses import dataclass, field

from ..errors import InputError, Pos
from ..read.csvio import csv_line, csv_writer
from .options import CLI

TAIL = ["status", "error", "seconds", "finished", "worker"]   # the columns after the metrics


@dataclass
class Line:
    """A line of the results file that resume does not keep: its number (1-based), its
    bytes as they are in the file, why, and the point it seems to be of (None: unknown)."""

    number: int
    raw: bytes
    reason: str
    point: int | None = None


@dataclass
class Scan:
    """What `Results.scan` found in a results file, without changing it."""

    state: str                    # "missing", "empty", "torn header", "header" or "other"
    rows: dict = field(default_factory=dict)      # point -> row (str cells), the rows kept
    good: list = field(default_factory=list)      # bytes of each kept record, in file order
    bad: list = field(default_factory=list)       # Line: malformed or undecodable, skipped
    torn: Line | None = None      # the last line, cut short by a kill while it was written
    reason: str = ""              # with "other": why the first line is not the header
    where: dict = field(default_factory=dict)     # point -> the line number of its row

    @property
    def keeps(self) -> bool:
        """Whether the file holds anything that may be a result (a row, even a bad one)."""
        return bool(self.rows or self.bad)


_POINT = re.compile(r"[0-9]{1,15}")
_LEAD = re.compile(rb"([0-9]{1,15}),")


def _decode_torn(data: bytes) -> str | None:
    """Text of bytes that may end inside a UTF-8 character (cut there); None if undecodable."""
    import codecs

    try:
        return codecs.getincrementaldecoder("utf-8")().decode(data, final=False)
    except UnicodeDecodeError:
        return None


def _not_utf8(raw: bytes) -> str | None:
    """Why a line is not UTF-8 text (the byte and its column), or None if it is."""
    try:
        raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        return f"not UTF-8 text (byte 0x{raw[exc.start]:02x} at column {exc.start + 1})"
    return None


def one_line(text) -> str:
    """An error message as one line of the results file (a row is always one line)."""
    return re.sub(r"\s*[\r\n]+\s*", " ", str(text or "")).strip()


class Results:
    """The results CSV, appended one flushed row per finished point (resumable).

    `points` (the plan's points) lets `scan` check each row against the plan: its point
    number in range, its parameter values those of that point."""

    def __init__(self, path: str, header: list, points: list | None = None):
        self.path, self.header, self.points = path, header, points

    # ---- reading
    def scan(self) -> Scan:
        """Read the file and sort its lines into rows kept, lines skipped (with the reason)
        and a torn last line; nothing is changed. The first line must be the header, or a
        start of it (a sweep killed while writing it: "torn header")."""
        import stat

        try:
            if not stat.S_ISREG(os.stat(self.path).st_mode):
                raise InputError(f"the results file {self.path} is not a regular file", None,
                                 "choose another --out")
            with open(self.path, "rb") as fh:
                data = fh.read()
        except FileNotFoundError:
            return Scan("missing")
        except OSError as exc:
            raise InputError(f"cannot read the results file {self.path}: {exc.strerror or exc}", None,
                             "drop --resume to start anew, or choose another --out") from None
        if not data:
            return Scan("empty")
        head = _header_line(self.header)
        nl = data.find(b"\n")
        if nl < 0:                                  # one line, cut short: a torn header?
            text = _decode_torn(data)
            if text is not None and head.startswith(text.lstrip("\ufeff")):
                return Scan("torn header")
            return Scan("other", reason="its first line is not the header of a sweep's results")
        first = data[:nl + 1]
        why = _not_utf8(first)
        if why:
            return Scan("other", reason=f"its first line is {why}")
        cells = _cells_of(first.decode("utf-8").lstrip("\ufeff"))
        if cells != self.header:
            return Scan("other", reason="other columns")
        parts = data[nl + 1:].split(b"\n")
        lines = [x + b"\n" for x in parts[:-1]]
        sc = Scan("header")
        i = 0
        while i < len(lines):
            number = i + 2
            raw = lines[i]
            if not raw.strip():                     # an empty line holds no result
                i += 1
                continue
            lead = _LEAD.match(raw)
            guess = int(lead.group(1)) if lead else None
            why = _not_utf8(raw)
            span = 1
            if why is None:
                cells, span = _record(lines, i)
                why = "not a row of CSV cells" if cells is None else self._check(cells, sc.where)
                err = len(self.header) - len(TAIL) + 1
                if why is None and span > 1 and any("\n" in c or "\r" in c for j, c in enumerate(cells) if j != err):
                    why = "a quoted cell other than the error runs over several lines"
            if why is None:
                p = int(cells[0])
                sc.rows[p] = dict(zip(self.header, cells))
                sc.good.append(b"".join(lines[i:i + span]))
                sc.where[p] = number
                i += span
            else:
                sc.bad.append(Line(number, raw, why, guess if self._in_plan(guess) else None))
                i += 1
        tail = parts[-1]
        if tail:
            number = len(lines) + 2
            text = _decode_torn(tail)
            cells = _cells_of(text, strict=False) if text is not None else None
            if cells is not None and len(cells) <= len(self.header) and re.fullmatch(r"[0-9]*", cells[0]):
                p = int(cells[0]) if len(cells) > 1 and cells[0] else None
                sc.torn = Line(number, tail, "cut short", p if self._in_plan(p) else None)
            else:
                why = _not_utf8(tail) or "not a row of CSV cells"
                lead = _LEAD.match(tail)
                guess = int(lead.group(1)) if lead else None
                sc.bad.append(Line(number, tail, why + ", and not ended by a new line",
                                   guess if self._in_plan(guess) else None))
        return sc

    def _in_plan(self, p) -> bool:
        return p is not None and (self.points is None or p < len(self.points))

    def _check(self, cells: list, seen: dict) -> str | None:
        """Why a record is not a row of this sweep, or None if it is."""
        h = self.header
        if len(cells) != len(h):
            return f"{len(cells)} cells where the header has {len(h)}"
        if not _POINT.fullmatch(cells[0]):
            return f"the point {cells[0]!r} is not a point number"
        p = int(cells[0])
        if self.points is not None and p >= len(self.points):
            return f"point {p} is not in this sweep of {len(self.points)} points (0 to {len(self.points) - 1})"
        t = len(h) - len(TAIL)                      # status, error, seconds, finished, worker
        for j in [*range(1, t), t + 2, t + 3]:      # the numbers: parameters, metrics, times
            if cells[j] != "":
                try:
                    float(cells[j])
                except ValueError:
                    return f"its {h[j]} is {cells[j]!r}, not a number"
        if self.points is not None:
            for j, x in enumerate(self.points[p]):
                c = cells[1 + j]
                if c == "" or float(c) != float(x):
                    return f"its {h[1 + j]} is {c!r}, where point {p} of the plan has {float(x)!r}"
        if cells[t] not in ("ok", "error"):
            return f"its status is {cells[t]!r}, not ok or error"
        if p in seen:
            return f"a second row of point {p} (the first is on line {seen[p]}, and is kept)"
        return None

    def finished(self) -> dict:
        """Rows already in the file, by point; a torn last line is dropped from the file and
        malformed lines are moved to `skipped_path` (see `repair`)."""
        sc = self.scan()
        if sc.state == "other":
            raise self.other(sc)
        self.repair(sc)
        return sc.rows

    def other(self, sc: Scan) -> InputError:
        """The error for a file that is not this sweep's results (it is left as it is)."""
        return InputError(f"{self.path} holds the results of another sweep ({sc.reason})", CLI,
                          "drop --resume to start anew (this replaces the file), or choose another --out")

    # ---- repairing
    @property
    def skipped_path(self) -> str:
        """Where the lines that resume skips are kept, byte for byte: NAME_sweep.skipped."""
        root, ext = os.path.splitext(self.path)
        return root + ".skipped"

    def repair(self, sc: Scan) -> list:
        """Make the file hold the header and the rows kept, ending with a new line: the
        lines skipped are first added to `skipped_path` (never lost), the torn last line is
        dropped. Returns the warnings and notes to show (`FILE:LINE: warning: ...`)."""
        from ..model.results import atomic_write

        said = []
        if sc.bad:
            old = b""
            try:
                with open(self.skipped_path, "rb") as fh:
                    old = fh.read()
            except FileNotFoundError:
                pass
            except OSError as exc:
                raise InputError(f"cannot read {self.skipped_path}: {exc.strerror or exc}", None) from None
            have = set(old.split(b"\n"))
            add = [ln.raw.rstrip(b"\n") for ln in sc.bad if ln.raw.rstrip(b"\n") not in have]
            if add:
                blob = old + (b"" if not old or old.endswith(b"\n") else b"\n") + b"\n".join(add) + b"\n"
                atomic_write(self.skipped_path, lambda fh: fh.write(blob), mode="wb",
                             what="the skipped lines of the results")
            for ln in sc.bad[:MAX_SAID]:
                if ln.point is not None and ln.point in sc.rows:
                    then = f"point {ln.point} keeps its row of line {sc.where[ln.point]}"
                elif ln.point is not None:
                    then = f"point {ln.point} runs again"
                else:
                    then = "the points without a row run again"
                said.append(f"{self.path}:{ln.number}: warning: {ln.reason}: the line is skipped"
                            f" (kept in {self.skipped_path}); {then}")
            if len(sc.bad) > MAX_SAID:
                said.append(f"{self.path}: warning: {len(sc.bad) - MAX_SAID} more lines skipped"
                            f" (all kept in {self.skipped_path}); the points without a row run again")
        if sc.torn is not None:
            p = sc.torn.point
            said.append(f"{self.path}:{sc.torn.number}: note: the last line is cut short (the sweep was"
                        " stopped while writing it) and is dropped; "
                        + (f"point {p} runs again" if p is not None and p not in sc.rows
                           else "the points without a row run again"))
        if sc.bad or sc.torn is not None:
            body = _header_line(self.header).encode("utf-8") + b"".join(sc.good)
            atomic_write(self.path, lambda fh: fh.write(body), mode="wb", what="results")
        return said

    # ---- writing
    def start(self):
        """Begin the file anew: the header alone, written atomically; then open to append."""
        from ..model.results import atomic_write

        atomic_write(self.path, lambda fh: fh.write(_header_line(self.header)), what="results")
        self.open(fresh=False)

    def open(self, fresh: bool):
        """Open for appending (a fresh file gets the header)."""
        try:
            os.makedirs(os.path.dirname(os.path.abspath(self.path)), exist_ok=True)
            self.fh = open(self.path, "w" if fresh else "a", newline="", encoding="utf-8")
        except OSError as exc:
            raise InputError(f"cannot write results to '{self.path}': {exc.strerror or exc}", None) from None
        self.w = csv_writer(self.fh)
        if fresh:
            self.w.writerow(self.header)
            self._sync()

    def write(self, row: dict):
        """Append one row and push it to the disk."""
        try:
            self.w.writerow(_cells(row, self.header))
            self._sync()
        except OSError as exc:       # a full disk: the rows before are kept, a torn one is dropped
            raise InputError(f"cannot write results to '{self.path}': {exc.strerror or exc}", None,
                             "the rows written are kept; --resume runs the rest") from None

    def _sync(self):
        """Flush the row to the file and the file to the disk."""
        self.fh.flush()
        os.fsync(self.fh.fileno())

    def close(self):
        """Close the file (kept rows stay)."""
        if getattr(self, "fh", None):
            self.fh.close()
            self.fh = None


MAX_SAID = 20      # skipped lines named one by one; the rest are counted


def _cells_of(text: str, strict: bool = True) -> list | None:
    """The cells of one line of CSV ([""] for an empty one); None if it is not CSV.
    Not `strict`: the start of a line, which may end inside a quoted cell."""
    try:
        return next(csv.reader([text], strict=strict), None) or [""]
    except csv.Error:
        return None


def _header_line(header: list) -> str:
    """The header as the CSV writer writes it, with its new line."""
    return csv_line(header)


def _record(lines: list, i: int):
    """The CSV record starting at lines[i] -> (cells, lines it spans); (None, 1) if none."""
    def feed():
        for raw in lines[i:]:
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError:
                return
            yield text

    reader = csv.reader(feed(), strict=True)
    try:
        cells = next(reader)
    except (csv.Error, StopIteration):
        return None, 1
    return cells, max(reader.line_num, 1)


def read_plan(path: str) -> dict | None:
    """The plan written beside the results (None when there is none); one that cannot be
    read as a plan is an InputError naming it."""
    hint = ("restore it from where the results were made; or, to start anew, move it and the"
            " results away or drop --resume, which replaces them")
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise InputError(f"cannot read the sweep plan {path}: {exc.strerror or exc}", None, hint) from None
    try:
        old = json.loads(data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise InputError(f"{path} is not a sweep plan: byte 0x{data[exc.start]:02x} at offset {exc.start}"
                         " is not UTF-8 text", Pos(path), hint) from None
    except json.JSONDecodeError as exc:
        raise InputError(f"{path} is not a sweep plan: {exc.msg}", Pos(path, exc.lineno, exc.colno),
                         hint) from None
    if not isinstance(old, dict) or not isinstance(old.get("points"), list):
        raise InputError(f"{path} is not a sweep plan (no list of points)", Pos(path), hint)
    return old


def _cells(row: dict, header: list) -> list:
    """A row's CSV cells: floats in full precision (repr), missing values empty."""
    return ["" if row.get(k) is None else (repr(row[k]) if isinstance(row[k], float) else row[k]) for k in header]


def write_rows(fh, header, rows):
    """Write the header and the rows as CSV."""
    w = csv_writer(fh)
    w.writerow(header)
    w.writerows(_cells(r, header) for r in rows)


def write_parquet(csv_path: str, path: str) -> str | None:
    """Write the Parquet copy of the results when pyarrow is importable."""
    try:
        import pyarrow.csv as pcsv
        import pyarrow.parquet as pq
    except ImportError:
        return None
    from ..model.results import atomic_write

    table = pcsv.read_csv(csv_path)
    return atomic_write(path, lambda fh: pq.write_table(table, fh), mode="wb", what="the Parquet copy")
