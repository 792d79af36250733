"""The component library: domains, element types and parts, read from `components/` as data.

The engine knows only the element *kinds* (A, T, D and the two source kinds); which
element type of which domain has which kind, parameter and unit is written here, in
YAML files, so a new domain is a new file.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from ..errors import InputError, Pos

KINDS = ("A", "T", "D", "across_source", "through_source")
PASSIVE = ("A", "T", "D")


@dataclass(frozen=True)
class ElementType:
    """One element type of a domain: its kind, its parameter and how the kind's p follows from it."""

    name: str
    domain: str
    kind: str
    param: str | None = None       # parameter key, e.g. "k"
    unit: str = ""                 # unit of the parameter (passive) or of the waveform (sources)
    reciprocal: bool = False       # p = 1/param (spring, damper) instead of p = param
    grounded: bool = False         # second node must be ground (a mass)
    derivative: int = 0            # a source driven by this derivative of its waveform
    ports: tuple = ("p", "n")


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


def _load_domain(path: Path) -> Domain:
    from ..read.yamlpos import load_file

    doc = load_file(str(path))
    name = doc["domain"]
    types = {}
    for tname, spec in doc["elements"].items():
        kind = spec["kind"]
        if kind not in KINDS:
            raise InputError(f"element type '{tname}': unknown kind '{kind}'", spec.where("kind"))
        param = spec.get("parameter") or {}
        types[tname] = ElementType(
            name=tname, domain=name, kind=kind, param=param.get("name"),
            unit=str(param.get("unit", spec.get("unit", ""))),
            reciprocal=spec.get("p") == "reciprocal", grounded=bool(spec.get("grounded")),
            derivative=int(spec.get("derivative", 0)), ports=tuple(spec.get("nodes", ("p", "n"))),
        )
    return Domain(name, dict(doc["across"]), dict(doc["through"]), dict(doc["integral"]),
                  dict(doc["rate"]), types, dict(doc["through_integral"]), dict(doc["through_rate"]))


@lru_cache(maxsize=None)
def domains() -> dict[str, Domain]:
    """Every domain of the library, by name."""
    out = {}
    for path in sorted(components_dir().glob("*.yaml")):
        if path.name != "analogies.yaml":
            dom = _load_domain(path)
            out[dom.name] = dom
    return out


@lru_cache(maxsize=None)
def analogies() -> dict:
    """The analogy tables (components/analogies.yaml): name -> its mapping of element types."""
    from ..read.yamlpos import load_file

    return dict(load_file(str(components_dir() / "analogies.yaml")))


def element_types() -> dict[str, ElementType]:
    """Every element type of every domain, by type name (names are unique across domains)."""
    out = {}
    for dom in domains().values():
        out.update(dom.types)
    return out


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
