"""A SPICE deck as located logical lines of tokens, and SPICE's numbers (`netsim import`).

What SPICE itself does to a deck before reading its cards, and no more:

- the first line is the title (never a card);
- a line whose first non-blank character is `*` is a comment; `;` (and ngspice's ` $ `)
  starts a comment to the end of the line;
- a line starting with `+` continues the previous logical line;
- tokens are split at blanks, commas, parentheses and `=` (which is kept as its own token,
  as are the parentheses); `{...}` is one token (a parameter expression);
- names are case-insensitive: every token keeps its text and position, and `low` is its
  lower-case form for comparisons.

`number` reads SPICE's numbers: `1k`, `10p`, `1meg`, `2.2u`, `4.7µ`, `10mil`, with trailing
letters after the scale suffix ignored as SPICE ignores them (`10uF` is 1e-5, `1kohm` 1e3;
SPICE's own trap kept exactly: `1F` is one femto, 1e-15, and `1M` one milli).
"""
from __future__ import annotations

import re
from decimal import Decimal
from typing import NamedTuple

from ..errors import InputError, Pos


class Token(NamedTuple):
    """One token of a deck: its text as written, its 1-based line and column."""

    text: str
    line: int
    col: int

    @property
    def low(self) -> str:
        """The text in lower case (SPICE ignores letter case)."""
        return self.text.lower()


class Card(NamedTuple):
    """One logical line (continuations joined): its tokens; `line` of its first token."""

    tokens: list
    line: int


_SPLIT = re.compile(r"\{[^}]*\}?|[()=]|[^\s,(){}=]+")
# suffix -> (factor, power of ten): the decimal exponent keeps `10u` exactly 1e-05
_SCALE = (("meg", 1, 6), ("mil", 254, -7), ("t", 1, 12), ("g", 1, 9), ("k", 1, 3),
          ("m", 1, -3), ("u", 1, -6), ("µ", 1, -6), ("μ", 1, -6), ("n", 1, -9),
          ("p", 1, -12), ("f", 1, -15))
_NUM = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


def _strip_comment(text: str) -> str:
    """`text` without a `;` comment or an ngspice ` $ ` comment."""
    cut = text.find(";")
    if cut >= 0:
        text = text[:cut]
    m = re.search(r"(^|\s)\$(\s|$)", text)
    return text[:m.start()] if m else text


def tokens_of(text: str, line: int, offset: int = 0) -> list:
    """The tokens of one physical line `text` (its comments removed), columns 1-based."""
    out = []
    for m in _SPLIT.finditer(_strip_comment(text)):
        out.append(Token(m.group(0), line, offset + m.start() + 1))
    return out


def cards(text: str) -> tuple:
    """(title, [Card, ...]) of deck text: comments dropped, `+` continuations joined.

    Parameters
    ----------
    text : str
        The whole deck.

    Returns
    -------
    tuple
        The title line (stripped) and the logical lines with at least one token.
    """
    lines = text.splitlines()
    title = lines[0].strip() if lines else ""
    out = []
    for k, raw in enumerate(lines[1:], start=2):
        body = raw.lstrip()
        if not body or body.startswith("*"):
            continue
        if body.startswith("+"):
            toks = tokens_of(body[1:], k, len(raw) - len(body) + 1)
            if out:
                out[-1].tokens.extend(toks)
                continue
        else:
            toks = tokens_of(raw, k)
        if toks:
            out.append(Card(toks, k))
    return title, out


def split_number(text: str):
    """(value, rest) of a SPICE number at the start of `text`, or None when it has none:
    the mantissa, then a scale suffix (case-insensitive), then ignored letters."""
    m = _NUM.match(text)
    if not m:
        return None
    mantissa, rest = Decimal(m.group(0)), text[m.end():]
    low = rest.lower()
    for suffix, factor, power in _SCALE:
        if low.startswith(suffix):
            return float((mantissa * factor).scaleb(power)), rest[len(suffix):]
    return float(mantissa), rest


def number(tok: Token, file: str, what: str = "a number") -> float:
    """The value of SPICE number token `tok` (`10uF` = 1e-5: letters after the suffix are a
    unit SPICE ignores).

    Raises
    ------
    InputError
        At the token: not a number (a name or an expression where a number belongs).
    """
    got = split_number(tok.text)
    if got is None or not re.fullmatch(r"[A-Za-zΩ]*", got[1]):
        raise InputError(f"expected {what}, got {tok.text!r}", Pos(file, tok.line, tok.col))
    return got[0]


def is_number(text: str) -> bool:
    """Whether `text` is a whole SPICE number (suffix and unit letters allowed)."""
    got = split_number(text)
    return got is not None and re.fullmatch(r"[A-Za-zΩ]*", got[1]) is not None
