"""The full reader: PyYAML's event stream straight into LMap/LList, with the parser's marks.

No node tree is composed. Every YAML error, duplicate key, recursive alias, alias bomb,
over-deep nesting and oversized document is an InputError at its position; mistakes found
while building are reported after the parser has read the whole document, since a YAML
error anywhere in it comes first.
"""
from __future__ import annotations

import yaml

from ...errors import InputError, Pos
from .located import LList, LMap
from .scalars import _PLAIN_CACHE, resolve_plain
from .source import MAX_ALIAS_NODES, MAX_DEPTH, MAX_NODES, line_col  # noqa: F401  (theirs)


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


class _Later(Exception):
    """A mistake found while building; reported once the parser has read the document,
    since a YAML error anywhere in it comes first (as when a whole tree was composed)."""

    def __init__(self, error: InputError):
        self.error = error


class _Frame:
    """One open collection of the event stream: the object, its mark and anchor, its
    size and replay tree (while an anchor may repeat it), and its key and item marks."""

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
    """The document built from the parser's events; the first mistake found while building
    (`_Later`) is raised once the parser has read the whole document."""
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
        """Count one node; more than MAX_NODES is an error."""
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
        """Note a new anchor; the same one twice is a composer error, as PyYAML reports it."""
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
