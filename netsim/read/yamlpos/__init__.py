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
"""
from __future__ import annotations

import os
import re
import stat
from array import array
from bisect import bisect_right
from itertools import repeat as _repeat
from operator import itemgetter
from sys import intern as _intern
from typing import NamedTuple

import yaml

from ...errors import InputError, Pos

MAX_BYTES = int(os.environ.get("NETSIM_MAX_BYTES", 64 * 1024 * 1024))  # a 3e5-element netlist is ~20 MB
MAX_NODES = 20_000_000
MAX_ALIAS_NODES = 100_000  # nodes that aliases may add by repetition
MAX_DEPTH = 100            # collections nested deeper are refused (a netlist needs ~6 levels)
_FAST_DEPTH = 20           # block or flow nesting beyond this: the full reader decides

_INT = re.compile(r"^[-+]?[0-9]+$")
_HEX = re.compile(r"^0x[0-9a-fA-F]+$")
_OCT = re.compile(r"^0o[0-7]+$")
_FLOAT = re.compile(r"^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$")
_INF = re.compile(r"^[-+]?\.(inf|Inf|INF)$")
_NAN = re.compile(r"^\.(nan|NaN|NAN)$")

_PLAIN_TAGS = frozenset((
    "tag:yaml.org,2002:str", "tag:yaml.org,2002:int", "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:bool", "tag:yaml.org,2002:null", "tag:yaml.org,2002:timestamp",
))

try:  # the C parser is several times faster and keeps marks too
    from yaml._yaml import CParser as _Parser
except ImportError:  # pragma: no cover - PyYAML built without libyaml
    from yaml.parser import Parser
    from yaml.reader import Reader
    from yaml.scanner import Scanner

    class _Parser(Reader, Scanner, Parser):
        def __init__(self, stream):
            Reader.__init__(self, stream)
            Scanner.__init__(self)
            Parser.__init__(self)


# ---------------------------------------------------------------- scalars

_WORDS = {"": None, "~": None, "null": None, "Null": None, "NULL": None,
          "true": True, "True": True, "TRUE": True, "false": False, "False": False, "FALSE": False}
_NUMBER_START = frozenset("0123456789+-.")     # (and "~", a null, is in _WORDS)
_PLAIN_CACHE: dict = {}


def resolve_plain(text: str):
    """Type of a plain (unquoted) scalar by the YAML 1.2 core schema (memoised: netlists
    repeat the same few words thousands of times)."""
    try:
        return _PLAIN_CACHE[text]
    except KeyError:
        pass
    val = _resolve_plain(text)
    if len(_PLAIN_CACHE) < 200_000:
        _PLAIN_CACHE[text] = val
    return val


def _resolve_plain(text: str):
    if text[:1] not in _NUMBER_START:      # names: most scalars, settled by one look-up
        return _WORDS.get(text, text) if len(text) <= 5 else text
    if _INT.match(text):
        return _int(text, 10)
    if _HEX.match(text):
        return _int(text, 16)
    if _OCT.match(text):
        return _int(text, 8)
    if _FLOAT.match(text):
        return float(text)
    if _INF.match(text):
        return float("-inf") if text.startswith("-") else float("inf")
    if _NAN.match(text):
        return float("nan")
    return text


def _int(text: str, base: int):
    """An integer scalar; one Python will not turn from or into decimal text (beyond 4300
    digits, `sys.get_int_max_str_digits`) stays text: every use of such a number is an
    error that the value's reader reports, or text where text is expected (a title)."""
    try:
        value = int(text, base)
        if len(text) > 640:             # the least limit Python allows
            str(value)
    except ValueError:
        return text
    return value


class _Scalars(dict):
    """Raw scalar text (quotes included for quoted ones) -> value, for one document. Short
    names are interned: the keys of a million element mappings are then one "type" string,
    the one netsim looks up."""

    def __missing__(self, raw):
        c = raw[:1]
        val = raw[1:-1] if c in ("'", '"') else _resolve_plain(raw)
        if type(val) is str and len(val) <= 16:
            val = _intern(val)
        self[raw] = val
        return val


# ---------------------------------------------------------------- positions

class _Mark(NamedTuple):
    line: int       # 0-based, like the parser's marks
    column: int


class _Source:
    """One document's text, for the positions the fast reader works out when asked."""

    __slots__ = ("file", "text", "starts", "scalars")

    def __init__(self, file: str, text: str, starts):
        self.file = file
        self.text = text
        self.starts = starts        # offset of each line's first character, and len(text) + 1

    def line(self, i: int) -> str:
        return self.text[self.starts[i]:self.starts[i + 1] - 1]

    @property
    def nlines(self) -> int:
        return len(self.starts) - 1


def _file_of(s) -> str:
    return s if isinstance(s, str) else s.file


class _Located:
    """What LMap and LList share: the file, the own mark (worked out on first use when the
    fast reader kept only a line) and the position; pickled state restored slot by slot."""

    __slots__ = ()

    @property
    def file(self) -> str:
        try:
            return _file_of(self._s)
        except AttributeError:
            return "<string>"

    @property
    def mark(self):
        try:
            m = self._m
        except AttributeError:
            return None
        if type(m) is int:
            _resolve(self)
            m = self._m
        return m

    @property
    def pos(self) -> Pos:
        m = self.mark
        return Pos(self.file, m.line + 1, m.column + 1) if m is not None else Pos(self.file, 1, 1)

    def __setstate__(self, state):
        for k, v in state.items():
            setattr(self, k, v)


class LMap(_Located, dict):
    """A mapping that knows its own position and those of its keys and values.

    Positions are kept as the parser's marks, or (from the fast reader) as the line of the
    mapping, and turned into `Pos` only when asked for.
    """

    __slots__ = ("_s", "_m", "_k", "_v")

    # _s: file name, or the _Source of the fast reader
    # _m: own mark; or an int, a line: then _k = n, the n-th flow collection of that line
    # _k, _v: key -> mark and key -> value mark; or _k a _Block (a block mapping's key lines)

    def _pos(self, mark) -> Pos:
        if mark is None:
            return self.pos
        return Pos(self.file, mark.line + 1, mark.column + 1)

    @_Located.pos.setter
    def pos(self, value: Pos):
        self._s = value.file
        self._m = _Mark(value.line - 1, value.col - 1)

    def _marks(self):
        """(key marks, value marks), or None if this mapping has no positions."""
        if self.mark is None:
            return None
        try:
            return self._k, self._v
        except AttributeError:
            return None

    def where(self, key) -> Pos:
        """Position of the value under `key` (or of the mapping itself if absent)."""
        marks = self._marks()
        if marks is None:
            return self.pos
        k, v = marks
        if type(k) is _Block:
            return self._pos(k.value_mark(self, key))
        return self._pos(v.get(key))

    def where_key(self, key) -> Pos:
        """Position of `key` itself."""
        marks = self._marks()
        if marks is None:
            return self.pos
        k = marks[0]
        if type(k) is _Block:
            return self._pos(k.key_mark(self, key))
        return self._pos(k.get(key))

    def __reduce__(self):   # pickles (and copies) as it was read, positions resolved
        self._marks()
        state = {s: getattr(self, s) for s in self.__slots__ if hasattr(self, s)}
        return (LMap, (), state, None, iter(self.items()))


