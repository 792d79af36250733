"""netsim.read.spelling.suggest: the one did-you-mean helper, and each caller's cutoff.

Netlist names use difflib's default likeness (0.6); an expression's parameters and
functions a looser one (0.5), as they did before the two helpers became one.
"""
from __future__ import annotations

import pytest

from netsim.read.expr import ExprError, evaluate, parse
from netsim.read.spelling import suggest


def test_the_closest_name():
    assert suggest("sprng", ["spring", "damper", "mass"]) == "did you mean 'spring'?"
    assert suggest("xyz", ["spring", "damper"]) is None


def test_cutoff_is_the_callers():
    # difflib's likeness: 'abcd' and 'ab' 0.67, 'abcde' and 'ab' 0.57
    assert suggest("abcd", ["ab"]) == "did you mean 'ab'?"
    assert suggest("abcde", ["ab"]) is None
    assert suggest("abcde", ["ab"], cutoff=0.5) == "did you mean 'ab'?"


def test_fold_prefers_a_change_of_case():
    assert suggest("nf", ["nF", "mF"], fold=True) == "did you mean 'nF'?"
    assert suggest("MOhm", ["mohm", "Mohm"], fold=True) == "did you mean 'Mohm'?"


def test_choices_may_be_a_mapping_or_hold_numbers():
    assert suggest("k11", {"k1": 1, "m": 2}) == "did you mean 'k1'?"
    assert suggest(10, [1, 100]) == "did you mean '100'?"


def test_expressions_use_the_looser_cutoff():
    with pytest.raises(ExprError) as exc:
        evaluate("abcde * 2", {"ab": 1.0})
    assert exc.value.hint == "did you mean 'ab'?"
    with pytest.raises(ExprError) as exc:
        parse("sqrtt(2)")
    assert exc.value.hint == "did you mean 'sqrt'?"
