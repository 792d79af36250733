"""Plain scalars by the YAML 1.2 core schema, shared by both readers.

`1e-9` is a number, `true` a boolean, `~` a null, everything else text; a document's
scalars are resolved once per distinct text (`_Scalars`), and short names interned.
"""
from __future__ import annotations

import re
from sys import intern as _intern


_INT = re.compile(r"^[-+]?[0-9]+$")
_HEX = re.compile(r"^0x[0-9a-fA-F]+$")
_OCT = re.compile(r"^0o[0-7]+$")
_FLOAT = re.compile(r"^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$")
_INF = re.compile(r"^[-+]?\.(inf|Inf|INF)$")
_NAN = re.compile(r"^\.(nan|NaN|NAN)$")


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
    """The value of a plain scalar, uncached (`resolve_plain` remembers it)."""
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


_WORD_SET = frozenset(w for w in _WORDS if w)   # null, true, false and their spellings