class LList(_Located, list):
    """A sequence that knows its own position and those of its items."""

    __slots__ = ("_s", "_m", "_i")

    def _items(self) -> list:
        if self.mark is None:
            return []
        try:
            return self._i
        except AttributeError:
            return []

    @property
    def item_pos(self) -> list:
        return [self.where(i) for i in range(len(self._items()))]

    def where(self, i: int) -> Pos:
        """Position of item `i`."""
        marks = self._items()
        if 0 <= i < len(marks):
            m = marks[i]
            return Pos(self.file, m.line + 1, m.column + 1)
        return self.pos

    def __reduce__(self):
        self._items()
        state = {s: getattr(self, s) for s in self.__slots__ if hasattr(self, s)}
        return (LList, (), state, iter(self))


class _Block:
    """Positions of a block mapping from the fast reader: its keys' lines and indentation;
    key and value marks are worked out one key at a time, when asked for."""

    __slots__ = ("src", "col", "lines", "_index")

    def __init__(self, src: _Source, col: int):
        self.src = src
        self.col = col
        self.lines = array("l")     # line of each key, in insertion order
        self._index = None

    def line_of(self, owner: LMap, key):
        """The line of `key` (None if absent, or if the mapping has changed since reading)."""
        index = self._index
        if type(index) is dict:
            return index.get(key)
        if key not in owner or len(owner) != len(self.lines):
            return None
        if index is None or index < 8:      # a few look-ups: find the key where it is
            from operator import indexOf

            self._index = (index or 0) + 1
            return self.lines[indexOf(owner, key)]
        self._index = dict(zip(owner.keys(), self.lines))
        return self._index.get(key)

    def key_mark(self, owner: LMap, key):
        i = self.line_of(owner, key)
        return None if i is None else _Mark(i, self.col)

    def value_mark(self, owner: LMap, key):
        i = self.line_of(owner, key)
        if i is None:
            return None
        value = owner[key]
        if isinstance(value, (LMap, LList)):
            return value.mark
        line = _scan(self.src, i)       # a scalar or nothing: the key's own line says where
        return line.value_mark


def _resolve(obj):
    """Positions of a collection the fast reader built: re-read its logical line."""
    nth = obj._k if type(obj) is LMap else obj._i
    line = _scan(obj._s, obj._m)
    _set_marks(obj, line.collections()[nth])


def _set_marks(obj, tree):
    kind, mark, body = tree
    obj._m = mark
    if kind == "m":
        obj._k = {}
        obj._v = {}
        for (kt, vt), key in zip(body, obj.keys()):
            obj._k[key] = kt[1]
            obj._v[key] = vt[1]
    else:
        obj._i = [t[1] for t in body]


# ---------------------------------------------------------------- entry points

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


_BREAKS = re.compile("\r\n|[\r\n\x85\u2028\u2029]")


def line_col(text: str, index: int) -> tuple:
    """(line, column), 1-based, of `text[index]`, counted as the YAML parser counts its marks:
    a break is LF, CR LF, CR, NEL, LS or PS; a byte order mark that starts the text is not a
    column."""
    head = text[:index]
    if head.startswith("\ufeff"):
        head = head[1:]
    line, start = 1, 0
    for m in _BREAKS.finditer(head):
        line += 1
        start = m.end()
    return line, len(head) - start + 1


# ---------------------------------------------------------------- the full reader

class _Later(Exception):
    """A mistake found while building; reported once the parser has read the document,
    since a YAML error anywhere in it comes first (as when a whole tree was composed)."""

    def __init__(self, error: InputError):
        self.error = error


class _Frame:
    __slots__ = ("obj", "mark", "anchor", "size", "replay", "key", "kmark", "kmarks", "vmarks",
                 "imarks")

    def __init__(self, obj, mark, anchor, recording):
        self.obj = obj
        self.mark = mark
        self.anchor = anchor
        self.size = 1
        self.replay = [] if recording else None
        self.key = _NO_KEY
        self.kmark = None


_NO_KEY = object()
_OPEN = object()


def _stream(text: str, file: str):
    """The full reader: PyYAML's event stream straight into LMap/LList, with its marks."""

    def pos(mark) -> Pos:
        return Pos(file, mark.line + 1, mark.column + 1)

    def syntax(exc) -> InputError:
        if isinstance(exc, yaml.MarkedYAMLError):
            mark = exc.problem_mark or exc.context_mark
            where = pos(mark) if mark else Pos(file, 1, 1)
            return InputError(f"YAML syntax: {exc.problem or exc.context}", where)
        if isinstance(exc, yaml.reader.ReaderError):
            return _reader_error(exc, text, file)
        return InputError(f"YAML syntax: {exc}", Pos(file, 1, 1))

    try:
        parser = _Parser(text)
    except UnicodeEncodeError as exc:       # a lone surrogate: text that no file can hold
        raise InputError(f"not valid text: a lone surrogate (U+{ord(text[exc.start]):04X})"
                         " is not a character", Pos(file, *line_col(text, exc.start))) from None
    try:
        return _stream_events(parser, file, pos)
    except yaml.YAMLError as exc:
        raise syntax(exc) from None
    finally:
        dispose = getattr(parser, "dispose", None)
        if dispose is not None:
            dispose()


def _reader_error(exc, text: str, file: str) -> InputError:
    """A character YAML does not allow (a control character, U+FFFE, ...), at its line and
    column, on one line. libyaml counts `position` in bytes of UTF-8, PyYAML's own reader in
    characters."""
    index = exc.position
    if exc.encoding != "unicode":
        index = len(text.encode("utf-8", "surrogatepass")[:index].decode("utf-8", "replace"))
    ch = exc.character
    what = f"unacceptable character #x{ch:04x}" if isinstance(ch, int) else \
        f"unacceptable byte #x{ch[0]:02x}" if isinstance(ch, bytes) and ch else "unacceptable character"
    return InputError(f"YAML syntax: {what}: {exc.reason}", Pos(file, *line_col(text, index)),
                      "write it as an escape in a double-quoted string, or delete it")


