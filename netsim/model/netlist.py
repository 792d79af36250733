"""Netlist text -> validated `Network`: parameters evaluated, elements typed, parts expanded.

Later stages (topology, assembly, analysis) work on the `Network` only and never look
at YAML again; every object keeps the `Pos` of the node it came from for error messages.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass, field

from ..errors import InputError, Pos
from .library import ElementType, domains, element_types, parts
from .probes import GROUND, canonical_node, is_ground
from ..read.values import Values, suggest
from ..read.yamlpos import LList, LMap, load_text, read_file

TOP_KEYS = ("netsim", "name", "title", "description", "domain", "parameters", "elements",
            "analyses", "probes", "analog_of", "map", "scale")
VERSIONS = (1,)
RESERVED = {"pi", "e", "sqrt", "exp", "log", "sin", "cos", "tan", "abs", "min", "max"}
_IDENT = re.compile(r"^[A-Za-z_][A-Za-z_0-9]*$")
_SAFE_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.+-]*$")
MAX_PART_DEPTH = 16


@dataclass(slots=True)
class Element:
    """One two-terminal element of the network, in SI, with the kind's coefficient p."""

    name: str
    etype: ElementType
    nodes: tuple            # (p, n), canonical names
    site: object            # its Pos; or the mapping that has it under its name (pos when asked)
    value: float | None = None      # the parameter as given (e.g. k in N/m)
    waveform: object = None         # sources: what drives the source, before etype.derivative
    raw: dict = field(default_factory=dict)   # the YAML entry, for writers (dual)
    env: dict = field(default_factory=dict)   # the parameters its values were evaluated in
    in_part: bool = False                     # expanded from a part (raw refers to part parameters)

    @property
    def pos(self) -> Pos:
        """Where the element is named in the netlist."""
        site = self.site
        if type(site) is not Pos:
            site = self.site = site.where_key(self.name)
        return site

    @property
    def kind(self) -> str:
        return self.etype.kind

    @property
    def domain(self) -> str:
        return self.etype.domain

    @property
    def p(self) -> float | None:
        """The kind's law coefficient: through = p·d(across)/dt (A), d(through)/dt = across/p (T), ..."""
        if self.value is None:
            return None
        return 1.0 / self.value if self.etype.reciprocal else self.value


@dataclass
class Network:
    """A validated network: what the later stages need, nothing of YAML but positions."""

    name: str
    title: str
    file: str
    elements: dict                      # name -> Element, in netlist order
    nodes: list                         # non-ground nodes in order of first appearance
    node_domain: dict                   # node -> domain name
    parameters: dict                    # name -> pint Quantity
    doc: LMap                           # the netlist document (positions, raw text for writers)
    probes: list = field(default_factory=list)    # analyses.Probe
    analyses: dict = field(default_factory=dict)  # name -> analysis object
    warnings: list = field(default_factory=list)  # errors.Note: legal, but probably not meant
    base: str | None = None             # the folder that file names in the netlist are relative to
    confine: str | None = None          # files it names must lie inside this folder (realpath)

    @property
    def base_dir(self) -> str:
        if self.base is not None:
            return self.base
        return os.path.dirname(os.path.abspath(self.file)) if not self.file.startswith("<") else os.getcwd()

    def where(self) -> Pos:
        return self.doc.pos

    def where_element(self, el, key=None) -> Pos:
        """Where a message about element `el` should point: its key, or its part instance."""
        if el.in_part:
            top = el.name.split(".", 1)[0]
            elems = self.doc.get("elements")
            spec = elems.get(top) if hasattr(elems, "get") else None
            if hasattr(spec, "where") and key in spec:
                return spec.where(key)
            return elems.where_key(top) if hasattr(elems, "where_key") else self.where()
        if key is not None and hasattr(el.raw, "where") and key in el.raw:
            return el.raw.where(key)
        return el.pos

    def file_path(self, name, pos: Pos) -> str:
        """The path of a file that the netlist names (`analog_of:`, a table's `file:`):
        relative to `base_dir`; inside the `confine` folder, when there is one, or an
        InputError at `pos`."""
        return _file_path(str(name), self.base_dir, self.confine, pos)


