"""One document's text as lines, and marks into it: what the fast reader's parts share.

The fast reader keeps only line numbers; `_Source` lets a collection re-read its own line
when its positions are asked for. `line_col` counts lines and columns as the YAML parser
does, for errors found outside it (a byte that is not UTF-8, a lone surrogate).
"""
from __future__ import annotations

import re
from array import array
from typing import NamedTuple


MAX_NODES = 20_000_000
MAX_ALIAS_NODES = 100_000  # nodes that aliases may add by repetition
MAX_DEPTH = 100            # collections nested deeper are refused (a netlist needs ~6 levels)
_FAST_DEPTH = 20           # block or flow nesting beyond this: the full reader decides


_MAX_KEY = 1000         # YAML's simple keys end within 1024 characters
_MAX_LINE = 100_000     # a longer line is left to the full reader


class _Unsupported(Exception):
    """Outside the fast reader's subset: the full reader decides."""


class _Mark(NamedTuple):
    """A place in the text, as the parser's marks give it."""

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
        """The text of line i (0-based), without its line break."""
        return self.text[self.starts[i]:self.starts[i + 1] - 1]

    @property
    def nlines(self) -> int:
        """The number of lines."""
        return len(self.starts) - 1


def _line_starts(text: str) -> array:
    """Offset of each line's first character, and len(text) + 1 after the last line."""
    from itertools import accumulate

    return array("q", accumulate(map((1).__add__, map(len, text.split("\n"))), initial=0))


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