def tab_near(text: str, line: int, col: int) -> tuple | None:
    """(line, column), 1-based, of the tab that a YAML error at `line`:`col` (1-based) is
    about: one at that place, or in the indentation of that line; None if there is none.
    (PyYAML's words for it, "found character that cannot start any token", do not say.)"""
    if "\t" not in text:
        return None
    lines = text.split("\n")
    if not 1 <= line <= len(lines):
        return None
    s = lines[line - 1]
    if s[col - 1:col] == "\t":
        return line, col
    indent = s[:len(s) - len(s.lstrip(" \t"))]
    if "\t" in indent:
        return line, indent.index("\t") + 1
    return None


def _stream_events(parser, file, pos):
    get = parser.get_event
    ev = get()                      # StreamStart
    ev = get()
    if isinstance(ev, yaml.StreamEndEvent):
        raise InputError("the file is empty", Pos(file, 1, 1),
                         hint="a netlist starts with 'netsim: 1'")
    # DocumentStart
    anchors: dict = {}              # name -> (value, mark, size, replay) or _OPEN
    stack: list = []
    later = None                    # the first building mistake, reported after parsing
    count = 0
    alias_nodes = 0
    root = _NO_KEY
    ScalarEvent, AliasEvent = yaml.ScalarEvent, yaml.AliasEvent
    MappingStart, SequenceStart = yaml.MappingStartEvent, yaml.SequenceStartEvent
    MappingEnd, SequenceEnd = yaml.MappingEndEvent, yaml.SequenceEndEvent
    cache = _PLAIN_CACHE

    def add(value, mark, size, replay, collection):
        """Put a finished node into its parent (or make it the document)."""
        nonlocal root
        if not stack:
            root = value
            return
        fr = stack[-1]
        if fr.replay is not None:
            fr.replay.append(replay)
            fr.size += size
        obj = fr.obj
        if type(obj) is LList:
            obj.append(value)
            fr.imarks.append(mark)
        elif fr.key is _NO_KEY:
            if collection:
                raise _Later(InputError("a mapping key must be a plain name", pos(mark)))
            if value in obj:
                first = fr.kmarks[value]
                raise _Later(InputError(
                    f"duplicate key '{value}' (first defined at line {first.line + 1});"
                    " YAML would silently keep only the last one", pos(mark)))
            fr.key, fr.kmark = value, mark
        else:
            key = fr.key
            obj[key] = value
            fr.kmarks[key] = fr.kmark
            fr.vmarks[key] = mark
            fr.key = _NO_KEY

    def count_node(mark):
        nonlocal count
        count += 1
        if count > MAX_NODES:
            raise _Later(InputError(f"the document expands to more than {MAX_NODES} nodes", pos(mark)))

    def replay(tree):
        """Count what repeating an anchored node adds, node by node, as the expansion would."""
        nonlocal alias_nodes
        todo = [tree]
        while todo:
            t = todo.pop()
            count_node(t[0])
            if len(t) > 1:          # a collection: (mark, size, children)
                alias_nodes += t[1]
                if alias_nodes > MAX_ALIAS_NODES:
                    raise _Later(InputError(
                        f"YAML aliases expand to more than {MAX_ALIAS_NODES} nodes"
                        " (an alias bomb?)", pos(t[0])))
                todo.extend(reversed(t[2]))

    def register(anchor, mark):
        if anchor in anchors:
            raise yaml.composer.ComposerError("found duplicate anchor; first occurrence", None,
                                              "second occurrence", mark)
        anchors[anchor] = _OPEN

    while True:
        ev = get()
        cls = type(ev)
        if later is not None:       # only what composing would still have found
            if cls is ScalarEvent or cls is MappingStart or cls is SequenceStart:
                if ev.anchor is not None:
                    register(ev.anchor, ev.start_mark)
                    anchors[ev.anchor] = None
            elif cls is AliasEvent:
                if ev.anchor not in anchors:
                    raise yaml.composer.ComposerError(None, None, "found undefined alias",
                                                      ev.start_mark)
            elif cls is yaml.DocumentEndEvent:
                break
            continue
        try:
            if cls is ScalarEvent:
                mark = ev.start_mark
                count_node(mark)
                tag = ev.tag
                if not ev.style and (tag is None or tag == "!" or tag in _PLAIN_TAGS):
                    raw = ev.value
                    try:
                        value = cache[raw]
                    except KeyError:
                        value = resolve_plain(raw)
                else:
                    value = ev.value
                if ev.anchor is not None:
                    register(ev.anchor, mark)
                    anchors[ev.anchor] = (value, mark, 1, (mark,))
                add(value, mark, 1, (mark,), False)
            elif cls is MappingStart or cls is SequenceStart:
                mark = ev.start_mark
                count_node(mark)
                if len(stack) >= MAX_DEPTH:
                    raise _Later(InputError(f"YAML syntax: exceeded maximum nesting depth"
                                            f" ({MAX_DEPTH} levels)", pos(mark),
                                            "a netlist needs only a few levels"))
                if ev.anchor is not None:
                    register(ev.anchor, mark)
                recording = ev.anchor is not None or bool(stack and stack[-1].replay is not None)
                if cls is MappingStart:
                    obj = LMap()
                    fr = _Frame(obj, mark, ev.anchor, recording)
                    fr.kmarks, fr.vmarks = {}, {}
                else:
                    obj = LList()
                    fr = _Frame(obj, mark, ev.anchor, recording)
                    fr.imarks = []
                obj._s, obj._m = file, mark
                stack.append(fr)
            elif cls is MappingEnd or cls is SequenceEnd:
                fr = stack.pop()
                obj = fr.obj
                if cls is MappingEnd:
                    obj._k, obj._v = fr.kmarks, fr.vmarks
                else:
                    obj._i = fr.imarks
                tree = (fr.mark, fr.size, fr.replay) if fr.replay is not None else None
                if fr.anchor is not None:
                    anchors[fr.anchor] = (obj, fr.mark, fr.size, tree)
                add(obj, fr.mark, fr.size, tree, True)
            elif cls is AliasEvent:
                name = ev.anchor
                if name not in anchors:
                    raise yaml.composer.ComposerError(None, None, "found undefined alias", ev.start_mark)
                entry = anchors[name]
                if entry is _OPEN:
                    raise _Later(InputError(
                        f"YAML alias '*{name}' refers to a node that contains it (a recursive alias)",
                        pos(ev.start_mark)))
                value, mark, size, tree = entry
                replay(tree)
                collection = isinstance(value, (LMap, LList))
                add(_copy(value) if collection else value, mark, size, tree, collection)
            elif cls is yaml.DocumentEndEvent:
                break
        except _Later as exc:
            later = exc.error
    ev = get()
    if not isinstance(ev, yaml.StreamEndEvent):
        raise yaml.composer.ComposerError("expected a single document in the stream", None,
                                          "but found another document", ev.start_mark)
    if later is not None:
        raise later
    return root


