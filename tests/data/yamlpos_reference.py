"""Reference copy (netsim/yamlpos.py before the streaming and fast readers), for differential tests.

YAML reading that keeps the source position of every node.

PyYAML's composer gives nodes with marks; we turn them into plain dicts and lists
(`LMap`, `LList`) that remember where each key and value came from, resolve plain
scalars by YAML 1.2 core rules (so `1e-9` is a number), reject duplicate keys (YAML's
silent overwrite would lose an element) and refuse alias bombs and oversized files.
"""
from __future__ import annotations

import os
import re
from typing import NamedTuple

import yaml

from netsim.errors import InputError, Pos

MAX_BYTES = int(os.environ.get("NETSIM_MAX_BYTES", 64 * 1024 * 1024))  # a 3e5-element netlist is ~20 MB
MAX_NODES = 20_000_000
MAX_ALIAS_NODES = 100_000  # nodes that aliases may add by repetition

_INT = re.compile(r"^[-+]?[0-9]+$")
_HEX = re.compile(r"^0x[0-9a-fA-F]+$")
_OCT = re.compile(r"^0o[0-7]+$")
_FLOAT = re.compile(r"^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$")
_INF = re.compile(r"^[-+]?\.(inf|Inf|INF)$")
_NAN = re.compile(r"^\.(nan|NaN|NAN)$")

_DEFAULT_TAGS = {yaml.ScalarNode: "tag:yaml.org,2002:str",
                 yaml.SequenceNode: "tag:yaml.org,2002:seq", yaml.MappingNode: "tag:yaml.org,2002:map"}

try:  # the C composer is several times faster on large netlists and keeps marks too
    from yaml._yaml import CParser as _Parser
except ImportError:  # pragma: no cover - PyYAML built without libyaml
    from yaml.composer import Composer
    from yaml.parser import Parser
    from yaml.reader import Reader
    from yaml.scanner import Scanner

    class _Parser(Reader, Scanner, Parser, Composer):
        def __init__(self, stream):
            Reader.__init__(self, stream)
            Scanner.__init__(self)
            Parser.__init__(self)
            Composer.__init__(self)


class _Loader(_Parser, yaml.resolver.BaseResolver):
    """Composer only; every plain scalar stays a string that resolve_plain reads as YAML 1.2."""

    def __init__(self, stream):
        _Parser.__init__(self, stream)
        yaml.resolver.BaseResolver.__init__(self)

    def resolve(self, kind, value, implicit):
        return _DEFAULT_TAGS[kind]


class LMap(dict):
    """A mapping that knows its own position and those of its keys and values.

    Positions are kept as the parser's marks and turned into `Pos` only when asked for.
    """

    file: str = "<string>"
    mark = None

    def _pos(self, mark) -> Pos:
        if mark is None:
            return self.pos
        return Pos(self.file, mark.line + 1, mark.column + 1)

    @property
    def pos(self) -> Pos:
        m = self.mark
        return Pos(self.file, m.line + 1, m.column + 1) if m is not None else Pos(self.file, 1, 1)

    @pos.setter
    def pos(self, value: Pos):
        self.file = value.file
        self.mark = _Mark(value.line - 1, value.col - 1)

    def where(self, key) -> Pos:
        """Position of the value under `key` (or of the mapping itself if absent)."""
        return self._pos(self._vmarks.get(key)) if hasattr(self, "_vmarks") else self.pos

    def where_key(self, key) -> Pos:
        """Position of `key` itself."""
        return self._pos(self._kmarks.get(key)) if hasattr(self, "_kmarks") else self.pos


class LList(list):
    """A sequence that knows its own position and those of its items."""

    file: str = "<string>"
    mark = None

    @property
    def pos(self) -> Pos:
        m = self.mark
        return Pos(self.file, m.line + 1, m.column + 1) if m is not None else Pos(self.file, 1, 1)

    @property
    def item_pos(self) -> list:
        return [self.where(i) for i in range(len(self._marks))]

    def where(self, i: int) -> Pos:
        """Position of item `i`."""
        if 0 <= i < len(self._marks):
            m = self._marks[i]
            return Pos(self.file, m.line + 1, m.column + 1)
        return self.pos


class _Mark(NamedTuple):
    line: int
    column: int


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
    if text in ("", "~", "null", "Null", "NULL"):
        return None
    if text in ("true", "True", "TRUE"):
        return True
    if text in ("false", "False", "FALSE"):
        return False
    if _INT.match(text):
        return int(text)
    if _HEX.match(text):
        return int(text, 16)
    if _OCT.match(text):
        return int(text[2:], 8)
    if _FLOAT.match(text):
        return float(text)
    if _INF.match(text):
        return float("-inf") if text.startswith("-") else float("inf")
    if _NAN.match(text):
        return float("nan")
    return text


