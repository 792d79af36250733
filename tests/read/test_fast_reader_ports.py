"""netsim.read.yamlpos: the fast reader takes elements of any number of nodes.

The read floor does not count an element's nodes (the model does, from the element type: a
coupler has four nodes in two domains). So element lines whose `nodes` list has 1 to 6
names, with one or more values beside it, are read by the fast reader itself (it does not
give up) and give what the full reader gives: the same values and the same position of
every mapping, key, value and item.
"""
from __future__ import annotations

import pytest

from netsim.read import yamlpos as yp


def canon(o):
    """A value with every position in it, as nested tuples."""
    if isinstance(o, dict):
        return ("M", tuple(o.pos), tuple((k, tuple(o.where_key(k)), tuple(o.where(k)), canon(v))
                                         for k, v in o.items()))
    if isinstance(o, list):
        return ("L", tuple(o.pos), tuple((tuple(o.where(i)), canon(v)) for i, v in enumerate(o)))
    return (type(o).__name__, o)


@pytest.mark.parametrize("count", [1, 2, 3, 4, 6])
@pytest.mark.parametrize("extra", ["", ", domain: electrical", ", n: 2, m: 3 kg"])
def test_elements_with_any_number_of_nodes(count, extra):
    nodes = ", ".join(f"p{j}" for j in range(count))
    text = "netsim: 1\nelements:\n" + "".join(
        f"  X{i}: {{type: coupler, nodes: [{nodes}], k: {i}{extra}}}\n" for i in range(80))
    fast = yp._fast(text, "f.yaml")
    assert fast is not yp._GIVE_UP
    assert list(fast["elements"]["X7"]["nodes"]) == [f"p{j}" for j in range(count)]
    assert canon(fast) == canon(yp._stream(text, "f.yaml"))


def test_a_node_list_continued_on_the_next_line():
    text = ("netsim: 1\nelements:\n  T1: {type: coupler, nodes: [a, b,\n"
            "                  c, d], n: 2}\n")
    fast = yp._fast(text, "f.yaml")
    assert fast is not yp._GIVE_UP
    assert canon(fast) == canon(yp._stream(text, "f.yaml"))
    assert fast["elements"]["T1"]["nodes"].where(3) == yp.Pos("f.yaml", 4, 22)