def _copy(obj):
    """A copy of an anchored collection, with the same marks (as its repetition has)."""
    if type(obj) is LMap:
        out = LMap((k, _copy(v) if isinstance(v, (LMap, LList)) else v) for k, v in obj.items())
        out._s, out._m, out._k, out._v = obj._s, obj._m, obj._k, obj._v
    else:
        out = LList(_copy(v) if isinstance(v, (LMap, LList)) else v for v in obj)
        out._s, out._m, out._i = obj._s, obj._m, obj._i
    return out


# ---------------------------------------------------------------- the fast reader
#
# The subset: a block mapping at the top; block mappings and sequences below it, indented
# with spaces; values that are plain or simple quoted scalars (no escapes, on one line) or
# flow collections of them (`{type: spring, nodes: [a, b], k: 1e3}`), which may continue on
# more-indented lines; comments and blank lines. No anchors, aliases, tags, block scalars,
# multi-line plain scalars, explicit keys, directives or document markers; no tabs, CRs or
# other characters YAML handles specially.
#
# Most lines are read from their shape: the line with every character of
# `_DELETED` removed (a name or a number leaves only its surrounding spaces and
# delimiters). The shape says which pieces between delimiters are scalars; the pieces come
# from the line split at the delimiters. A shape is compiled once into a builder. Lines
# whose shape has other characters (quotes, comments, units like `µF`, ...) or that hold a
# `-`, `*` or `:` that could mean something to YAML go through `_scan`, a small parser of
# one logical line that also gives positions; it is the one that works out the positions of
# what the shape builders made, when they are asked for.

_GIVE_UP = object()


class _Unsupported(Exception):
    """Outside the fast reader's subset: the full reader decides."""


_DELETED = ("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
            "_.+/()^=<$;~-*")
_DELETE = str.maketrans("", "", _DELETED)
_SEPARATE = str.maketrans(":{}[],\x02\x03", "\x01" * 8)
_BAD_CHAR = re.compile("[^\n -~\xa0-\u2027\u202a-\ud7ff\ue000-\ufefe\uff00-\ufffd\U00010000-\U0010ffff]")
_BAD_ASCII = re.compile("[\x00-\x09\x0b-\x1f\x7f]")
# a '-' before a space, delimiter or line end; a '*' that starts a token (an alias)
_DASH_STAR = re.compile(r"[-*](?:(?<=-)(?=[ ,\]}:#\n]|\Z)|(?<=\*)(?<![^ ,\[{:\n]\*))")
_COLON = re.compile(r":(?=[^ \n])")
_MAX_KEY = 1000         # YAML's simple keys end within 1024 characters
_MAX_LINE = 100_000     # a longer line is left to the full reader

_FIRST = "[^\x00-\x20\x7f-\x9f,\\[\\]{}#:'\"\\\\?\\-&*!|>%@`]"
_SAFE = "[^\x00-\x20\x7f-\x9f,\\[\\]{}#:'\"\\\\?]"
_BSAFE = "[^\x00-\x20\x7f-\x9f#:'\"\\\\?]"
_FLOW_PLAIN = re.compile(f"(?:{_FIRST}|-(?={_SAFE})){_SAFE}*(?: +{_SAFE}+)*")
_BLOCK_PLAIN = re.compile(f"(?:{_FIRST}|-(?={_SAFE})){_BSAFE}*(?: +{_BSAFE}+)*")
_QUOTED = re.compile("\"[^\"\\\\]*\"|'[^']*'")


def _fast(text: str, file: str):
    """The document, or _GIVE_UP if it is not in the subset (or not valid YAML)."""
    if "\r" in text:               # CR LF line breaks: the same lines and columns as LF ones
        text = text.replace("\r\n", "\n")
        if "\r" in text:
            return _GIVE_UP
    if text.isascii():
        if _BAD_ASCII.search(text):
            return _GIVE_UP
    elif _BAD_CHAR.search(text):
        return _GIVE_UP
    try:
        return _Reader(text, file).read()
    except _Unsupported:
        return _GIVE_UP


def _line_starts(text: str) -> array:
    """Offset of each line's first character, and len(text) + 1 after the last line."""
    from itertools import accumulate

    return array("q", accumulate(map((1).__add__, map(len, text.split("\n"))), initial=0))