class _Builder:
    """Turns composed nodes into LMap/LList/scalars, counting nodes to stop alias bombs."""

    def __init__(self, file: str):
        self.file = file
        self.count = 0
        self.seen: set[int] = set()
        self.sizes: dict[int, int] = {}
        self.alias_nodes = 0

    def size(self, node) -> int:
        """Number of nodes `node` expands to (memoised, so shared subtrees cost once)."""
        key = id(node)
        if key not in self.sizes:
            kids = []
            if isinstance(node, yaml.SequenceNode):
                kids = node.value
            elif isinstance(node, yaml.MappingNode):
                kids = [n for pair in node.value for n in pair]
            self.sizes[key] = 1 + sum(self.size(k) for k in kids)
        return self.sizes[key]

    def pos(self, node) -> Pos:
        return Pos(self.file, node.start_mark.line + 1, node.start_mark.column + 1)

    def build(self, node):
        self.count += 1
        if self.count > MAX_NODES:
            raise InputError(
                f"the document expands to more than {MAX_NODES} nodes", self.pos(node))
        if isinstance(node, (yaml.SequenceNode, yaml.MappingNode)):
            if id(node) in self.seen:  # an alias: refuse exponential expansion up front
                self.alias_nodes += self.size(node)
                if self.alias_nodes > MAX_ALIAS_NODES:
                    raise InputError(
                        f"YAML aliases expand to more than {MAX_ALIAS_NODES} nodes"
                        " (an alias bomb?)", self.pos(node))
            self.seen.add(id(node))
        if isinstance(node, yaml.ScalarNode):
            if not node.style and node.tag in _PLAIN_TAGS:
                return resolve_plain(node.value)
            return node.value
        if isinstance(node, yaml.SequenceNode):
            out = LList()
            out.file, out.mark = self.file, node.start_mark
            out._marks = [item.start_mark for item in node.value]   # not the nodes: let them go
            for item in node.value:
                out.append(self.build(item))
            return out
        if isinstance(node, yaml.MappingNode):
            out = LMap()
            out.file, out.mark = self.file, node.start_mark
            kmarks, vmarks = {}, {}
            out._kmarks, out._vmarks = kmarks, vmarks
            for knode, vnode in node.value:
                key = self.build(knode)
                if isinstance(key, (LMap, LList)):
                    raise InputError("a mapping key must be a plain name", self.pos(knode))
                if key in out:
                    first = out.where_key(key)
                    raise InputError(
                        f"duplicate key '{key}' (first defined at line {first.line});"
                        " YAML would silently keep only the last one",
                        self.pos(knode),
                    )
                out[key] = self.build(vnode)
                kmarks[key] = knode.start_mark
                vmarks[key] = vnode.start_mark
            return out
        raise InputError("unsupported YAML node", self.pos(node))  # pragma: no cover


_PLAIN_TAGS = frozenset((
    "tag:yaml.org,2002:str", "tag:yaml.org,2002:int", "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:bool", "tag:yaml.org,2002:null", "tag:yaml.org,2002:timestamp",
))


def load_text(text: str, file: str = "<string>"):
    """Parse YAML text into LMap/LList/scalars with positions; errors become InputError."""
    if len(text.encode("utf-8", "surrogatepass")) > MAX_BYTES:
        raise InputError(f"file is larger than {MAX_BYTES // 2**20} MiB", Pos(file, 1, 1))
    import gc

    was_enabled = gc.isenabled()
    gc.disable()   # millions of new objects, no cycles among them: collections only cost time
    try:
        return _compose_build(text, file)
    finally:
        if was_enabled:
            gc.enable()


def _compose_build(text: str, file: str):
    try:
        node = yaml.compose(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        pos = Pos(file, mark.line + 1, mark.column + 1) if mark else Pos(file, 1, 1)
        raise InputError(f"YAML syntax: {exc.problem or exc.context}", pos) from None
    except yaml.YAMLError as exc:
        raise InputError(f"YAML syntax: {exc}", Pos(file, 1, 1)) from None
    if node is None:
        raise InputError("the file is empty", Pos(file, 1, 1),
                         hint="a netlist starts with 'netsim: 1'")
    return _Builder(file).build(node)


def load_file(path: str):
    """Read and parse a YAML file; a missing or unreadable file is an InputError."""
    import os

    try:
        size = os.path.getsize(path)
        if size > MAX_BYTES:
            raise InputError(f"file is larger than {MAX_BYTES // 2**20} MiB", Pos(path, 1, 1))
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except OSError as exc:
        raise InputError(f"cannot read file: {exc.strerror}", Pos(path)) from None
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text ({exc.reason})", Pos(path, 1, 1)) from None
    return load_text(text, path)
