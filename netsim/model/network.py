"""The validated network: `Element` (a type, its ports and its values) and `Network`.

What `netsim.model.netlist` builds and every later stage (topology, assembly, analysis)
reads; nothing of YAML but positions.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import NamedTuple

from ..errors import Pos
from ..read.yamlpos import LMap
from .library import ElementType
from .paths import file_path


class Port(NamedTuple):
    """One port of an element: its two nodes (canonical names; the port's through variable
    flows from the first to the second through the element) and its domain."""

    nodes: tuple
    domain: str


@dataclass(slots=True)
class Element:
    """One element of the network, in SI, with the kind's coefficient p: its type, its nodes
    (two per port of its type, in the type's order: ``(p, n)`` for a two-terminal element,
    the one-port case) and its values. `ports` pairs them with each port's domain."""

    name: str
    etype: ElementType
    nodes: tuple            # canonical names, two per port
    site: object            # its Pos; or the mapping that has it under its name (pos when asked)
    value: float | None = None      # the parameter as given (e.g. k in N/m)
    waveform: object = None         # sources: what drives the source, before etype.derivative
    raw: dict = field(default_factory=dict)   # the YAML entry, for writers (dual)
    env: dict = field(default_factory=dict)   # the parameters its values were evaluated in
    in_part: bool = False                     # expanded from a part (raw refers to part parameters)
    control: object = None                    # a controlled source: its control Probe (value = gain)
    coupled: tuple = ()                       # a coupling (mutual inductance): the elements it couples
    law: object = None                        # a nonlinear law (B1): its read.law_code.LawCode
    values: dict = field(default_factory=dict)   # a type of several parameters: name -> SI value

    @property
    def pos(self) -> Pos:
        """Where the element is named in the netlist."""
        site = self.site
        if type(site) is not Pos:
            site = self.site = site.where_key(self.name)
        return site

    @property
    def ports(self) -> tuple:
        """A `Port` per port of its type: its two nodes and its domain. (Made when asked: a
        large netlist's load builds only the flat node tuples.)"""
        nodes = self.nodes
        return tuple(Port(nodes[2 * k: 2 * k + 2], pt.domain) for k, pt in enumerate(self.etype.ports))

    @property
    def kind(self) -> str:
        """Its kind (`netsim.model.kinds`), from its type."""
        return self.etype.kind

    @property
    def domain(self) -> str:
        """Its type's domain (the domain of each of its ports, for a one-port element)."""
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
        """The folder that file names in the netlist are relative to."""
        if self.base is not None:
            return self.base
        return os.path.dirname(os.path.abspath(self.file)) if not self.file.startswith("<") else os.getcwd()

    def where(self) -> Pos:
        """The position of the netlist document itself (for messages about it as a whole)."""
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
        return file_path(str(name), self.base_dir, self.confine, pos)
