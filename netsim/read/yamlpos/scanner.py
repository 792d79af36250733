"""A small parser of one logical line of the fast reader's subset, with positions.

It reads the lines whose shape the shape builders cannot vouch for, and re-reads a line
when the positions of what was built from it are asked for. Anything outside the subset
raises `_Unsupported`.
"""
from __future__ import annotations

import re

from .source import _FAST_DEPTH, _MAX_KEY, _MAX_LINE, _Mark, _Source, _Unsupported


_FIRST = "[^\x00-\x20\x7f-\x9f,\\[\\]{}#:'\"\\\\?\\-&*!|>%@`]"
_SAFE = "[^\x00-\x20\x7f-\x9f,\\[\\]{}#:'\"\\\\?]"
_BSAFE = "[^\x00-\x20\x7f-\x9f#:'\"\\\\?]"
_FLOW_PLAIN = re.compile(f"(?:{_FIRST}|-(?={_SAFE})){_SAFE}*(?: +{_SAFE}+)*")
_BLOCK_PLAIN = re.compile(f"(?:{_FIRST}|-(?={_SAFE})){_BSAFE}*(?: +{_BSAFE}+)*")
_QUOTED = re.compile("\"[^\"\\\\]*\"|'[^']*'")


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
    """The cursor of `_scan`: the current line `s`, its number `li` and the column `c`."""

    def __init__(self, src: _Source, i: int):
        self.src, self.li = src, i
        self.s = src.line(i)
        self.c = 0
        if len(self.s) > _MAX_LINE:
            raise _Unsupported

    def line(self) -> _Line:
        """The logical line: a blank or comment line, `KEY: [VALUE]` or `- [VALUE]`."""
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
        """The character at the cursor, or '' at the end of the line."""
        return self.s[self.c:self.c + 1]

    def spaces(self) -> int:
        """Skip spaces; how many there were."""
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
        """The mark of the cursor."""
        return _Mark(self.li, self.c)

    # -- nodes

    def scalar(self, flow: bool, key: bool = False):
        """A plain or simply quoted scalar at the cursor, as ("s", mark, raw text)."""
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
        """The flow mapping or sequence opening at the cursor, as a tree."""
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
        """A value inside a flow collection: a nested collection or a scalar."""
        ch = self.peek()
        if ch in ("{", "["):
            return self.collection(depth + 1)
        if ch in (",", "]", "}", ":", "#", ""):
            raise _Unsupported
        return self.scalar(flow=True)
