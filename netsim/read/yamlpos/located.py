"""LMap and LList: the readers' mappings and sequences, which know where each part came from.

A collection from the full reader holds the parser's marks; one from the fast reader holds
only its line (and, for a block mapping, its keys' lines, `_Block`), and works out the
marks on first use by re-reading that line with the scanner.
"""
from __future__ import annotations

from array import array

from ...errors import Pos
from .scanner import _scan
from .source import _Mark, _Source


def _file_of(s) -> str:
    """The file name of a collection's `_s`: the name itself, or the fast reader's `_Source`."""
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
        """The position of every item, in order."""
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
        """The mark of `key` itself: its line, at the mapping's indentation."""
        i = self.line_of(owner, key)
        return None if i is None else _Mark(i, self.col)

    def value_mark(self, owner: LMap, key):
        """The mark of the value under `key`: a collection's own, else worked out from the
        key's line."""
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
    """Give `obj` the marks of its `_scan` tree (and drop the line it kept instead)."""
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