class _Reader:
    """The fast reader of one document.

    Lines are read in order, keeping a stack of the open block collections. A line whose
    shape has a builder and that holds a key of the innermost open block mapping joins the
    current *run*; the run is built when anything else comes (or at the end): its lines are
    grouped by shape, each group's pieces are cut into columns (one `split` for the whole
    group), checked and resolved a column at a time, and the values made with one call per
    line; then the run's keys go into the mapping in line order."""

    def __init__(self, text: str, file: str):
        self.src = _Source(file, text, _line_starts(text))
        self.text = text
        self.R = _Scalars()
        self.R[""] = _ABSENT        # an optional last item of a sequence that is not there
        self.memo: dict = {}        # (op, column) -> whether its scalars are mostly distinct

    def flagged_lines(self) -> set:
        """Lines with a character that the shapes cannot vouch for."""
        text, starts = self.text, self.src.starts
        hits = []
        if "-" in text or "*" in text:
            hits += [m.start() for m in _DASH_STAR.finditer(text)]
        hits += [m.start() for m in _COLON.finditer(text)]
        return {bisect_right(starts, h) - 1 for h in hits}

    # -- the main loop

    def read(self):
        src, R = self.src, self.R
        self.flagged = flagged = self.flagged_lines()
        # ': ' and ', ' as one delimiter each, so that most pieces need no stripping
        t = self.text.replace(": ", "\x02").replace(", ", "\x03")
        shapes = t.translate(_DELETE).split("\n")
        self.pieces = pieces = t.translate(_SEPARATE).split("\n")
        del t
        ops = _OPS
        resolve = _resolve_plain
        self.count = 0
        self.stack = []          # open block collections: [indent, obj, -, is_seq, indentless]
        self.pending = None      # (map, key, line) of a key whose value is on the next lines
        self.root = None
        self.run_map = None      # the mapping the current run goes into
        self.run = {}            # op -> lines of the run
        run = self.run
        top_ind = -1             # indentation of the mapping that key lines may join a run of
        hot: dict = {}           # indentation -> the shapes whose lines join a run there
        skip = 0
        for i, shape in enumerate(shapes):
            if i < skip:
                continue
            op = ops.get(shape)
            if op is None:
                op = ops[shape] = _compile(shape)
            if type(op) is tuple:
                ind = op[0]
                if ind == top_ind and op[2] == 2 and op[8]:     # lines of the run
                    shapes_here = hot.get(ind)
                    if shapes_here is None:
                        shapes_here = hot[ind] = set()
                    shapes_here.add(shape)
                    skip = self.extend_run(shapes, i, shapes_here)
                    continue
                p = pieces[i]
                if i not in flagged and len(p) <= _MAX_KEY and p.startswith(op[1]) \
                        and p[ind] != " ":
                    if run:
                        self.flush()
                    vkind, build, nodes = op[2], op[3], op[4]
                    p = p.split("\x01")
                    key = p[0].strip(" ")
                    if not key:
                        raise _Unsupported
                    key = resolve(key)
                    value = _NOTHING
                    if vkind == 2:
                        value = build(p, R, src, i)
                    elif vkind == 1:
                        v = p[1].strip(" ")
                        if v:
                            value = R[v]
                            self.count += 1
                    if value is not _BAD:
                        self.count += nodes
                        self.place_key(ind, key, value, i)
                        top_ind = self.hot()
                        continue
            elif op is _BLANK and not pieces[i].strip(" "):
                continue
            if run:
                self.flush()
            line = _scan(src, i)
            self.place_line(line)
            top_ind = self.hot()
            skip = line.last + 1
        if run:
            self.flush()
        if self.count > MAX_NODES:
            raise _Unsupported
        self.finish()
        if self.root is None:
            raise _Unsupported
        return self.root

    def extend_run(self, shapes: list, i: int, hot: set) -> int:
        """Add line i and the lines after it whose shapes are in `hot` to the run, a few
        thousand lines at a time; the first line after them."""
        from itertools import compress, takewhile

        run, ops = self.run, _OPS
        while True:
            seg = list(takewhile(hot.__contains__, shapes[i:i + _CHUNK]))
            j = i + len(seg)
            kinds = set(seg)
            for shape in kinds:
                group = run.get(ops[shape])
                if group is None:
                    group = run[ops[shape]] = []
                if len(kinds) == 1:
                    group.extend(range(i, j))
                else:
                    group.extend(compress(range(i, j), map(shape.__eq__, seg)))
            if len(seg) < _CHUNK:
                return j
            i = j

    def flush(self):
        """Build the current run and put its keys into its mapping, in line order."""
        run = self.run
        m = self.run_map
        built = [(idx, *self.build_group(op, idx)) for op, idx in run.items()]
        run.clear()
        if len(built) == 1 and not built[0][3]:
            lines, keys, values, _ = built[0]
        else:
            first = min(b[0][0] for b in built)
            span = max(b[0][-1] for b in built) - first + 1
            keys, values = [_NOTHING] * span, [None] * span
            for idx, ks, vs, bad in built:
                for r in bad:               # lines that only looked the part: read properly
                    line = _scan(self.src, idx[r])
                    if line.last != line.line or line.kind != _KEY_LINE or line.value is None \
                            or line.ind != self.stack[-1][0]:
                        raise _Unsupported
                    ks[r] = self.R[line.key[2]]
                    vs[r], nodes = self.build(line.value)
                    self.count += nodes + 1
                for i, k, v in zip(idx, ks, vs):
                    keys[i - first] = k
                    values[i - first] = v
            lines = [first + j for j, k in enumerate(keys) if k is not _NOTHING]
            if len(lines) != span:
                values = [v for k, v in zip(keys, values) if k is not _NOTHING]
                keys = [k for k in keys if k is not _NOTHING]
        before = len(m)
        m.update(zip(keys, values))
        if len(m) != before + len(keys):    # a repeated key
            raise _Unsupported
        m._k.lines.extend(lines)

    def build_group(self, op, idx):
        """Keys and values of the lines `idx`, all of shape `op`, as a run of the innermost
        block mapping; and the rows that do not fit (to be read by `_scan`). Done a few
        thousand lines at a time (the columns stay in the CPU's caches)."""
        if len(idx) > _CHUNK:
            keys, values, bad = [], [], []
            for c in range(0, len(idx), _CHUNK):
                k, v, b = self.build_group(op, idx[c:c + _CHUNK])
                keys += k
                values += v
                bad += [c + r for r in b]
            return keys, values, bad
        ind, pre, vkind, build, nodes, npieces, t_cols, e_cols, key_plain, make = op
        from operator import methodcaller

        rows = itemgetter(*idx)(self.pieces) if len(idx) > 1 else (self.pieces[idx[0]],)
        n = len(idx)
        bad = set()
        if not self.flagged.isdisjoint(idx):
            bad.update(r for r, i in enumerate(idx) if i in self.flagged)
        if max(map(len, rows)) > _MAX_KEY:
            bad.update(r for r, x in enumerate(rows) if len(x) > _MAX_KEY)
        flat = "\x01".join(rows).split("\x01")
        if len(flat) != n * npieces:
            raise _Unsupported
        for j, expect in e_cols:
            col = flat[j::npieces]
            if col.count(expect) != n:
                bad.update(r for r, x in enumerate(col) if x != expect)
        cols = []
        R = self.R
        for j, strip, required in t_cols:
            col = flat[j::npieces]
            if strip:
                col = list(map(str.strip, col))
            if required and not all(col):
                bad.update(r for r, x in enumerate(col) if not x)
            cols.append(_resolve_column(col, R, self.memo, (op, j)))
        col = flat[0::npieces]
        if not all(map(methodcaller("startswith", pre), col)):
            raise _Unsupported              # not the indentation it seemed: not this mapping's
        col = list(map(itemgetter(slice(ind, None)), col))
        if not all(col):
            raise _Unsupported
        keys = _resolve_column(col, R, self.memo, (op, 0))
        codes = idx
        src = self.src
        try:
            if not bad:
                values = list(map(make, zip(*cols), codes, _repeat(src)))
            else:
                values = [None if r in bad else make(row, code, src)
                          for r, (row, code) in enumerate(zip(zip(*cols), codes))]
        except _Duplicate:
            values = []
            for r, (row, code) in enumerate(zip(zip(*cols), idx)):
                try:
                    values.append(None if r in bad else make(row, code, src))
                except _Duplicate:
                    bad.add(r)
                    values.append(None)
        self.count += n * nodes
        return keys, values, sorted(bad)

    # -- block structure

    def hot(self) -> int:
        """The indentation of the innermost open block mapping, whose key lines may join a
        run (-1: none, while a key waits for its value or a sequence is open)."""
        st = self.stack
        if st and not st[-1][3] and self.pending is None:
            self.run_map = st[-1][1]
            return st[-1][0]
        return -1

    def close_to(self, ind: int):
        st = self.stack
        while st and ind < st[-1][0]:
            st.pop()

    def settle_pending(self, ind: int, seq: bool):
        """The line at `ind` follows a key with nothing after its ':'."""
        pm, pk, pi = self.pending
        self.pending = None
        st = self.stack
        parent_ind = st[-1][0]
        if ind > parent_ind:
            nested = True
        elif seq and ind == parent_ind:     # a sequence may sit at its key's indentation
            nested = True
        else:
            nested = False
        if not nested:
            pm[pk] = None
            return None
        if len(st) >= _FAST_DEPTH:
            raise _Unsupported              # deep block nesting: the full reader decides
        if seq:
            obj = LList()
            obj._s, obj._i = self.src, []
            st.append([ind, obj, None, True, ind == parent_ind])
        else:
            obj = LMap()
            obj._s = self.src
            obj._k, obj._v = _Block(self.src, ind), None
            st.append([ind, obj, None, False, False])
        pm[pk] = obj
        self.count += 1
        return obj

    def place_key(self, ind: int, key, value, i: int):
        st = self.stack
        if self.root is None:
            if ind != 0 or self.pending is not None:
                raise _Unsupported
            root = self.root = LMap()
            root._s, root._m = self.src, _Mark(i, 0)
            root._k, root._v = _Block(self.src, 0), None
            st.append([0, root, None, False, False])
            self.count += 1
        elif self.pending is not None:
            new = self.settle_pending(ind, False)
            if new is not None:
                new._m = _Mark(i, ind)
        self.close_to(ind)
        if st and st[-1][3] and st[-1][4] and st[-1][0] == ind:
            st.pop()                        # a key ends a sequence at its key's indentation
        if not st or st[-1][0] != ind or st[-1][3]:
            raise _Unsupported
        m = st[-1][1]
        if key in m:
            raise _Unsupported
        if value is _NOTHING:
            m[key] = None
            self.pending = (m, key, i)
        else:
            m[key] = value
        m._k.lines.append(i)

    def place_item(self, ind: int, value, mark, i: int):
        st = self.stack
        if self.root is None:
            raise _Unsupported
        if self.pending is not None:
            new = self.settle_pending(ind, True)
            if new is not None:
                new._m = _Mark(i, ind)
        self.close_to(ind)
        if not st or st[-1][0] != ind or not st[-1][3]:
            raise _Unsupported
        lst = st[-1][1]
        lst.append(None if value is _NOTHING else value)
        lst._i.append(mark)

    def place_line(self, line):
        """Place a line read by `_scan`."""
        if line.kind == _BLANK_LINE:
            return
        value, nodes = (_NOTHING, 0) if line.value is None else self.build(line.value)
        self.count += nodes
        if line.kind == _KEY_LINE:
            self.count += 1
            key = self.R[line.key[2]]
            self.place_key(line.ind, key, value, line.line)
        else:
            self.place_item(line.ind, value, line.value_mark, line.line)

    def build(self, tree):
        """A value from a `_scan` tree, with its positions; and its number of nodes."""
        kind, mark, body = tree
        if kind == "s":
            return self.R[body], 1
        src = self.src
        if kind == "m":
            obj = LMap()
            obj._s, obj._m, obj._k, obj._v = src, mark, {}, {}
            nodes = 1
            for kt, vt in body:
                key = self.R[kt[2]]
                if key in obj:
                    raise _Unsupported
                value, n = self.build(vt)
                obj[key] = value
                obj._k[key] = kt[1]
                obj._v[key] = vt[1]
                nodes += n + 1
            return obj, nodes
        obj = LList()
        obj._s, obj._m, obj._i = src, mark, []
        nodes = 1
        for vt in body:
            value, n = self.build(vt)
            obj.append(value)
            obj._i.append(vt[1])
            nodes += n
        return obj, nodes

    def finish(self):
        if self.pending is not None:
            pm, pk, _ = self.pending
            pm[pk] = None
            self.pending = None