def load(source, overrides: dict | None = None, probes: list | None = None, *,
         base=None, confine=None) -> Network:
    """Load a netlist from a path (or from text when `source` contains a newline).

    Parameters
    ----------
    source : str or os.PathLike
        A file path, or the YAML text itself. The file must be a regular file of at most
        `netsim.read.yamlpos.MAX_BYTES` bytes (a device, pipe or directory is an input error).
    overrides : dict, optional
        Parameter overrides, ``{"b1": "45 N*s/m"}`` (the `--set` of the command line).
    probes : list of str, optional
        Probes replacing the netlist's own (the `--probe` of the command line).
    base : str or os.PathLike, optional
        The folder that file names in the netlist (a table's `file:`) are relative to;
        default: the netlist's own folder (the working directory for text).
    confine : str or os.PathLike, optional
        A folder that every file the netlist names must lie in, symbolic links followed
        (`os.path.realpath`); a file outside it is an input error at its `file:` key. For a
        server that runs netlists it did not write. Without it a netlist may read any file
        its user can. (The files of netsim's own part library are not confined.)
    """
    text = os.fspath(source) if isinstance(source, os.PathLike) else str(source)
    if "\n" in text:
        return loads(text, overrides=overrides, probes=probes, base=base, confine=confine)
    with _no_gc():
        return _build(_read(read_file(text), text), text, overrides, probes, base, confine)


def loads(text: str, file: str = "<string>", overrides=None, probes=None, *,
          base=None, confine=None) -> Network:
    """Load a netlist from YAML text (`file` names it in error messages); `base` and
    `confine` as for `load` (text with a `confine` folder and no `base` is taken to be in
    that folder)."""
    if base is None and confine is not None and file.startswith("<"):
        base = confine
    with _no_gc():
        return _build(_read(text, file), file, overrides, probes, base, confine)


def _read(text: str, file: str):
    """The YAML document; a syntax error caused by a tab says so, at the tab."""
    from ..read.yamlpos import tab_near

    try:
        return load_text(text, file)
    except InputError as exc:
        if not exc.message.startswith("YAML syntax") or exc.pos is None or not exc.pos.line:
            raise
        tab = tab_near(text, exc.pos.line, exc.pos.col)
        if tab is None:
            raise
        raise InputError("YAML syntax: a tab character; YAML indents with spaces",
                         Pos(exc.pos.file, *tab), "replace the tab by spaces") from None


class _no_gc:
    """Pause the cyclic garbage collector: a large netlist makes millions of objects and no
    cycles, and every collection would walk them all (it tripled the load time)."""

    def __enter__(self):
        import gc

        self.was = gc.isenabled()
        gc.disable()

    def __exit__(self, *exc):
        import gc

        if self.was:
            gc.enable()
        return False


def _build(doc, file, overrides, probe_override, base=None, confine=None) -> Network:
    from .analyses import parse_analyses, parse_probes

    if not isinstance(doc, LMap):
        raise InputError("a netlist is a YAML mapping starting with 'netsim: 1'", Pos(file, 1, 1))
    _check_top(doc, file)
    name = doc.get("name", os.path.splitext(os.path.basename(file))[0] if not file.startswith("<") else "netlist")
    if not isinstance(name, str) or not _SAFE_NAME.match(name):
        raise InputError(f"name '{name}' must be a plain identifier (letters, digits, _ . + -)",
                         doc.where("name"), "it names the output files, so it cannot hold a path")
    title = _text(doc.get("title") or name)
    params = _parameters(doc, overrides or {})
    vals = Values(params)
    default_domain = doc.get("domain")
    if default_domain is not None and (not isinstance(default_domain, str) or default_domain not in domains()):
        raise InputError(f"unknown domain '{default_domain}'", doc.where("domain"),
                         suggest(default_domain, domains()) or "domains: " + ", ".join(domains()))
    if "elements" not in doc:
        raise InputError("the netlist has no 'elements:'", doc.pos)
    elems = doc["elements"]
    if not isinstance(elems, LMap) or not elems:
        raise InputError("'elements' must be a mapping of element name -> element", doc.where("elements"))
    net = Network(name, title, file, {}, [], {}, params, doc, warnings=vals.warnings,
                  base=None if base is None else os.path.abspath(os.fspath(base)),
                  confine=None if confine is None else os.path.realpath(os.fspath(confine)))
    _add_elements(net, elems, vals, default_domain)
    net.probes = parse_probes(net, probe_override)
    net.analyses = parse_analyses(net)
    return net


def _text(value) -> str:
    """A YAML scalar as text (an integer too long for Python's int-to-text limit in hex)."""
    try:
        return str(value)
    except ValueError:
        return hex(value)


