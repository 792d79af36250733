"""The component library: domains, element types and parts, read from `components/` as data.

The engine knows only the element *kinds* (`netsim.model.kinds`); which element type of
which domain has which kind, parameter, unit and ports is written in YAML files, so a new
domain is a new file. A type's `nodes:` lists its terminals, two per port (``[p, n]``: one
port); a type of several ports names them and their domains with `ports:` (a mapping
port name -> domain, in the order of `nodes:`): the couplers of `couplers.yaml`, a file of
types (`couplers:`) rather than a domain, each joining two domains.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from ..errors import InputError, Pos
from .kinds import KINDS


@dataclass(frozen=True)
class PortType:
    """One port of an element type: its name ('' for the one port of a two-terminal type),
    its two terminals as the library names them (``("p", "n")``) and its domain."""

    name: str
    nodes: tuple
    domain: str


@dataclass(frozen=True)
class ElementType:
    """One element type of a domain: its kind, its parameter, how the kind's p follows from
    it, and its ports."""

    name: str
    domain: str
    kind: str
    param: str | None = None       # parameter key, e.g. "k"
    unit: str = ""                 # unit of the parameter (passive) or of the waveform (sources)
    reciprocal: bool = False       # p = 1/param (spring, damper) instead of p = param
    grounded: bool = False         # second node must be ground (a mass)
    derivative: int = 0            # a source driven by this derivative of its waveform
    ports: tuple = ()              # PortType per port, in the order of the netlist's nodes
    signed: bool = False           # the parameter may be negative (never 0): a coupler's ratio
    control: bool = False          # a controlled-source alias: `control:` + `gain:` only (vcvs)
    couples: str = ""              # a port-less type's key naming the elements it couples
    law: str = ""                  # the key of a law that may stand for the parameter (B1): "force"
    params: tuple = ()             # a type of several parameters (a stop, a diode): its
                                   # `parameters:` mapping as (name, spec) pairs (netsim.model.switched)

    @property
    def terminals(self) -> tuple:
        """The terminal names of every port in order: what `nodes:` lists (``("p", "n")``)."""
        return tuple(t for port in self.ports for t in port.nodes)


@dataclass(frozen=True)
class Domain:
    """A domain's variables (across, through, integral, rate) with symbols and ASCII units."""

    name: str
    across: dict
    through: dict
    integral: dict
    rate: dict
    types: dict = field(default_factory=dict)
    through_integral: dict = field(default_factory=dict)
    through_rate: dict = field(default_factory=dict)
    file: str = ""                 # the domain file it was read from
    drawing: str = ""              # how `netsim draw` draws it: "mechanical", "circuit" (or by its across)

    def probe_unit(self, letter: str, element: bool = False) -> str:
        """ASCII unit of a probe letter (v, x, a, f/i) in this domain; `element` for x(E), a(E)."""
        if element and letter in "xa":
            return (self.through_integral if letter == "x" else self.through_rate)["unit"]
        return {"v": self.across, "x": self.integral, "a": self.rate, "f": self.through}[letter]["unit"]


@dataclass(frozen=True)
class Part:
    """A composite part: a sub-network with named ports and default parameters."""

    name: str
    file: str
    spec: dict  # the parsed YAML (LMap) of the part file


def components_dir() -> Path:
    """Where the library lives: beside the package in a checkout, inside it in a wheel."""
    env = os.environ.get("NETSIM_COMPONENTS")
    if env:
        return Path(env)
    pkg = Path(__file__).resolve().parent.parent  # netsim/
    for cand in (pkg / "components", pkg.parent / "components"):
        if (cand / "translational.yaml").is_file():
            return cand
    try:  # an installed wheel maps components/ to the package netsim.components
        from importlib.resources import files

        return Path(str(files("netsim.components")))
    except Exception:  # pragma: no cover
        raise InputError("netsim's component library (components/) was not found") from None


def _types(entries, domain: str | None) -> dict:
    """The element types of an `elements:` (or `couplers:`) mapping; `domain` None for
    types whose `ports:` name their domains (a coupler's own domain is its port a's)."""
    types = {}
    for tname, spec in entries.items():
        kind = spec["kind"]
        if kind not in KINDS:
            raise InputError(f"element type '{tname}': unknown kind '{kind}'", spec.where("kind"))
        param = spec.get("parameter") or {}
        several = spec.get("parameters") or {}
        ports = _ports(tname, spec, domain)
        types[tname] = ElementType(
            name=tname, domain=domain or ports[0].domain, kind=kind, param=param.get("name"),
            unit=str(param.get("unit", spec.get("unit", ""))),
            reciprocal=spec.get("p") == "reciprocal", grounded=bool(spec.get("grounded")),
            derivative=int(spec.get("derivative", 0)), ports=ports,
            signed=bool(spec.get("signed")), control=bool(spec.get("control")),
            couples=str(spec.get("couples", "")), law=str(spec.get("law", "")),
            params=tuple((str(k), v) for k, v in several.items()),
        )
    return types