_CHUNK = 2048
_WORD_SET = frozenset(w for w in _WORDS if w)   # null, true, false and their spellings


def _resolve_column(col: list, R: _Scalars, memo: dict, key) -> list:
    """The values of a column of scalar texts, through the document's scalars (so that
    equal texts share one object). A column of many different texts (node names) looks up
    only what could be other than a name -- what starts like a number, null, true, false:
    the rest are their own value. `memo[key]` remembers which kind the column was."""
    if len(col) > 64:
        many = memo.get(key)
        if many is None:
            many = memo[key] = 4 * len(set(col)) > len(col)
        if many:
            from itertools import compress

            special = set(compress(col, map(_NUMBER_START.__contains__, map(_first, col))))
            special.update(_WORD_SET.intersection(col))
            for text in special:
                R[text]
            return list(map(R.get, col, col))
    return list(map(R.__getitem__, col))


_first = itemgetter(slice(0, 1))           # a text's first character, or ''




_NOTHING = object()       # a key with nothing after its ':' (yet)
_BAD = object()           # a shape builder's pieces did not fit: read the line with _scan
_ABSENT = object()        # no last item in a sequence whose shape allows one
_BLANK = "blank"          # op: a shape of spaces (a blank line, or a lone scalar)
_GENERIC = "generic"      # op: read the line with _scan
_OPS: dict = {}           # shape -> op, shared by every document


# ---------------------------------------------------------------- shapes

def _compile(shape: str):
    """The op of a line shape: `_BLANK`, `_GENERIC`, or for `KEY:`, `KEY: SCALAR` and
    `KEY: FLOW-COLLECTION` lines a tuple (indent, its spaces, value kind 0/1/2, line
    builder, nodes, then for the column builder: pieces per line, scalar columns
    (piece, strip?, required?), columns that must be spaces (piece, expected), key plain?,
    value maker)."""
    if not shape.strip(" "):
        return _BLANK
    if len(_OPS) > 10_000:
        _OPS.clear()
    if len(shape) > _MAX_KEY:
        return _GENERIC
    body = shape.lstrip(" ")
    ind = len(shape) - len(body)
    if ind == 0 or body[0] not in ":\x02":  # top-level lines (`---`, `...`) and keys with spaces
        return _GENERIC
    # the shape's gaps (between delimiters) and delimiters; ': ' is '\x02', ', ' is '\x03'
    gaps, delims = [""], []
    for ch in shape[ind:]:
        if ch == " ":
            gaps[-1] += " "
        elif ch in ":{}[],\x02\x03":
            delims.append("," if ch == "\x03" else ch)
            gaps.append("")
        else:
            return _GENERIC
    pre = " " * ind
    if delims[0] == ":":                    # `KEY:` and nothing more
        return (ind, pre, 0, None, 1) if len(delims) == 1 and not gaps[1] else _GENERIC
    if len(delims) == 1:                    # `KEY: SCALAR` (or `KEY: ` and nothing)
        return (ind, pre, 1, None, 1)
    if gaps[1] or delims[1] not in "{[":
        return _GENERIC
    c = _ShapeCompiler(gaps, delims)
    try:
        node, j = c.collection(1)
        if j != len(delims) - 1:
            return _GENERIC
        c.empty(j + 1)          # nothing after the collection but spaces
    except _Unsupported:
        return _GENERIC
    make = _maker(node, len(c.tokens) - 1)
    build = _line_builder(make, c.tokens, c.optional, [gaps[j] for j in c.empties], c.empties)
    t_cols = tuple((j, " " in gaps[j], n not in c.optional) for n, j in enumerate(c.tokens) if n)
    e_cols = tuple((j, gaps[j]) for j in c.empties)
    nodes = c.ncoll + len(c.tokens)         # optional items counted: never fewer
    return (ind, pre, 2, build, nodes, len(delims) + 1, t_cols, e_cols, gaps[0] == "", make)