def _check_top(doc: LMap, file: str):
    if "netsim" not in doc:
        raise InputError("missing format version: the netlist must start with 'netsim: 1'",
                         Pos(file, 1, 1))
    if doc["netsim"] not in VERSIONS or isinstance(doc["netsim"], bool):
        shown = _text(doc["netsim"]) if not isinstance(doc["netsim"], str) else repr(doc["netsim"])
        shown = shown if len(shown) <= 40 else shown[:20] + "..."
        raise InputError(f"unknown netlist format version {shown}", doc.where("netsim"),
                         "this netsim reads version 1")
    for k, kind in (("map", "a mapping of this netlist's names to the other's"),
                    ("scale", "a mapping {across: S1, through: S2}")):
        if doc.get(k) is not None and not isinstance(doc[k], dict):
            raise InputError(f"'{k}' must be {kind}", doc.where(k))
    if doc.get("analog_of") is not None and not isinstance(doc["analog_of"], str):
        raise InputError("'analog_of' must be the path of the netlist this one is the analog of",
                         doc.where("analog_of"))
    for k in doc:
        if k not in TOP_KEYS:
            raise InputError(f"unknown top-level key '{k}'", doc.where_key(k),
                             suggest(k, TOP_KEYS) or "keys: " + ", ".join(TOP_KEYS))


def _parameters(doc: LMap, overrides: dict) -> dict:
    """Evaluate `parameters:` in order, each over the ones above it, with overrides applied."""
    raw = doc.get("parameters") or LMap()
    if not isinstance(raw, LMap):
        raise InputError("'parameters' must be a mapping of name -> value", doc.where("parameters"))
    if raw.mark is None:
        raw.pos = doc.pos
    for k in overrides:
        if k not in raw:
            raise InputError(f"--set {k}: the netlist has no parameter '{k}'", raw.pos,
                             suggest(k, raw) or "parameters: " + (", ".join(map(str, raw)) or "none"))
    env: dict = {}
    vals = Values(env)
    for k, v in raw.items():
        kp = raw.where_key(k)
        if not isinstance(k, str) or not _IDENT.match(k):
            raise InputError(f"parameter name '{k}' must be an identifier (letters, digits, _)", kp)
        if k in RESERVED:
            raise InputError(f"'{k}' is a constant or function name and cannot be a parameter", kp)
        if k in overrides:
            env[k] = _override(vals, k, overrides[k], v, raw.where(k))
        else:
            env[k] = vals.quantity(v, raw.where(k), f"parameter {k}")
    return env


def _override(vals: Values, name: str, text, written, pos):
    """The value of `--set NAME=TEXT`: a plain number (no unit, no angle) is in the SI unit of
    the parameter as the netlist writes it (`--set k=800` for `k: 0.8 kN/m` is 800 N/m, as
    `--vary k=800` is), so expressions over it keep their dimensions."""
    from ..read.units import Quantity, radian_power, si_unit

    q = vals.quantity(text, pos, f"--set {name}")
    if getattr(q, "dimensionless", True) and not radian_power(q):
        try:
            unit = si_unit(vals.quantity(written, pos, f"parameter {name}"))
        except InputError:
            unit = ""           # the netlist's own value is broken: the override stands alone
        if unit:
            q = Quantity(float(q.to("").magnitude), unit)
    return q


def _add_elements(net: Network, elems: LMap, vals: Values, default_domain):
    """Add the netlist's elements to `net`, parts expanded, in order.

    A plain element whose every entry is as expected is added directly (its position is
    only looked up for a message); anything else takes the careful path, `_element`, which
    reports the first mistake exactly where it is."""
    base_dir = net.base_dir
    fast = _fast_types(element_types(), default_domain)
    env = vals.env
    elements = net.elements
    for ename, spec in elems.items():
        if type(ename) is str and type(spec) is LMap and ename not in elements:
            tname = spec.get("type")
            info = fast.get(tname) if type(tname) is str else None
            raw = spec.get("nodes")
            if info is not None and type(raw) is LList and info[1].issuperset(spec):
                et, _, param, unit, known, grounded, domain, seen = info
                n = len(raw)
                if n == 2:
                    a, b = raw
                elif n == 1 and grounded:
                    a, b = raw[0], GROUND
                else:
                    a = b = None
                ta, tb = type(a), type(b)   # names and integers only (not 1.0, true, lists)
                if (ta is str or ta is int) and (tb is str or tb is int) and param in spec:
                    v = spec[param]
                    tv = type(v)
                    value = known.get(v) if tv is float or tv is str or tv is int else None
                    if value is None:
                        value = vals.si_known(v, unit, positive=True)
                        if value is not None and len(known) < 10_000:
                            known[v] = value
                    ca, cb = seen.get(a), seen.get(b)
                    if ca is None:
                        ca = _node(net, seen, a, domain)
                    if cb is None:
                        cb = _node(net, seen, b, domain)
                    if value is not None and ca != cb and ca is not None and cb is not None \
                            and (not grounded or cb == GROUND):
                        elements[ename] = Element(ename, et, (ca, cb), elems, value, None,
                                                  spec, env)
                        continue
        for el in _element(ename, spec, elems, vals, {}, "", default_domain, base_dir, 0,
                           net.confine):
            _add(net, el)


