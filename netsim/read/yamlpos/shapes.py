"""The shape compiler: a line's shape (its delimiters and spaces) compiled into builders.

A shape such as `  :{\x02,\x02[,],\x02}` (the line `  R1: {type: resistor, nodes: [a, b],
R: 1k}` with names and numbers deleted) is compiled once into an op: which pieces between
delimiters are scalars, which must be spaces, and a maker that builds the line's value from
its resolved scalars. A list, such as an element's nodes, may have any number of items.
"""
from __future__ import annotations

from operator import itemgetter

from .located import LList, LMap
from .source import _FAST_DEPTH, _MAX_KEY, _Unsupported


_BAD = object()           # a shape builder's pieces did not fit: read the line with _scan
_ABSENT = object()        # no last item in a sequence whose shape allows one
_BLANK = "blank"          # op: a shape of spaces (a blank line, or a lone scalar)
_GENERIC = "generic"      # op: read the line with _scan
_OPS: dict = {}           # shape -> op, shared by every document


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
        """Piece j must be exactly the shape's gap there (spaces only)."""
        self.empties.append(j)

    def token(self, j, optional=False):
        """Piece j is a scalar (an optional one: the last item before a `]`); its index."""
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
    of a sequence is _ABSENT when it is not there.

    The makers below repeat their few lines (build the list, check the keys, tag the
    collection with `_s`, `_m`, `_k`/`_i`) on purpose: one is called per element line of a
    run, a million times for a large netlist, and a shared helper would add a call to each."""

    def split_last(items):
        if items and isinstance(items[-1], tuple) and items[-1][0] == "opt":
            return items[:-1], items[-1][1] - 1
        return items, None

    def flat_list(nd):
        return not isinstance(nd, int) and nd[0] == "l" and all(
            isinstance(v, int) or v[0] == "opt" for v in nd[2])

    def compile_node(nd):
        """The maker of node `nd` (a token index for a scalar)."""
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