class _ShapeCompiler:
    """Recursive descent over a shape's delimiters. Piece j (the text between delimiter j-1
    and delimiter j) is a scalar token (a non-empty name or number once its spaces are
    stripped), or must be exactly the shape's gap (spaces only), or -- before the `]` of a
    sequence, where `[a, b]` and `[a, ]` have one shape -- an item if it is not empty."""

    def __init__(self, gaps, delims):
        self.gaps, self.delims = gaps, delims
        self.tokens = [0]           # piece indices of scalars, in order (piece 0: the key)
        self.optional = []          # indices into tokens of the optional ones
        self.empties = [1]          # piece indices that must equal their gap
        self.ncoll = 0

    def empty(self, j):
        self.empties.append(j)

    def token(self, j, optional=False):
        self.tokens.append(j)
        if optional:
            self.optional.append(len(self.tokens) - 1)
        return len(self.tokens) - 1

    def collection(self, j, depth: int = 1):
        """The collection opening at delimiter j: (node, index of its closing delimiter)."""
        if depth > _FAST_DEPTH:
            raise _Unsupported
        d = self.delims
        k = self.ncoll
        self.ncoll += 1
        close = "}" if d[j] == "{" else "]"
        items = []
        j += 1                      # piece j follows the opener
        while True:
            if j >= len(d):
                raise _Unsupported
            nxt = d[j]
            if nxt == close:        # empty collection, a trailing comma, or the last item
                if close == "]":
                    items.append(("opt", self.token(j, optional=True)))
                else:
                    self.empty(j)
                return (("m" if close == "}" else "l"), k, items), j
            if close == "}":
                if nxt != "\x02":   # a key, then ': '
                    raise _Unsupported
                kt = self.token(j)
                j += 1              # the value's piece follows the ': '
            value, j = self.value(j, depth)
            items.append((kt, value) if close == "}" else value)
            if j >= len(d):
                raise _Unsupported
            if d[j] == close:
                return (("m" if close == "}" else "l"), k, items), j
            if d[j] != ",":
                raise _Unsupported
            j += 1

    def value(self, j, depth: int = 0):
        """The value whose piece is j: (node, index of the delimiter after it)."""
        d = self.delims
        if j >= len(d):
            raise _Unsupported
        if d[j] in "{[":
            self.empty(j)
            node, j = self.collection(j, depth + 1)
            j += 1
            self.empty(j)           # nothing between the collection and what follows
            return node, j
        if d[j] not in ",}]":
            raise _Unsupported
        return self.token(j), j


class _Duplicate(Exception):
    """A flow mapping of a shape builder repeats a key."""


def _getter(idx):
    """itemgetter that always gives a tuple."""
    if len(idx) > 1:
        return itemgetter(*idx)
    if len(idx) == 1:
        j = idx[0]
        return lambda seq: (seq[j],)
    return lambda seq: ()


def _maker(node, nvals):
    """A function (scalars of a line, its line, source) -> its value. The scalars are
    the resolved tokens in order (the key left out, `nvals` of them); an optional last item
    of a sequence is _ABSENT when it is not there."""

    def split_last(items):
        if items and isinstance(items[-1], tuple) and items[-1][0] == "opt":
            return items[:-1], items[-1][1] - 1
        return items, None

    def flat_list(nd):
        return not isinstance(nd, int) and nd[0] == "l" and all(
            isinstance(v, int) or v[0] == "opt" for v in nd[2])

    def compile_node(nd):
        if isinstance(nd, int):
            return nd - 1
        kind, k, items = nd
        if kind == "m":
            n = len(items)
            nested = [v for _, v in items if not isinstance(v, int)]
            keys = _getter([kt - 1 for kt, _ in items])
            if not nested:
                values = _getter([v - 1 for _, v in items])

                def make(row, code, src):
                    m = LMap(zip(keys(row), values(row)))
                    if len(m) != n:
                        raise _Duplicate
                    m._s = src
                    m._m = code
                    m._k = k
                    return m
                return make
            if len(nested) == 1 and flat_list(nested[0]) and n == 3:
                # an element: three entries, one a list of scalars (its nodes): unrolled
                _, kk, litems = nested[0]
                litems, last = split_last(litems)
                lget = _getter([j - 1 for j in litems])
                (k0, v0), (k1, v1), (k2, v2) = [(kt - 1, v - 1 if isinstance(v, int) else nvals)
                                                for kt, v in items]

                def make(row, code, src):
                    lst = LList(lget(row))
                    if last is not None and row[last] is not _ABSENT:
                        lst.append(row[last])
                    lst._s = src
                    lst._m = code
                    lst._i = kk
                    ext = row + (lst,)
                    m = LMap()
                    m[ext[k0]] = ext[v0]
                    m[ext[k1]] = ext[v1]
                    m[ext[k2]] = ext[v2]
                    if len(m) != 3:
                        raise _Duplicate
                    m._s = src
                    m._m = code
                    m._k = k
                    return m
                return make
            if len(nested) == 1 and flat_list(nested[0]):
                # scalars and one list of them, in one call
                _, kk, litems = nested[0]
                litems, last = split_last(litems)
                lget = _getter([j - 1 for j in litems])
                values = _getter([v - 1 if isinstance(v, int) else nvals for _, v in items])

                def make(row, code, src):
                    lst = LList(lget(row))
                    if last is not None and row[last] is not _ABSENT:
                        lst.append(row[last])
                    lst._s = src
                    lst._m = code
                    lst._i = kk
                    ext = row + (lst,)
                    m = LMap(zip(keys(ext), values(ext)))
                    if len(m) != n:
                        raise _Duplicate
                    m._s = src
                    m._m = code
                    m._k = k
                    return m
                return make
            pairs = tuple((kt - 1, compile_node(v)) for kt, v in items)

            def make(row, code, src):
                m = LMap()
                for ki, vi in pairs:
                    m[row[ki]] = row[vi] if type(vi) is int else vi(row, code, src)
                if len(m) != n:
                    raise _Duplicate
                m._s = src
                m._m = code
                m._k = k
                return m
            return make
        items, last = split_last(items)
        elems = tuple(compile_node(v) for v in items)
        if all(isinstance(v, int) for v in elems):
            getter = _getter(elems)

            def make(row, code, src):
                lst = LList(getter(row))
                if last is not None and row[last] is not _ABSENT:
                    lst.append(row[last])
                lst._s = src
                lst._m = code
                lst._i = k
                return lst
        else:
            def make(row, code, src):
                lst = LList([row[v] if type(v) is int else v(row, code, src) for v in elems])
                if last is not None and row[last] is not _ABSENT:
                    lst.append(row[last])
                lst._s = src
                lst._m = code
                lst._i = k
                return lst
        return make

    return compile_node(node)


