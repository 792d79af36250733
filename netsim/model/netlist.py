"""Netlist text -> validated `Network`: parameters evaluated, elements typed, parts expanded.

Later stages (topology, assembly, analysis) work on the `Network` only and never look
at YAML again; every object keeps the `Pos` of the node it came from for error messages.
"""
from __future__ import annotations

import os
import re

from ..errors import InputError, Pos
from ..read.spelling import suggest
from ..read.values import Values
from ..read.yamlpos import LList, LMap, load_text, read_file
from .library import ElementType, domains, element_types
from .network import Element, Network
from .parameters import RESERVED, parameters  # noqa: F401  (RESERVED: schema reads it here)
from .parts import expand
from .paths import check_table_files, confined_path  # noqa: F401  (tests read it here)
from .probes import GROUND, canonical_node, is_ground

TOP_KEYS = ("netsim", "name", "title", "description", "domain", "parameters", "elements",
            "analyses", "probes", "analog_of", "map", "scale")
VERSIONS = (1,)
_SAFE_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.+-]*$")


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
    """The validated Network of a netlist document: top-level keys checked, parameters
    evaluated, elements added (parts expanded), probes and analyses parsed."""
    from .analyses import parse_analyses, parse_probes

    if not isinstance(doc, LMap):
        raise InputError("a netlist is a YAML mapping starting with 'netsim: 1'", Pos(file, 1, 1))
    _check_top(doc, file)
    name = doc.get("name", os.path.splitext(os.path.basename(file))[0] if not file.startswith("<") else "netlist")
    if not isinstance(name, str) or not _SAFE_NAME.match(name):
        raise InputError(f"name '{name}' must be a plain identifier (letters, digits, _ . + -)",
                         doc.where("name"), "it names the output files, so it cannot hold a path")
    title = _text(doc.get("title") or name)
    params = parameters(doc, overrides or {})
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
    pending = _add_elements(net, elems, vals, default_domain)
    if pending:                     # controlled sources and couplings: they name others
        from .controlled import resolve

        resolve(net, pending)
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
    """The format version, the analog keys' shapes and no unknown top-level key."""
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