def _node(net: Network, seen: dict, raw, domain):
    """The canonical name of a node of a plain element of `domain`, added to the network if
    it is new, as `_add` would add it; None if it already has another domain. `seen`: the
    raw names known to be nodes of this domain (ground is of every domain)."""
    c = raw.strip() if type(raw) is str else canonical_node(raw)     # (as canonical_node)
    if is_ground(c):
        c = GROUND
    if c != GROUND:
        d = net.node_domain.get(c)
        if d is None:
            net.node_domain[c] = domain
            net.nodes.append(c)
        elif d != domain:
            return None
    seen[raw] = c
    return c


def _elements(elems: LMap, vals: Values, port_map: dict, prefix: str, default_domain,
              base_dir: str, depth: int):
    """Yield the Elements of an `elements:` mapping; parts are expanded in place."""
    for ename, spec in elems.items():
        yield from _element(ename, spec, elems, vals, port_map, prefix, default_domain,
                            base_dir, depth)


def _element(ename, spec, elems: LMap, vals: Values, port_map: dict, prefix: str,
             default_domain, base_dir: str, depth: int, confine=None):
    """Yield the Element(s) of one entry of an `elements:` mapping (a part's, expanded).
    `confine`: the folder that files named in it must lie in (None: anywhere)."""
    types = element_types()
    pos = elems.where_key(ename)
    if ename is None or isinstance(ename, (bool, float)):
        raise InputError(f"element name {ename!r} is not a name", pos,
                         "write a name such as M1 (quote it if it must read as a number)")
    full = f"{prefix}{ename}"
    if not isinstance(spec, LMap):
        raise InputError(f"element {full}: expected a mapping such as"
                         " {type: spring, nodes: [a, b], k: 400 N/m}", elems.where(ename))
    etype_name = spec.get("type")
    if etype_name is None:
        raise InputError(f"element {full}: missing 'type'", spec.pos)
    if not isinstance(etype_name, str):
        raise InputError(f"element {full}: 'type' must be a name such as spring", spec.where("type"))
    if etype_name == "part":
        yield from _part(full, spec, vals, port_map, prefix, base_dir, depth)
        return
    if etype_name not in types:
        raise InputError(f"element {full}: unknown element type '{etype_name}'", spec.where("type"),
                         suggest(etype_name, list(types) + ["part"]))
    et = types[etype_name]
    dom = spec.get("domain", default_domain)
    if dom is not None and dom != et.domain:
        if not isinstance(dom, str) or dom not in domains():
            raise InputError(f"element {full}: unknown domain '{dom}'", spec.where("domain"),
                             suggest(dom, domains()))
        where = spec.where("domain") if "domain" in spec else spec.where("type")
        raise InputError(f"element {full}: '{etype_name}' is a {et.domain} element, not {dom}",
                         where, f"add 'domain: {et.domain}' to the element" if "domain" not in spec else None)
    allowed = {"type", "nodes", "domain"} | ({et.param} if et.param else {"waveform"})
    for k in spec:
        if k not in allowed:
            raise InputError(f"element {full}: '{etype_name}' has no key '{k}'", spec.where_key(k),
                             suggest(k, allowed) or "keys: " + ", ".join(sorted(allowed)))
    nodes = _nodes(full, spec, et, port_map, prefix)
    el = Element(full, et, nodes, pos, raw=spec, env=vals.env, in_part=bool(prefix))
    what = f"element {full}"
    if et.param:
        if et.param not in spec:
            raise InputError(f"{what}: missing parameter '{et.param}' ({et.unit})", spec.pos)
        el.value = vals.si_known(spec[et.param], et.unit, positive=True)
        if el.value is None:
            el.value = vals.si(spec[et.param], spec.where(et.param), f"{what} {et.param}",
                               et.unit, positive=True)
    else:
        if "waveform" not in spec:
            raise InputError(f"{what}: missing 'waveform' (a number or a mapping with 'shape:')",
                             spec.pos)
        from .sources import build_waveform

        _check_files(spec["waveform"], base_dir, confine)
        el.waveform = build_waveform(spec["waveform"], spec.where("waveform"), vals, et.unit,
                                     f"{what} waveform", base_dir)
    yield el