def _load_domain(path: Path, doc) -> Domain:
    """One domain file (its path and its document): its variables and its element types."""
    name = doc["domain"]
    types = _types(doc["elements"], name)
    return Domain(name, dict(doc["across"]), dict(doc["through"]), dict(doc["integral"]),
                  dict(doc["rate"]), types, dict(doc["through_integral"]), dict(doc["through_rate"]),
                  str(path), str(doc.get("drawing", "")))


def _ports(tname: str, spec, domain: str) -> tuple:
    """The ports of a type: its `nodes:` two by two, in `domain` (or in the domains its
    `ports:` mapping names, one per pair); the count must be what its kind has."""
    terminals = tuple(str(t) for t in spec.get("nodes", ("p", "n")))
    if KINDS[spec["kind"]].couples:             # (a coupling of other elements: no port)
        return ()
    named = spec.get("ports") or {"": domain}
    want = KINDS[spec["kind"]].ports
    if len(terminals) != 2 * len(named) or len(named) != want:
        where = spec.where("nodes") if "nodes" in spec else spec.pos
        raise InputError(f"element type '{tname}': a {spec['kind']} kind has {want} port(s),"
                         f" {2 * want} nodes; it lists {len(terminals)}", where)
    return tuple(PortType(str(pname), terminals[2 * k: 2 * k + 2], str(pdom))
                 for k, (pname, pdom) in enumerate(named.items()))


@lru_cache(maxsize=None)
def _files() -> tuple:
    """The library's YAML files other than the analogies, read once: ((path, document) of
    each domain file, (path, document) of each coupler file)."""
    from ..read.yamlpos import load_file

    doms, couplers = [], []
    for path in sorted(components_dir().glob("*.yaml")):
        if path.name == "analogies.yaml":
            continue
        doc = load_file(str(path))
        (couplers if "couplers" in doc else doms).append((path, doc))
    return tuple(doms), tuple(couplers)


@lru_cache(maxsize=None)
def couplers() -> dict[str, ElementType]:
    """The two-port types joining domains (`couplers.yaml`), by type name."""
    out = {}
    for path, doc in _files()[1]:
        for tname, et in _types(doc["couplers"], None).items():
            bad = [pt.domain for pt in et.ports if pt.domain not in domains()]
            if bad:
                raise InputError(f"coupler type '{tname}': unknown domain '{bad[0]}'",
                                 Pos(str(path), 1, 1))
            out[tname] = et
    return out


@lru_cache(maxsize=None)
def domains() -> dict[str, Domain]:
    """Every domain of the library, by name (a name two files define is an InputError)."""
    out = {}
    for path, doc in _files()[0]:
        dom = _load_domain(path, doc)
        if dom.name in out:             # one domain in two files: one would hide the other
            raise InputError(f"domain '{dom.name}' is defined twice: in {out[dom.name].file}"
                             f" and in {dom.file}", Pos(dom.file, 1, 1))
        out[dom.name] = dom
    return out


@lru_cache(maxsize=None)
def analogies() -> dict:
    """The analogy tables (components/analogies.yaml): name -> its mapping of element types."""
    from ..read.yamlpos import load_file

    return dict(load_file(str(components_dir() / "analogies.yaml")))


@lru_cache(maxsize=None)
def _all_types() -> dict:
    """Every element type by name; a name two domain files define is an InputError."""
    out: dict = {}
    for dom in domains().values():
        for tname, et in dom.types.items():
            if tname in out:
                first = domains()[out[tname].domain].file
                raise InputError(f"element type '{tname}' is defined twice: in {first}"
                                 f" ({out[tname].domain}) and in {dom.file} ({dom.name});"
                                 " element type names are unique across the library",
                                 Pos(dom.file, 1, 1))
            out[tname] = et
    for tname, et in couplers().items():
        if tname in out:
            raise InputError(f"element type '{tname}' is defined twice: as a coupler and in"
                             f" {domains()[out[tname].domain].file}; element type names are"
                             " unique across the library", Pos(components_dir().name, 1, 1))
        out[tname] = et
    return out


def element_types() -> dict[str, ElementType]:
    """Every element type of every domain, by type name (names are unique across domains:
    a name that two domain files define is an InputError naming both)."""
    return dict(_all_types())


@lru_cache(maxsize=None)
def parts() -> dict[str, Part]:
    """Every part in components/parts/, by part name."""
    from ..read.yamlpos import load_file

    out = {}
    pdir = components_dir() / "parts"
    for path in sorted(pdir.glob("*.yaml")) if pdir.is_dir() else []:
        doc = load_file(str(path))
        name = doc.get("part", path.stem)
        if not isinstance(doc, dict) or "elements" not in doc:
            raise InputError("a part file needs 'part:', 'ports:' and 'elements:'", Pos(str(path), 1, 1))
        out[name] = Part(name, str(path), doc)
    return out


def clear_caches():
    """Forget everything read from the library (for a test that points `NETSIM_COMPONENTS`
    at another folder, and back; what is derived from `domains()`, such as the probe
    aliases, follows its new value)."""
    for fn in (_files, couplers, domains, analogies, _all_types, parts):
        fn.cache_clear()
