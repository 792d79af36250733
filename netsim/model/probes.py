"""Probe syntax: `v(node)`, `x(node)`, `a(node)`, `f(element)`/`i(element)` and differences `v(a,b)`."""
from __future__ import annotations

import re
from dataclasses import dataclass

GROUND_NAMES = ("ground", "gnd", "0")   # in any letter case: GND, Ground, ...
GROUND = "ground"

_PROBE = re.compile(r"^\s*([vxafi])\s*\(\s*([^,()]+?)\s*(?:,\s*([^,()]+?)\s*)?\)\s*$")


def is_ground(text: str) -> bool:
    """True for a name of the reference node: `0`, or `ground` / `gnd` in any letter case
    (SPICE users write GND; a Ground that silently made a new, floating node would be worse)."""
    return text == "0" or (len(text) in (3, 6) and text.lower() in ("gnd", "ground"))


def canonical_node(name) -> str:
    """A node's canonical name: YAML integers become their decimal text; ground aliases
    (`0`, and `ground`/`gnd` in any case) are `ground`."""
    if isinstance(name, bool):
        raise ValueError("a node name cannot be true/false")
    try:
        text = str(name).strip()
    except ValueError:          # an integer beyond Python's int-to-text limit
        text = hex(name)
    return GROUND if is_ground(text) else text


@dataclass(frozen=True)
class ProbeRef:
    """A parsed probe: its letter (v, x, a, f), and its nodes or element, as written."""

    text: str
    letter: str                    # 'v', 'x', 'a' (node probes) or 'f' (element; i is f)
    targets: tuple                 # (node,) / (node_a, node_b) / (element,)
    element: bool = False          # x(E) / a(E): integral / rate of E's through variable

    @property
    def is_node(self) -> bool:
        """True for a probe of nodes (v, x, a of a node or a difference)."""
        return self.letter in "vxa" and not self.element


def parse_probe(text) -> ProbeRef:
    """Parse probe text; raises ValueError with a message a student can act on."""
    if not isinstance(text, str):
        raise ValueError(f"a probe is written like v(node) or f(element), not {text!r}")
    m = _PROBE.match(text)
    if not m:
        raise ValueError(
            f"cannot read probe '{text}': write v(node), x(node), a(node), f(element),"
            " i(element) or a difference such as v(a,b)")
    letter, first, second = m.group(1), m.group(2), m.group(3)
    if letter == "i":
        letter = "f"
    if letter == "f":
        if second is not None:
            raise ValueError(f"probe '{text}': f(...) and i(...) take one element name")
        return ProbeRef(text.strip(), "f", (first,))
    nodes = (canonical_node(first),) if second is None else (canonical_node(first), canonical_node(second))
    return ProbeRef(text.strip(), letter, nodes)