def _add_elements(net: Network, elems: LMap, vals: Values, default_domain):
    """Add the netlist's elements to `net`, parts expanded, in order; returns those that
    name other elements or probes (controlled sources, couplings), to resolve once all are in.

    A plain element whose every entry is as expected is added directly (its position is
    only looked up for a message); anything else takes the careful path, `_element`, which
    reports the first mistake exactly where it is."""
    base_dir = net.base_dir
    fast = _fast_types(element_types(), default_domain)
    env = vals.env
    elements = net.elements
    pending = []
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
            if el.control is not None or el.coupled:
                pending.append(el)
    return pending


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
        yield from expand(full, spec, vals, port_map, prefix, depth, _elements)
        return
    if etype_name not in types:
        raise InputError(f"element {full}: unknown element type '{etype_name}'", spec.where("type"),
                         suggest(etype_name, list(types) + ["part"]))
    et = types[etype_name]
    dom = spec.get("domain")        # (the netlist's `domain:` is only a default: a type fixes its own)
    if dom is not None and dom != et.domain and not len(et.ports) > 1:
        if not isinstance(dom, str) or dom not in domains():
            raise InputError(f"element {full}: unknown domain '{dom}'", spec.where("domain"),
                             suggest(dom, domains()))
        raise InputError(f"element {full}: '{etype_name}' is a {et.domain} element, not {dom}",
                         spec.where("domain"))
    allowed = _keys(et)
    for k in spec:
        if k not in allowed:
            from .controlled import key_error

            exc = key_error(et, k, spec, f"element {full}")
            if exc is not None:
                raise exc
            raise InputError(f"element {full}: '{etype_name}' has no key '{k}'", spec.where_key(k),
                             suggest(k, allowed) or "keys: " + ", ".join(sorted(allowed)))
    what = f"element {full}"
    if et.couples:
        from .controlled import coupling

        yield coupling(full, spec, et, pos, vals, prefix)
        return
    nodes = _nodes(full, spec, et, port_map, prefix)
    el = Element(full, et, nodes, pos, raw=spec, env=vals.env, in_part=bool(prefix))
    if et.law and et.law in spec:           # a law in place of the parameter (extension B1)
        from .laws import law_element

        law_element(el, spec, vals, what)
    elif et.params:                         # several parameters: a switched element (B2)
        from .switched import switched_element

        check_table_files(spec.get("closed"), base_dir, confine)
        switched_element(el, spec, vals, what, base_dir)
    elif et.param:
        if et.param not in spec:
            unit = et.unit or "a number"
            if et.law:                      # (extension B1: a law may stand for it)
                from .laws import law_units

                var, var_unit, out_unit = law_units(et)
                raise InputError(f"{what}: missing parameter '{et.param}' ({unit}) or a law"
                                 f" '{et.law}: ...'", spec.pos,
                                 f"write {et.param}: a value in {unit}, or {et.law}: an"
                                 f" expression of {var} (in {var_unit}) giving {out_unit}")
            raise InputError(f"{what}: missing parameter '{et.param}' ({unit})", spec.pos)
        el.value = _param(vals, spec, et, what)
    elif "control" in spec or "gain" in spec or et.control:
        from .controlled import controlled

        controlled(el, spec, what, prefix, port_map)
    else:
        if "waveform" not in spec:
            raise InputError(f"{what}: missing 'waveform' (a number or a mapping with 'shape:')",
                             spec.pos)
        from .sources import build_waveform

        check_table_files(spec["waveform"], base_dir, confine)
        el.waveform = build_waveform(spec["waveform"], spec.where("waveform"), vals, et.unit,
                                     f"{what} waveform", base_dir)
    yield el


def _keys(et: ElementType) -> set:
    """The keys an element of type `et` may have."""
    if et.couples:
        return {"type", "domain", et.couples, et.param}
    if et.params:
        return {"type", "nodes", "domain"} | {name for name, _ in et.params}
    if et.param:
        return {"type", "nodes", "domain", et.param} | ({et.law} if et.law else set())
    if et.control:
        return {"type", "nodes", "domain", "control", "gain"}
    from .controlled import can_be_controlled

    return {"type", "nodes", "domain", "waveform"} | (
        {"control", "gain"} if can_be_controlled(et) else set())


def _param(vals: Values, spec: LMap, et: ElementType, what: str) -> float:
    """The element's parameter in SI: positive, or for a signed one (a coupler's ratio)
    any finite value but 0."""
    if not et.signed:
        value = vals.si_known(spec[et.param], et.unit, positive=True)
        if value is None:
            value = vals.si(spec[et.param], spec.where(et.param), f"{what} {et.param}",
                            et.unit, positive=True)
        return value
    value = vals.si(spec[et.param], spec.where(et.param), f"{what} {et.param}", et.unit)
    if value == 0:
        raise InputError(f"{what} {et.param}: must not be 0 (a {et.name} of ratio 0 joins"
                         " nothing)", spec.where(et.param),
                         "a negative value reverses the port's sense")
    return value


def _fast_types(types: dict, default_domain) -> dict:
    """type name -> (ElementType, allowed keys, parameter, its unit, values known, grounded?,
    domain, raw node names known to be of that domain) for the element types that the fast
    path of `_add_elements` takes: passive one-port ones of the default domain (or of any
    domain, when there is no default)."""
    out, seen = {}, {}
    for name, et in types.items():
        if et.param and len(et.ports) == 1 and (default_domain is None or default_domain == et.domain):
            out[name] = (et, frozenset(("type", "nodes", et.param)), et.param, et.unit, {},
                         et.grounded, et.domain, seen.setdefault(et.domain, {}))
    return out


_COUNTS = {2: "two", 4: "four", 6: "six", 8: "eight"}


