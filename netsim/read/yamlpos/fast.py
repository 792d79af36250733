"""The fast reader of the block-and-flow subset that netlists are written in.

It classifies each line by its *shape* (for the whole text at once with `str.translate`),
builds runs of element lines a column at a time (`runs`), reads other lines with the
scanner, and keeps no positions but each collection's line. Anything outside the subset,
and anything YAML would reject, makes it give up (`_GIVE_UP`): then the full reader decides.
"""
from __future__ import annotations

import re
from bisect import bisect_right

from .located import LList, LMap, _Block
from .runs import _NOTHING, _Runs
from .scalars import _resolve_plain, _Scalars
from .scanner import _BLANK_LINE, _KEY_LINE, _scan
from .shapes import _ABSENT, _BAD, _BLANK, _OPS, _compile
from .source import _FAST_DEPTH, _MAX_KEY, MAX_NODES, _Mark, _Source, _Unsupported, _line_starts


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


_DELETED = ("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"
            "_.+/()^=<$;~-*")
_DELETE = str.maketrans("", "", _DELETED)
_SEPARATE = str.maketrans(":{}[],\x02\x03", "\x01" * 8)
_BAD_CHAR = re.compile("[^\n -~\xa0-\u2027\u202a-\ud7ff\ue000-\ufefe\uff00-\ufffd\U00010000-\U0010ffff]")
_BAD_ASCII = re.compile("[\x00-\x09\x0b-\x1f\x7f]")
# a '-' before a space, delimiter or line end; a '*' that starts a token (an alias)
_DASH_STAR = re.compile(r"[-*](?:(?<=-)(?=[ ,\]}:#\n]|\Z)|(?<=\*)(?<![^ ,\[{:\n]\*))")
_COLON = re.compile(r":(?=[^ \n])")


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


class _Reader(_Runs):
    """The fast reader of one document.

    Lines are read in order, keeping a stack of the open block collections. A line whose
    shape has a builder and that holds a key of the innermost open block mapping joins the
    current *run*; the run is built when anything else comes (or at the end): its lines are
    grouped by shape, each group's pieces are cut into columns (one `split` for the whole
    group), checked and resolved a column at a time, and the values made with one call per
    line; then the run's keys go into the mapping in line order (`runs._Runs`)."""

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
        """The document: every line placed, the runs built; _Unsupported outside the subset."""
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
        """Close the open block collections indented deeper than `ind`."""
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
        """Put `key: value` of line i, indented `ind`, into its block mapping (the root one
        at the first key); a value still to come (`_NOTHING`) becomes the pending key."""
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
        """Append the `- value` of line i, indented `ind`, to its block sequence."""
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
        """A key left waiting for its value at the end has none (null)."""
        if self.pending is not None:
            pm, pk, _ = self.pending
            pm[pk] = None
            self.pending = None
