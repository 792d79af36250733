"""`netsim draw`'s symbols come from an element's kind and its domain's drawing style, never from
its type's name: every kind has a symbol in both styles, the style is the domain's (its
``drawing:`` key when the library gives one), and no draw module names an element type."""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import pytest

from netsim.model import kinds
from netsim.model.library import domains
from netsim.report import draw_symbols
from netsim.report.draw_symbols import STYLES, is_mechanical, symbol

REPORT = Path(draw_symbols.__file__).resolve().parent


@dataclass
class _El:
    """An element as the symbols read it: its kind, domain and type's derivative."""

    kind: str
    domain: str = "translational"
    derivative: int = 0

    @property
    def etype(self):
        return self


@pytest.mark.parametrize("kind", list(kinds.KINDS))
def test_every_kind_has_a_symbol_in_both_styles(kind):
    for mech in (True, False):
        lines, circles, texts = symbol(_El(kind), mech)
        assert lines and all(len(line) >= 2 for line in lines)
        assert all(-0.5 <= u <= 0.5 for line in lines for u, _ in line)   # along the edge


def test_passive_kinds_look_different_in_each_style_and_from_each_other():
    for mech in (True, False):
        shapes = [symbol(_El(k), mech) for k in kinds.PASSIVE]
        assert len({repr(s) for s in shapes}) == len(shapes)
    for k in kinds.PASSIVE:
        assert symbol(_El(k), True) != symbol(_El(k), False)
    # a source looks the same in both styles; a derivative-driven one carries its x
    src = _El(kinds.ACROSS_SOURCE, derivative=1)
    assert symbol(src, True) == symbol(src, False)
    assert any(t == "x" for _, _, t in symbol(src, True)[2])


def test_the_style_is_the_domains():
    assert is_mechanical(_El(kinds.A, "translational"))
    assert not is_mechanical(_El(kinds.A, "electrical"))


@pytest.mark.parametrize("style", STYLES)
def test_a_drawing_key_in_the_library_decides_the_style(monkeypatch, style):
    """A domain file's ``drawing:`` (read into Domain.drawing) wins over the velocity rule."""
    import netsim.model.library as library

    real = domains()

    class Drawn:
        """A domain with a drawing style, the rest as the library's."""

        def __init__(self, dom):
            self._dom = dom
            self.drawing = style

        def __getattr__(self, name):
            return getattr(self._dom, name)

    fake = {name: Drawn(dom) for name, dom in real.items()}
    monkeypatch.setattr(library, "domains", lambda: fake)
    for name in real:
        assert is_mechanical(_El(kinds.D, name)) == (style == "mechanical")


def test_no_draw_module_names_an_element_type():
    """The library's type names (mass, capacitor, ...) appear in no draw module's code."""
    names = {t for dom in domains().values() for t in dom.types}
    for path in sorted(REPORT.glob("draw*.py")):
        code = re.sub(r'"""[\s\S]*?"""|#[^\n]*', "", path.read_text())   # docstrings, comments
        for name in names:
            assert not re.search(rf"\b{name}\b", code), (path.name, name)