def _line_builder(make, tokens, optional, gaps, empties):
    """A function (pieces, scalars, source, line) -> the value of one line, or _BAD if
    its pieces do not fit the shape (a scalar where only spaces may be, or a missing one)."""
    t_get = _getter(tokens[1:])
    required = _getter([j - 1 for j in range(1, len(tokens)) if j not in optional])
    e_get = _getter(empties)
    expected = tuple(gaps)
    strip = str.strip

    def build(p, R, src, code):
        if e_get(p) != expected:
            return _BAD
        st = tuple(map(strip, t_get(p)))
        if not all(required(st)):
            return _BAD
        try:
            return make(tuple(map(R.__getitem__, st)), code, src)
        except _Duplicate:
            return _BAD
    return build


# ---------------------------------------------------------------- one logical line

_BLANK_LINE, _KEY_LINE, _DASH_LINE = 0, 1, 2


class _Line:
    """One logical line read by `_scan`: a blank or comment line, `KEY: [VALUE]` or
    `- [VALUE]`, the value possibly a flow collection continued on the next lines.
    Trees: ("s", mark, raw text), ("m", mark, [(key tree, value tree)]), ("l", mark, [trees])."""

    __slots__ = ("kind", "ind", "line", "last", "key", "colon", "value")

    def __init__(self, kind, ind, line):
        self.kind, self.ind, self.line, self.last = kind, ind, line, line
        self.key = self.colon = self.value = None

    @property
    def value_mark(self):
        if self.value is not None:
            return self.value[1]
        if self.kind == _KEY_LINE:          # an empty value sits just after the ':'
            return _Mark(self.line, self.colon + 1)
        return _Mark(self.line, self.ind + 1)   # ... or just after the '-'

    def collections(self) -> list:
        """The flow collections of the value, in the order their openers appear."""
        out, todo = [], [self.value] if self.value is not None else []
        while todo:
            t = todo.pop()
            if t[0] == "s":
                continue
            out.append(t)
            kids = [x for kv in t[2] for x in kv] if t[0] == "m" else t[2]
            todo.extend(reversed(kids))
        return out


def _scan(src: _Source, i: int) -> _Line:
    """Read the logical line that starts at line `i`; _Unsupported outside the subset."""
    return _Scanner(src, i).line()


class _Scanner:
    def __init__(self, src: _Source, i: int):
        self.src, self.li = src, i
        self.s = src.line(i)
        self.c = 0
        if len(self.s) > _MAX_LINE:
            raise _Unsupported

    def line(self) -> _Line:
        s = self.s
        body = s.lstrip(" ")
        ind = len(s) - len(body)
        if not body or body[0] == "#":
            return _Line(_BLANK_LINE, ind, self.li)
        if ind == 0 and (s.startswith("---") or s.startswith("...")):
            raise _Unsupported
        self.ind = ind
        self.c = ind
        if body[0] == "-" and (len(body) == 1 or body[1] == " "):
            out = _Line(_DASH_LINE, ind, self.li)
            self.c = ind + 1
        else:
            out = _Line(_KEY_LINE, ind, self.li)
            out.key = self.scalar(flow=True, key=True)
            self.spaces()
            if self.peek() != ":":
                raise _Unsupported
            out.colon = self.c
            self.c += 1
            if self.peek() not in ("", " "):
                raise _Unsupported
        skipped = self.spaces()
        ch = self.peek()
        if ch == "" or (ch == "#" and skipped):
            return out
        if ch in "{[":
            out.value = self.collection()
        else:
            out.value = self.scalar(flow=False)
        skipped = self.spaces()
        ch = self.peek()
        if not (ch == "" or (ch == "#" and skipped)):
            raise _Unsupported
        out.last = self.li
        return out

    # -- characters

    def peek(self) -> str:
        return self.s[self.c:self.c + 1]

    def spaces(self) -> int:
        s, c = self.s, self.c
        while c < len(s) and s[c] == " ":
            c += 1
        n, self.c = c - self.c, c
        return n

    def gap(self):
        """Spaces, comments and line breaks inside a flow collection."""
        while True:
            skipped = self.spaces()
            ch = self.peek()
            if ch == "#" and (skipped or self.c == 0):
                ch = ""
            if ch != "":
                return
            while True:                      # the collection goes on on the next line
                self.li += 1
                if self.li >= self.src.nlines:
                    raise _Unsupported
                self.s = self.src.line(self.li)
                if len(self.s) > _MAX_LINE:
                    raise _Unsupported
                body = self.s.lstrip(" ")
                self.c = len(self.s) - len(body)
                if body and body[0] != "#":
                    break
            if self.c <= self.ind:
                raise _Unsupported

    def mark(self) -> _Mark:
        return _Mark(self.li, self.c)

    # -- nodes

    def scalar(self, flow: bool, key: bool = False):
        mark, s, c = self.mark(), self.s, self.c
        if s[c:c + 1] in ("'", '"'):
            m = _QUOTED.match(s, c)
        else:
            m = (_FLOW_PLAIN if flow else _BLOCK_PLAIN).match(s, c)
        if m is None:
            raise _Unsupported
        raw = m.group()
        if key and len(raw) > _MAX_KEY:
            raise _Unsupported
        self.c = m.end()
        return ("s", mark, raw)

    def collection(self, depth: int = 1):
        if depth > _FAST_DEPTH:
            raise _Unsupported
        mark = self.mark()
        opener = self.peek()
        close = "}" if opener == "{" else "]"
        self.c += 1
        items = []
        while True:
            self.gap()
            ch = self.peek()
            if ch == close:
                self.c += 1
                return ("m" if close == "}" else "l", mark, items)
            if close == "}":
                if ch in "{[,]}":
                    raise _Unsupported
                k = self.scalar(flow=True, key=True)
                self.spaces()
                if self.s[self.c:self.c + 2] != ": ":
                    raise _Unsupported
                self.c += 1
                self.gap()
                v = self.value(depth)
                items.append((k, v))
            else:
                v = self.value(depth)
                items.append(v)
            if v[0] == "s":                  # a scalar ends on its own line
                self.spaces()
                if self.peek() in ("", "#"):
                    raise _Unsupported
            else:
                self.gap()
            ch = self.peek()
            if ch == close:
                self.c += 1
                return ("m" if close == "}" else "l", mark, items)
            if ch != ",":
                raise _Unsupported
            self.c += 1

    def value(self, depth: int = 0):
        ch = self.peek()
        if ch in ("{", "["):
            return self.collection(depth + 1)
        if ch in (",", "]", "}", ":", "#", ""):
            raise _Unsupported
        return self.scalar(flow=True)