def _nodes(full: str, spec: LMap, et: ElementType, port_map: dict, prefix: str) -> tuple:
    """The element's nodes, canonical and mapped through a part's ports: as many as its
    type's ports have terminals (one fewer for a grounded type, whose last is ground)."""
    raw = spec.get("nodes")
    def where():                    # (only for a message: looking it up costs a third of a large load)
        return spec.where("nodes") if "nodes" in spec else spec.pos

    if not isinstance(raw, list) or not raw:
        raise InputError(f"element {full}: 'nodes' must be a list such as [a, b]", where())
    terminals = et.terminals
    if len(raw) != len(terminals) and not (et.grounded and len(raw) == len(terminals) - 1):
        listed = ", ".join(terminals)
        need = (f"[{', '.join(terminals[:-1])}] or [{listed}]" if et.grounded else
                f"{_COUNTS.get(len(terminals), len(terminals))} nodes [{listed}]")
        raise InputError(f"element {full}: {et.name} takes {need}, got {len(raw)}", where())
    names = []
    for i, n in enumerate(raw):
        if n is None or isinstance(n, (bool, float, dict, list)):
            raise InputError(f"element {full}: node {n!r} is not a name", raw.where(i))
        c = canonical_node(n)
        if c != GROUND:
            c = port_map.get(c, f"{prefix}{c}")
        names.append(c)
    if len(names) < len(terminals):
        names.append(GROUND)
    if et.grounded and names[-1] != GROUND:
        if names[0] == GROUND:          # [ground, x1]: the nodes the wrong way round
            hint = f"write nodes: [{raw[1]}]"
        else:
            hint = f"write nodes: [{raw[0]}]; connect '{raw[1]}' with a spring or damper"
        raise InputError(f"element {full}: a {et.name} is referenced to the inertial frame, so its"
                         f" second node must be ground, not '{raw[1]}'", raw.where(1), hint)
    for k in range(0, len(names), 2):
        if names[k] == names[k + 1]:
            raise InputError(f"element {full}: both nodes are '{names[k]}', the element is shorted",
                             where())
    return tuple(names)


def _add(net: Network, el: Element):
    """Add an element, keeping one domain per node and unique names."""
    elements, node_domain = net.elements, net.node_domain
    if el.name in elements:
        raise InputError(f"duplicate element name '{el.name}'", el.pos)
    for port in el.ports:
        domain = port.domain
        for n in port.nodes:
            if n == GROUND:
                continue
            d = node_domain.get(n)
            if d is None:
                node_domain[n] = domain
                net.nodes.append(n)
            elif d != domain:
                _domain_clash(net, el, n, d, port)

    net.elements[el.name] = el


def _domain_clash(net: Network, el: Element, node: str, domain: str, port):
    """The error of a node of `domain` used by an element (port) of another: at the element;
    for a port of a coupler, at that port's node in its `nodes:` list; for an element of a
    part, at the part instance (whose ports joined the domains)."""
    other = next((e.name for e in net.elements.values() if node in e.nodes), el.name)
    if len(el.etype.ports) == 1:
        raise InputError(f"element {el.name}: node '{node}' is {domain} (element {other}) but"
                         f" {el.name} is {port.domain}; domains meet only through a coupling"
                         " element", net.where_element(el) if el.in_part else el.pos)
    k = next(k for k, pt in enumerate(el.ports) if pt == port)
    name = el.etype.ports[k].name
    at = el.nodes.index(node, 2 * k)
    raw = el.raw.get("nodes")
    where = net.where_element(el) if el.in_part or not hasattr(raw, "where") else raw.where(at)
    raise InputError(f"element {el.name}: port {name} of a {el.etype.name} is {port.domain}, but"
                     f" node '{node}' is {domain} (element {other})", where,
                     f"connect port {name} ({', '.join(el.etype.terminals[2 * k: 2 * k + 2])})"
                     f" to {port.domain} nodes")