def _check_files(wave, base_dir: str, confine):
    """With a `confine` folder, a table waveform's `file:` must lie inside it (an error at
    `file:`). Everything else about the file (missing, a device, a NUL in its name, its
    contents) is for the table's reader (sources, waveforms, csvio) to say."""
    if confine is None or not isinstance(wave, LMap) or wave.get("shape") != "table" \
            or "file" not in wave:
        return
    name = wave["file"]
    if not isinstance(name, (str, int)) or isinstance(name, bool):
        return                      # not a name: build_waveform says so
    _file_path(str(name), base_dir, confine, wave.where("file"), "table file")


def _file_path(name: str, base_dir: str, confine, pos: Pos, what: str = "file") -> str:
    """`name` relative to `base_dir`, resolved inside `confine` when there is one."""
    path = os.path.join(base_dir, name)
    if confine is None or "\0" in name:   # (a name with a NUL opens nothing: its reader says so)
        return path
    return confined_path(path, confine, pos, what, shown=name)


def confined_path(path, root, pos: Pos | None, what: str = "file", shown=None) -> str:
    """`path` with every symbolic link resolved (`os.path.realpath`), if that lies inside the
    folder `root` (itself resolved); else an InputError at `pos` that shows the path only as
    written, or as `shown` (never where its links lead)."""
    from ..errors import excerpt

    path = os.fspath(path)
    top = os.path.realpath(os.fspath(root))
    try:
        real = os.path.realpath(path)
        inside = os.path.commonpath([real, top]) == top
    except (ValueError, OSError):   # a NUL, another drive, a link loop
        inside = False
    if not inside:
        raise InputError(f"{what} '{excerpt(path if shown is None else shown, 200)}' is outside"
                         " the folder this netlist may"
                         " read", pos, "name a file in the netlist's own folder")
    return real


def _fast_types(types: dict, default_domain) -> dict:
    """type name -> (ElementType, allowed keys, parameter, its unit, values known, grounded?,
    domain, raw node names known to be of that domain) for the element types that the fast
    path of `_add_elements` takes: passive ones of the default domain (or of any domain, when
    there is no default)."""
    out, seen = {}, {}
    for name, et in types.items():
        if et.param and (default_domain is None or default_domain == et.domain):
            out[name] = (et, frozenset(("type", "nodes", et.param)), et.param, et.unit, {},
                         et.grounded, et.domain, seen.setdefault(et.domain, {}))
    return out


def _nodes(full: str, spec: LMap, et: ElementType, port_map: dict, prefix: str) -> tuple:
    raw = spec.get("nodes")
    where = spec.where("nodes") if "nodes" in spec else spec.pos
    if not isinstance(raw, list) or not raw:
        raise InputError(f"element {full}: 'nodes' must be a list such as [a, b]", where)
    if len(raw) > 2 or (len(raw) == 1 and not et.grounded):
        need = "[node] or [node, ground]" if et.grounded else "two nodes [p, n]"
        raise InputError(f"element {full}: {et.name} takes {need}, got {len(raw)}", where)
    names = []
    for i, n in enumerate(raw):
        if n is None or isinstance(n, (bool, float, dict, list)):
            raise InputError(f"element {full}: node {n!r} is not a name", raw.where(i))
        c = canonical_node(n)
        if c != GROUND:
            c = port_map.get(c, f"{prefix}{c}")
        names.append(c)
    if len(names) == 1:
        names.append(GROUND)
    if et.grounded and names[1] != GROUND:
        if names[0] == GROUND:          # [ground, x1]: the nodes the wrong way round
            hint = f"write nodes: [{raw[1]}]"
        else:
            hint = f"write nodes: [{raw[0]}]; connect '{raw[1]}' with a spring or damper"
        raise InputError(f"element {full}: a {et.name} is referenced to the inertial frame, so its"
                         f" second node must be ground, not '{raw[1]}'", raw.where(1), hint)
    if names[0] == names[1]:
        raise InputError(f"element {full}: both nodes are '{names[0]}', the element is shorted", where)
    return tuple(names)


def _part(full: str, spec: LMap, vals: Values, port_map: dict, prefix: str, base_dir, depth):
    """Expand a part instance: its parameters over the netlist's, its nodes prefixed, ports mapped."""
    if depth >= MAX_PART_DEPTH:
        raise InputError(f"element {full}: parts nested deeper than {MAX_PART_DEPTH}", spec.pos)
    lib = parts()
    pname = spec.get("part")
    if not isinstance(pname, str) or pname not in lib:
        raise InputError(f"element {full}: unknown part '{pname}'", spec.where("part") if "part" in spec else spec.pos,
                         suggest(pname, lib) or "parts: " + ", ".join(lib))
    part = lib[pname].spec
    ports = list(part.get("ports") or [])
    given = spec.get("ports")
    if not isinstance(given, dict):
        raise InputError(f"element {full}: 'ports' must map each port of {pname} ({', '.join(ports)})"
                         " to a node", spec.where("ports") if "ports" in spec else spec.pos)
    for k in given:
        if k not in ports:
            raise InputError(f"element {full}: part {pname} has no port '{k}'", given.where_key(k),
                             suggest(k, ports) or "ports: " + ", ".join(ports))
    missing = [p for p in ports if p not in given]
    if missing:
        raise InputError(f"element {full}: port(s) {', '.join(missing)} of {pname} not connected",
                         spec.where("ports"))
    pdefs = part.get("parameters") or {}
    for k in spec:
        if k not in ("type", "part", "ports", "domain") and k not in pdefs:
            raise InputError(f"element {full}: part {pname} has no parameter '{k}'", spec.where_key(k),
                             suggest(k, pdefs) or "parameters: " + ", ".join(pdefs))
    env: dict = {}
    pvals = Values(env, vals.warnings)
    for k, default in pdefs.items():
        if k in spec:
            env[k] = vals.quantity(spec[k], spec.where(k), f"element {full} {k}")
        elif default is None:
            raise InputError(f"element {full}: part {pname} needs parameter '{k}'", spec.pos)
        else:
            env[k] = pvals.quantity(default, pdefs.where(k), f"part {pname} parameter {k}")
    inner_map = {}
    for port, node in given.items():
        if node is None or isinstance(node, (bool, float, dict, list)):
            raise InputError(f"element {full}: port {port} is connected to {node!r}, which is not"
                             " a node name", given.where(port))
        c = canonical_node(node)
        inner_map[port] = c if c == GROUND else port_map.get(c, f"{prefix}{c}")
    blame = {k: spec.where(k) for k in pdefs if k in spec}   # values the instance gave
    try:
        yield from _elements(part["elements"], Values(env, vals.warnings), inner_map, f"{full}.",
                             part.get("domain"),
                             os.path.dirname(lib[pname].file), depth + 1)
    except InputError as exc:
        # a mistake in a value the instance passed belongs at the instance, not in the part file
        culprit = _culprit(exc, part["elements"], blame, env)
        if culprit is None:
            raise
        raise InputError(f"{exc.message} (from {pname}'s parameter '{culprit}' given here)",
                         blame[culprit], exc.hint) from None


def _culprit(exc, elems, blame, env):
    """The instance-given part parameter that a failing inner value used, if any."""
    from ..read.expr import ExprError, parse

    if not blame or exc.pos is None:
        return None
    for spec in elems.values():
        if not isinstance(spec, LMap):
            continue
        for key, raw in spec.items():
            if spec.where(key) != exc.pos or not isinstance(raw, str):
                continue
            try:
                names = parse(raw, env).names()
            except ExprError:
                return None
            return next((n for n in names if n in blame), None)
    return None


def _add(net: Network, el: Element):
    """Add an element, keeping one domain per node and unique names."""
    elements, node_domain = net.elements, net.node_domain
    if el.name in elements:
        raise InputError(f"duplicate element name '{el.name}'", el.pos)
    domain = el.etype.domain
    for n in el.nodes:
        if n == GROUND:
            continue
        d = node_domain.get(n)
        if d is None:
            node_domain[n] = domain
            net.nodes.append(n)
        elif d != domain:
            other = next(e.name for e in net.elements.values() if n in e.nodes)
            raise InputError(
                f"element {el.name}: node '{n}' is {net.node_domain[n]} (element {other}) but"
                f" {el.name} is {el.domain}; domains meet only through a coupling element", el.pos)
    net.elements[el.name] = el
